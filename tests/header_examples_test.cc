// The usage examples in the public headers' opening comments, compiled and
// run. Each block between `// example: HEADER` and `// end example` below
// must equal, line for line (leading spaces aside), one example of that
// header's opening comment (HeaderExamples.MatchTheirHeaders), so an example
// that stops compiling or stops doing what it says fails here instead of
// misleading a reader.
#include <gtest/gtest.h>

#include <Eigen/Core>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <map>
#include <sstream>
#include <string>
#include <vector>

#include "tests/test_util.h"
#include <nullspace/base/random.h>
#include <nullspace/datasets/dataset.h>
#include <nullspace/datasets/robot/robot_constraint.h>
#include <nullspace/datasets/robot/robot_model.h>
#include <nullspace/datasets/simulation/arm_dynamics.h>
#include <nullspace/datasets/simulation/generate_flags.h>
#include <nullspace/datasets/simulation/generate_spec.h>
#include <nullspace/datasets/simulation/null_space_projection.h>
#include <nullspace/datasets/simulation/planar_arm.h>
#include <nullspace/datasets/simulation/policy.h>
#include <nullspace/datasets/simulation/policy_replay.h>
#include <nullspace/datasets/simulation/presets.h>
#include <nullspace/datasets/simulation/task_constraint.h>
#include <nullspace/models/model_file.h>
#include <nullspace/problems/problem_file.h>
#include <nullspace/solvers/solve.h>

