#include <gtest/gtest.h>

#include <string>

#include "tests/test_util.h"
#include <nullspace/base/error.h>
#include <nullspace/datasets/io/generate_spec_file.h>
#include <nullspace/datasets/simulation/presets.h>

namespace nullspace {
namespace {

using test::ReadFile;
using test::RunApp;
using test::TempDir;
using test::WriteTempFile;

// The InputError message of reading `text` as a spec ("" when it reads).
std::string ErrorOf(const std::string& text) {
  const std::string path = WriteTempFile("bad.yaml", text);
  std::string output;
  try {
    ReadGenerateSpecFile(path, &output);
  } catch (const InputError& e) {
    return e.what();
  }
  return "";
}

TEST(GenerateSpecFileTest, ReadsEveryKey) {
  const std::string path = WriteTempFile("full.yaml", R"(# every key
seed: 7
output: full.csv
trajectories: 3
steps: 5
dt: 0.02
noise: 0.01
arm:
  links: 4
policy:
  type: limit_cycle
  centre: [0.1, 0.2, 0.3, 0.4]
  radius: 0.5
  angular_rate: 2
  contraction: 0.3
start:
  low: [-1, -1, -1, -1]
  high: 1
constraints:
  pool: [hand, wrist, random:2]
  schedule: continuous
  rotation_rate: 3
  switch_rate: 0.5
control:
  type: force
  tracking: yes
  target_speed: 0.1
  tracking_gain: 4
  weight: [1, 2, 3, 4]
  max_speed: 2
  singularity_damping: 0.05
  rank_tolerance: 1e-9
  weighting: osf
  masses: [1, 1, 0.5, 0.5]
  gravity: 9.81
  damping: 0.5
  stiffness: 16
  task_damping: 8
  substeps: 4
)");
  std::string output;
  const GenerateSpec spec = ReadGenerateSpecFile(path, &output);
  EXPECT_EQ(output, TempDir() + "/full.csv");
  EXPECT_EQ(spec.rmrc.seed, 7u);
  EXPECT_EQ(spec.rmrc.trajectories, 3);
  EXPECT_EQ(spec.rmrc.steps, 5);
  EXPECT_EQ(spec.rmrc.dt, 0.02);
  EXPECT_EQ(spec.rmrc.noise, 0.01);
  EXPECT_EQ(spec.link_lengths, std::vector<double>(4, 1.0));
  EXPECT_EQ(spec.policy.kind, PolicyKind::kLimitCycle);
  EXPECT_EQ(spec.policy.centre[3], 0.4);
  EXPECT_EQ(spec.policy.radius, 0.5);
  EXPECT_EQ(spec.policy.angular_rate, 2.0);
  EXPECT_EQ(spec.policy.contraction, 0.3);
  EXPECT_EQ(spec.rmrc.start_low, Eigen::VectorXd::Constant(4, -1.0));
  EXPECT_EQ(spec.rmrc.start_high, Eigen::VectorXd::Constant(4, 1.0));
  EXPECT_EQ(spec.rmrc.schedule.constraints,
            (std::vector<std::string>{"hand", "wrist", "random:2"}));
  EXPECT_EQ(spec.rmrc.schedule.kind, ScheduleKind::kContinuous);
  EXPECT_EQ(spec.rmrc.schedule.rotation_rate, 3.0);
  EXPECT_EQ(spec.rmrc.schedule.switch_rate, 0.5);
  EXPECT_EQ(spec.control, ControlKind::kForce);
  EXPECT_TRUE(spec.rmrc.tracking);
  EXPECT_EQ(spec.rmrc.target_speed, 0.1);
  EXPECT_EQ(spec.rmrc.tracking_gain, 4.0);
  EXPECT_EQ(spec.rmrc.weight(3, 3), 4.0);
  EXPECT_EQ(spec.rmrc.weight(0, 1), 0.0);
  EXPECT_EQ(spec.rmrc.max_speed, 2.0);
  EXPECT_EQ(spec.rmrc.singularity_damping, 0.05);
  EXPECT_EQ(spec.rmrc.rank_tolerance, 1e-9);
  EXPECT_EQ(spec.force.weighting, ForceWeighting::kOperationalSpace);
  EXPECT_EQ(spec.force.mass_model.masses[2], 0.5);
  EXPECT_EQ(spec.force.mass_model.gravity, 9.81);
  EXPECT_EQ(spec.force.mass_model.damping, 0.5);
  EXPECT_EQ(spec.force.stiffness, 16.0);
  EXPECT_EQ(spec.force.task_damping, 8.0);
  EXPECT_EQ(spec.force.substeps, 4);
  const Dataset data = GenerateFromSpec(spec);
  EXPECT_EQ(data.size(), 15);
  EXPECT_FALSE(data.has_phi());
}

TEST(GenerateSpecFileTest, SeedPresetWithOverrides) {
  const std::string path = WriteTempFile("seed.yaml",
                                         "preset: seed\n"
                                         "potential: sinusoidal\n"
                                         "seed: 3\n");
  std::string output;
  const GenerateSpec spec = ReadGenerateSpecFile(path, &output);
  EXPECT_EQ(output, "");
  SeedExperimentOptions options;
  options.potential = SeedPotential::kSinusoidal;
  options.seed = 3;
  EXPECT_TRUE(GenerateFromSpec(spec).u == GenerateSeedExperiment(options).u);
}

TEST(GenerateSpecFileTest, ErrorsNameFileLineAndKey) {
  struct Case {
    const char* text;
    const char* expected;  // part of the message
  };
  const Case cases[] = {
      {"seed: 1\nsteps: 10\nstepz: 3\n",
       "bad.yaml:3:1: 'stepz' is not a known key"},
      {"policy:\n  type: quadratic\n  centre: [1, 2]\n",
       "bad.yaml:2:3: 'policy' is invalid"},
      {"policy:\n  type: cubic\n", "bad.yaml:2:9: 'policy.type' is invalid"},
      {"policy:\n  kind: quadratic\n",
       "bad.yaml:2:3: 'policy.kind' is not a known key"},
      {"constraints:\n  pool: [hand, shoulder]\n",
       "bad.yaml:2:3: 'constraints' is invalid"},
      {"steps: -3\n", "bad.yaml:1:8: 'steps' must be an integer"},
      {"dt: fast\n", "bad.yaml:1:5: 'dt' must be a finite number"},
      {"dt: 0\n", "bad.yaml:1:5: 'dt' must be > 0"},
      {"seed: 1\nseed: 2\n", "bad.yaml"},
      {"arm:\n  lengths: [1, -1]\n", "bad.yaml:2:12: 'arm.lengths' is invalid"},
      {"arm:\n  links: 3\n  lengths: [1, 1]\n", "'arm' has links and lengths"},
      {"start:\n  low: [0, 0]\n  high: 1\n",
       "bad.yaml:2:3: 'start' needs low and high"},
      {"control:\n  tracking: maybe\n",
       "'control.tracking' must be true or false"},
      {"preset: toy\n", "bad.yaml:1:9: 'preset' must be seed, arm or point"},
      {"potential: quadratic\n", "'potential' needs 'preset: seed'"},
      {"preset: point\ncontrol: force\n", "'control: force' needs an arm"},
      {"[1, 2]\n", "must be a mapping"},
      {"seed: [1\n", "not valid YAML"},
      {"noise:\n", "'noise' has no value"},
  };
  for (const Case& c : cases) {
    const std::string message = ErrorOf(c.text);
    EXPECT_NE(message.find(c.expected), std::string::npos)
        << c.text << "\n-> " << message;
  }
}

TEST(GenerateSpecFileTest, CommandRunsSpecAndFlagsOverride) {
  const std::string path = WriteTempFile("cmd.yaml",
                                         "output: cmd.csv\n"
                                         "trajectories: 2\n"
                                         "steps: 4\n"
                                         "policy: {type: rotational}\n");
  const auto r = RunApp("generate --spec " + path);
  ASSERT_EQ(r.status, 0) << r.err;
  const std::string first = ReadFile(TempDir() + "/cmd.csv");
  EXPECT_GT(first.size(), 100u);
  const auto again = RunApp("generate --spec " + path + " --seed 1");
  ASSERT_EQ(again.status, 0) << again.err;
  EXPECT_EQ(ReadFile(TempDir() + "/cmd.csv"), first);
  const auto other = RunApp("generate --spec " + path + " --steps 6 --output " +
                            TempDir() + "/cmd6.csv");
  ASSERT_EQ(other.status, 0) << other.err;
  EXPECT_EQ(ReadDataset(TempDir() + "/cmd6.csv").size(), 12);
  const auto both = RunApp("generate seed --spec " + path);
  EXPECT_EQ(both.status, 1);
  EXPECT_EQ(both.err.rfind("error: ", 0), 0u);
}

}  // namespace
}  // namespace nullspace
