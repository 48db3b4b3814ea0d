// End-to-end tests of `nullspace generate`.
#include <gtest/gtest.h>

#include <cstdlib>
#include <string>

#include "tests/test_util.h"
#include <nullspace/datasets/dataset.h>
#include <nullspace/datasets/simulation/presets.h>

namespace nullspace {
namespace {

using test::FileExists;
using test::ReadFile;
using test::RunApp;
using test::RunAppOnTerminal;
using test::TempDir;

std::string Out(const std::string& name) { return TempDir() + "/" + name; }

TEST(GenerateCommandTest, SameSeedGivesByteIdenticalFiles) {
  for (const std::string preset :
       {"seed --potential quadratic", "seed --potential sinusoidal",
        "toy --policy limit_cycle",
        "arm --links 4 --constraint switching --tracking --noise 0.01",
        "arm --control force --constraint continuous --tracking",
        "point --dim 3 --constraints random:2 --constraint continuous"}) {
    const auto a = RunApp("generate " + preset + " --output " + Out("a.csv"));
    const auto b = RunApp("generate " + preset + " --output " + Out("b.csv"));
    const auto c =
        RunApp("generate " + preset + " --seed 2 --output " + Out("c.csv"));
    ASSERT_EQ(a.status, 0) << preset << ": " << a.err;
    ASSERT_EQ(b.status, 0) << b.err;
    ASSERT_EQ(c.status, 0) << c.err;
    const std::string first = ReadFile(Out("a.csv"));
    EXPECT_GT(first.size(), 1000u);
    EXPECT_EQ(first, ReadFile(Out("b.csv"))) << preset;
    EXPECT_NE(first, ReadFile(Out("c.csv"))) << preset;
  }
}

// The URDF robots' simulators (RMRC and force control, one loop each with
// the planar arm's): the same seed gives the same bytes, another seed
// other data.
TEST(GenerateCommandTest, SameSeedGivesByteIdenticalRobotFiles) {
  const std::string robots =
      std::string(NULLSPACE_SOURCE_DIR) + "/datasets/robots/";
  const std::string specs[] = {
      "robot: {urdf: " + robots +
          "panda.urdf}\ntrajectories: 2\nsteps: 12\nnoise: 0.01\n"
          "constraints: {pool: [hand, hand_orientation, none], schedule: "
          "switching, switch_rate: 3}\n"
          "control: {type: rmrc, tracking: yes, max_speed: 1.5}\n",
      "robot: {urdf: " + robots +
          "planar3.urdf}\ntrajectories: 2\nsteps: 8\n"
          "control: {type: force, weighting: osf, tracking: yes}\n"};
  for (const std::string& spec : specs) {
    const std::string path = test::WriteTempFile("robot_spec.yaml", spec);
    const std::string run = "generate --spec " + path + " --output ";
    const auto a = RunApp(run + Out("ra.csv"));
    const auto b = RunApp(run + Out("rb.csv"));
    const auto c = RunApp(run + Out("rc.csv") + " --seed 2");
    ASSERT_EQ(a.status, 0) << spec << ": " << a.err;
    ASSERT_EQ(b.status, 0) << b.err;
    ASSERT_EQ(c.status, 0) << c.err;
    const std::string first = ReadFile(Out("ra.csv"));
    EXPECT_GT(first.size(), 1000u);
    EXPECT_EQ(first, ReadFile(Out("rb.csv"))) << spec;
    EXPECT_NE(first, ReadFile(Out("rc.csv"))) << spec;
  }
}

TEST(GenerateCommandTest, SeedPresetMatchesTheLibrary) {
  const auto r = RunApp(
      "generate seed --potential sinusoidal --seed 3 "
      "--output " +
      Out("seed.csv"));
  ASSERT_EQ(r.status, 0) << r.err;
  EXPECT_NE(r.out.find("1600 samples"), std::string::npos) << r.out;
  const Dataset file = ReadDataset(Out("seed.csv"));
  SeedExperimentOptions options;
  options.potential = SeedPotential::kSinusoidal;
  options.seed = 3;
  const Dataset library = GenerateSeedExperiment(options);
  ASSERT_EQ(file.dim, 3);
  ASSERT_TRUE(file.has_u() && file.has_projection() && file.has_traj() &&
              file.has_t() && file.has_a() && file.has_phi());
  // Shortest round-trip printing: the values read back exactly.
  EXPECT_TRUE(file.x == library.x);
  EXPECT_TRUE(file.u == library.u);
  EXPECT_TRUE(file.projection == library.projection);
  EXPECT_TRUE(file.phi == library.phi);
  EXPECT_EQ(file.traj, library.traj);
}

TEST(GenerateCommandTest, ToyColumnsAndCounts) {
  const auto r = RunApp("generate toy --policy linear --samples 50 --output " +
                        Out("toy.csv"));
  ASSERT_EQ(r.status, 0) << r.err;
  const Dataset toy = ReadDataset(Out("toy.csv"));
  EXPECT_EQ(toy.size(), 50);
  EXPECT_EQ(toy.dim, 2);
  EXPECT_FALSE(toy.has_phi());  // the linear toy policy is not conservative
  EXPECT_FALSE(toy.has_traj());
  const auto s =
      RunApp("generate toy --policy sinusoid --output " + Out("toy2.csv"));
  ASSERT_EQ(s.status, 0) << s.err;
  EXPECT_EQ(ReadDataset(Out("toy2.csv")).size(), 500);
  EXPECT_TRUE(ReadDataset(Out("toy2.csv")).has_phi());
}

TEST(GenerateCommandTest, FlagsChangeTheData) {
  const auto r = RunApp(
      "generate arm --lengths 1,0.5,0.5,0.25 --policy "
      "rotational --trajectories 3 --steps 7 --dt 0.01 "
      "--output " +
      Out("arm.csv"));
  ASSERT_EQ(r.status, 0) << r.err;
  const Dataset arm = ReadDataset(Out("arm.csv"));
  EXPECT_EQ(arm.dim, 4);
  EXPECT_EQ(arm.size(), 21);
  EXPECT_FALSE(arm.has_phi());
  EXPECT_NEAR(arm.t[1], 0.01, 1e-15);
}

// Issue 15 item 17: the simulation draws a progress line on a terminal (here
// from the start: NULLSPACE_PROGRESS_DELAY=0), and nothing into a pipe.
TEST(GenerateCommandTest, ShowsProgressOnATerminalOnly) {
  const std::string arguments =
      "generate seed --trajectories 20 --steps 50 --output " + Out("p.csv");
  setenv("NULLSPACE_PROGRESS_DELAY", "0", 1);
  const test::AppResult shown = RunAppOnTerminal(arguments);
  const test::AppResult piped = RunApp(arguments);
  unsetenv("NULLSPACE_PROGRESS_DELAY");
  ASSERT_EQ(shown.status, 0) << shown.out;
  EXPECT_NE(shown.out.find("\rgenerate: simulating"), std::string::npos)
      << shown.out;
  EXPECT_NE(shown.out.find("100%  1000/1000 samples"), std::string::npos)
      << shown.out;
  EXPECT_NE(shown.out.find("wrote 1000 samples"), std::string::npos);
  ASSERT_EQ(piped.status, 0) << piped.err;
  EXPECT_EQ(piped.err.find("simulating"), std::string::npos) << piped.err;
  EXPECT_EQ(piped.out.find('\r'), std::string::npos) << piped.out;
  // Without the override, a run this short draws nothing.
  const test::AppResult quick = RunAppOnTerminal(arguments);
  ASSERT_EQ(quick.status, 0) << quick.out;
  EXPECT_EQ(quick.out.find("simulating"), std::string::npos) << quick.out;
}

TEST(GenerateCommandTest, ErrorsAreOneLineAndLeaveNoFile) {
  for (const std::string args :
       {"generate", "generate seed", "generate cube --output X",
        "generate seed --potential cubic --output X",
        "generate toy --policy spiral --output X",
        "generate toy --trajectories 3 --output X",
        "generate seed --links 4 --output X",
        "generate arm --constraints hand,shoulder --output X",
        "generate arm --constraint sometimes --output X",
        "generate arm --control torque --output X",
        "generate arm --lengths 1,-1 --output X",
        "generate arm --lengths 1,x --output X",
        "generate arm --links 3 --lengths 1,1 --output X",
        "generate arm --weighting rac --output X",
        "generate point --constraints hand --output X",
        "generate arm --frobnicate 3 --output X",
        "generate arm --trajectories 0 --output X",
        "generate --spec /nonexistent.yaml --output X"}) {
    std::string command = args;
    const std::string out = Out("never.csv");
    const size_t x = command.find(" X");
    if (x != std::string::npos) command.replace(x, 2, " " + out);
    const auto r = RunApp(command);
    EXPECT_EQ(r.status, 1) << command;
    EXPECT_EQ(r.signal, 0) << command;
    EXPECT_EQ(r.err.rfind("error: ", 0), 0u) << command << ": " << r.err;
    EXPECT_EQ(r.err.find('\n'), r.err.size() - 1) << command << ": " << r.err;
    EXPECT_FALSE(FileExists(out)) << command;
  }
}

TEST(GenerateCommandTest, HelpDocumentsThePresetsAndFlags) {
  const auto r = RunApp("generate --help");
  ASSERT_EQ(r.status, 0);
  for (const char* word :
       {"seed", "toy", "arm", "point", "--potential", "--policy", "--seed",
        "--trajectories", "--steps", "--samples", "--noise", "--links",
        "--constraint", "--control", "--tracking", "--spec"}) {
    EXPECT_NE(r.out.find(word), std::string::npos) << word;
  }
}

}  // namespace
}  // namespace nullspace