namespace nullspace {
namespace {

namespace fs = std::filesystem;

std::string Trim(const std::string& line) {
  const size_t begin = line.find_first_not_of(' ');
  if (begin == std::string::npos) return "";
  const size_t end = line.find_last_not_of(' ');
  return line.substr(begin, end - begin + 1);
}

// The examples of a header: each maximal run of `//   code` lines (three
// spaces or more) in the comment before the include guard, trimmed.
std::vector<std::vector<std::string>> HeaderExamples(const std::string& text) {
  std::vector<std::vector<std::string>> examples;
  std::vector<std::string> run;
  std::istringstream in(text);
  std::string line;
  while (std::getline(in, line) && line.rfind("#ifndef", 0) != 0) {
    if (line.rfind("//   ", 0) == 0) {
      run.push_back(Trim(line.substr(2)));
      continue;
    }
    if (!run.empty()) examples.push_back(run);
    run.clear();
  }
  if (!run.empty()) examples.push_back(run);
  return examples;
}

// header → the blocks of this file that claim to be its examples.
std::multimap<std::string, std::vector<std::string>> BlocksOfThisFile() {
  std::multimap<std::string, std::vector<std::string>> blocks;
  std::istringstream in(test::ReadFile(std::string(NULLSPACE_SOURCE_DIR) +
                                       "/tests/header_examples_test.cc"));
  std::string line, header;
  std::vector<std::string> block;
  bool inside = false;
  while (std::getline(in, line)) {
    const std::string trimmed = Trim(line);
    if (trimmed.rfind("// example: ", 0) == 0) {
      header = trimmed.substr(12);
      block.clear();
      inside = true;
    } else if (trimmed == "// end example") {
      blocks.emplace(header, block);
      inside = false;
    } else if (inside) {
      block.push_back(trimmed);
    }
  }
  return blocks;
}

TEST(HeaderExamples, MatchTheirHeaders) {
  const auto blocks = BlocksOfThisFile();
  ASSERT_GE(blocks.size(), 10u);
  for (const auto& [header, block] : blocks) {
    const auto examples = HeaderExamples(
        test::ReadFile(std::string(NULLSPACE_SOURCE_DIR) + "/" + header));
    bool found = false;
    for (const auto& example : examples) found = found || example == block;
    EXPECT_TRUE(found) << header << ": no example in its opening comment "
                       << "equals the block that starts with '"
                       << (block.empty() ? "" : block.front()) << "'";
  }
}

// Runs `body` with the working directory `dir`, restored afterwards.
template <typename Body>
void InDirectory(const fs::path& dir, Body body) {
  const fs::path before = fs::current_path();
  fs::current_path(dir);
  body();
  fs::current_path(before);
}

TEST(HeaderExamples, Solve) {
  const fs::path dir = fs::path(test::TempDir()) / "header_examples_solve";
  fs::create_directories(dir);
  SeedExperimentOptions data_options;
  data_options.trajectories = 10;
  WriteDataset((dir / "data.csv").string(),
               GenerateSeedExperiment(data_options));
  std::ofstream(dir / "problem.yaml")
      << "data: data.csv\nmethod: potential\nmodel: {centres: 20}\n";
  InDirectory(dir, [] {
    ::testing::internal::CaptureStdout();
    // clang-format off
    // example: solvers/solve.h
    const ProblemSpec spec = ReadProblemFile("problem.yaml");
    const SolveResult result = Solve(spec);
    WriteModelFile(spec.output, result.model);
    std::fputs(result.summary.FullReport().c_str(), stdout);
    // end example
    // clang-format on
    const std::string report = ::testing::internal::GetCapturedStdout();
    EXPECT_NE(report.find("potential"), std::string::npos);
    EXPECT_EQ(ReadModelFile(spec.output).dim(), 3);
  });
}

TEST(HeaderExamples, PlanarArm) {
  const Eigen::Vector3d q(0.3, -0.2, 0.5);
  // clang-format off
  // example: datasets/simulation/planar_arm.h
  PlanarArm arm({1.0, 1.0, 1.0});
  ArmPose pose;
  arm.Compute(q, &pose);
  Eigen::Vector2d hand = arm.Position(pose, arm.Hand());
  Eigen::MatrixXd J(2, 3);
  arm.PositionJacobian(pose, arm.Hand(), &J);
  // end example
  // clang-format on
  const double c1 = q[0], c2 = q[0] + q[1], c3 = c2 + q[2];
  EXPECT_NEAR(hand.x(), std::cos(c1) + std::cos(c2) + std::cos(c3), 1e-12);
  EXPECT_NEAR(J(1, 2), std::cos(c3), 1e-12);
}

TEST(HeaderExamples, NullSpaceProjection) {
  Eigen::MatrixXd J(2, 3);
  J << 1.0, 0.5, -0.2, 0.3, -1.0, 0.7;
  Eigen::MatrixXd W = Eigen::MatrixXd::Identity(3, 3);
  W(0, 0) = 2.0;
  const Eigen::Vector3d a(0.4, -0.1, 0.9);
  const Eigen::Vector2d rdot(0.2, -0.3);
  // clang-format off
  // example: datasets/simulation/null_space_projection.h
  NullSpaceProjection p;
  p.Compute(J);            // W = I
  p.ComputeWeighted(J, W); // any symmetric positive definite W
  Eigen::VectorXd u_null = p.projection() * a;
  Eigen::VectorXd u_task = p.pseudo_inverse() * rdot;
  // end example
  // clang-format on
  EXPECT_LT((J * u_null).norm(), 1e-12);
  EXPECT_LT((J * u_task - rdot).norm(), 1e-12);
}

TEST(HeaderExamples, Random) {
  // clang-format off
  // example: base/random.h
  Random rng(42);
  double u = rng.Uniform(-1.0, 1.0);
  double z = rng.Normal();
  // end example
  // clang-format on
  EXPECT_GE(u, -1.0);
  EXPECT_LT(u, 1.0);
  EXPECT_TRUE(std::isfinite(z));
}

TEST(HeaderExamples, Presets) {
  // clang-format off
  // example: datasets/simulation/presets.h
  Dataset train = GenerateSeedExperiment({});
  SeedExperimentOptions test_options;
  test_options.seed = 2;
  Dataset test = GenerateSeedExperiment(test_options);
  Dataset toy = GenerateToy({ToyPolicy::kLimitCycle});
  // end example
  // clang-format on
  EXPECT_EQ(train.size(), 40 * 40);
  EXPECT_EQ(test.size(), train.size());
  EXPECT_NE(test.x(0, 0), train.x(0, 0));
  EXPECT_EQ(toy.dim, 2);
}

TEST(HeaderExamples, GenerateFlags) {
  // clang-format off
  // example: datasets/simulation/generate_flags.h
  GenerateFlags flags;
  flags.trajectories = 80;
  flags.seed = 2;
  std::string summary;
  Dataset data = GenerateFromPreset("seed", flags, &summary);
  // end example
  // clang-format on
  EXPECT_EQ(data.size(), 80 * 40);
  EXPECT_NE(summary.find("80 trajectories"), std::string::npos) << summary;
}

TEST(HeaderExamples, GenerateSpec) {
  // clang-format off
  // example: datasets/simulation/generate_spec.h
  GenerateSpec spec;
  spec.link_lengths = {1, 1, 1, 1, 1, 1, 1};
  spec.policy.kind = PolicyKind::kSinusoidal;
  spec.rmrc.schedule.kind = ScheduleKind::kSwitching;
  Dataset data = GenerateFromSpec(spec);
  // end example
  // clang-format on
  EXPECT_EQ(data.dim, 7);
  EXPECT_GT(data.size(), 0);
}

TEST(HeaderExamples, TaskConstraint) {
  const PlanarArm arm({1.0, 1.0, 1.0});
  ArmPose pose;
  arm.Compute(Eigen::Vector3d(0.3, -0.2, 0.5), &pose);
  Random rng(1);
  // clang-format off
  // example: datasets/simulation/task_constraint.h
  TaskConstraint c = MakeConstraint("hand", &arm, 3, &rng);
  Eigen::MatrixXd J(c.rows(), 3);
  c.Jacobian(&arm, &pose, &J);
  // end example
  // clang-format on
  EXPECT_LT((J - arm.PositionJacobian(pose, arm.Hand())).norm(), 1e-12);
}

TEST(HeaderExamples, ArmDynamics) {
  const PlanarArm arm({1.0, 1.0, 1.0});
  const Eigen::Vector3d q(0.3, -0.2, 0.5), qd(0.1, 0.0, -0.2);
  const Eigen::Vector3d tau(0.5, -0.5, 0.2);
  // clang-format off
  // example: datasets/simulation/arm_dynamics.h
  ArmDynamics dynamics(arm, {});
  Eigen::VectorXd qdd = dynamics.Acceleration(q, qd, tau);
  // end example
  // clang-format on
  ASSERT_EQ(qdd.size(), 3);
  EXPECT_TRUE(qdd.allFinite());
}

TEST(HeaderExamples, PolicyReplay) {
  const QuadraticPotential true_policy(Eigen::Vector3d::Zero(),
                                       Eigen::Vector3d::Ones());
  const QuadraticPotential learnt_policy(Eigen::Vector3d::Constant(0.01),
                                         Eigen::Vector3d::Ones());
  // clang-format off
  // example: datasets/simulation/policy_replay.h
  PlanarArm arm({1, 1, 1});
  ReplayOptions options;           // line, duration, gains
  options.start = Eigen::Vector3d(0.2, 0.8, 0.8);  // q(0)
  ReplayTrajectory truth = ReplayRmrcTracking(arm, true_policy, options);
  ReplayTrajectory learnt = ReplayRmrcTracking(arm, learnt_policy, options);
  ReplayComparison c = CompareReplays(truth, learnt);
  // end example
  // clang-format on
  EXPECT_GT(c.max_joint_difference, 0.0);
  EXPECT_LT(c.max_joint_difference, 0.5);
}

TEST(HeaderExamples, RobotModelAndConstraint) {
  InDirectory(fs::path(NULLSPACE_SOURCE_DIR) / "datasets" / "robots", [] {
    // clang-format off
    // example: datasets/robot/robot_model.h
    RobotModel robot = RobotModel::FromUrdfFile("panda.urdf");  // root → leaf
    Eigen::VectorXd q = robot.MidConfiguration();
    Eigen::MatrixXd J;
    robot.Jacobian(q, robot.tip_index(), &J);   // 6×dof, base frame
    // end example
    // clang-format on
    ASSERT_EQ(J.rows(), 6);
    ASSERT_EQ(J.cols(), 7);
    {
      // clang-format off
      // example: datasets/robot/robot_constraint.h
      RobotConstraint c = RobotConstraint::Parse("hand+link:panda_link4", robot);
      Eigen::MatrixXd J;
      c.Jacobian(robot, q, &J);              // c.rows() × robot.dof()
      Eigen::MatrixXd N = RobotProjection(robot, c, q);
      // end example
      // clang-format on
      EXPECT_EQ(J.rows(), 6);
      EXPECT_LT((J * N).norm(), 1e-10);
    }
  });
}

}  // namespace
}  // namespace nullspace
