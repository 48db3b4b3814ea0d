// `nullspace simulate` end to end, as scripts/seed_experiment.sh runs it:
// generate the seed experiment's quadratic-potential trajectories, learn the
// potential with `solve` (method: potential, fixed settings so the test is
// fast), and replay the learnt model on the arm next to the true policy.
//
// The learnt policy must keep the hand on the task within 1e-6 m (in both
// velocity and force control) and its joint trajectory within 0.05 rad of
// the true policy's — under a tenth of the 0.65 rad (RMRC) and 0.49 rad
// (force) by which the true policy changes the motion compared with no
// null-space policy at all.
#include <gtest/gtest.h>

#include <cstdlib>
#include <map>
#include <sstream>
#include <string>

#include "tests/test_util.h"
#include <nullspace/datasets/io/csv.h>
#include <nullspace/models/model_file.h>
#include <nullspace/models/rbf_potential.h>

namespace nullspace {
namespace {

using test::RunApp;

std::map<std::string, double> ParseMetrics(const std::string& text) {
  std::map<std::string, double> metrics;
  std::istringstream lines(text);
  std::string line;
  while (std::getline(lines, line)) {
    if (line.empty() || line[0] == '#') continue;
    std::istringstream fields(line);
    std::string name;
    double value = 0;
    if (fields >> name >> value) metrics[name] = value;
  }
  return metrics;
}

TEST(SimulateApp, LearntQuadraticPotentialKeepsTheTaskAndTheTruePolicysMotion) {
  const std::string dir = test::TempSubdir("simulate_learnt");
  test::AppResult result =
      RunApp("generate seed --potential quadratic --seed 1 --output " + dir +
             "/train.csv");
  ASSERT_EQ(result.status, 0) << result.err;
  test::WriteTempFile("simulate_learnt/problem.yaml",
                      "data: train.csv\n"
                      "method: potential\n"
                      "model:\n"
                      "  type: rbf\n"
                      "  centres: 100\n"
                      "  width: 0.6\n"
                      "  regularization: 1e-8\n"
                      "output: model.json\n");
  result = RunApp("solve " + dir + "/problem.yaml");
  ASSERT_EQ(result.status, 0) << result.err;
  result = RunApp("simulate --true_policy quadratic --model " + dir +
                  "/model.json --output " + dir + "/sim");
  ASSERT_EQ(result.status, 0) << result.err;
  const auto m = ParseMetrics(result.out);
  for (const char* task : {"rmrc", "force"}) {
    const std::string t = task;
    ASSERT_TRUE(m.count(t + "_max_joint_difference")) << result.out;
    EXPECT_LE(m.at(t + "_max_task_error_true"), 1e-6) << t;
    EXPECT_LE(m.at(t + "_max_task_error_learnt"), 1e-6) << t;
    EXPECT_EQ(m.at(t + "_task_met"), 1) << t;
    EXPECT_LE(m.at(t + "_max_joint_difference"), 0.05) << t;
    EXPECT_LE(m.at(t + "_rms_joint_difference"),
              m.at(t + "_max_joint_difference"));
    // The comparison is meaningful: the policy itself moves the joints by
    // far more than the learnt one deviates.
    EXPECT_GE(m.at(t + "_policy_effect_max"),
              5 * m.at(t + "_max_joint_difference"))
        << t;
  }
  // The CSVs for the plots: three replays each, and the grid.
  const CsvTable rmrc = ReadCsv(dir + "/sim/rmrc.csv");
  EXPECT_EQ(rmrc.values.rows(), 3 * 201);
  for (const char* column : {"policy", "t", "q1", "q3", "px3", "py3",
                             "target_x", "task_error", "na1"}) {
    EXPECT_GE(rmrc.ColumnIndex(column), 0) << column;
  }
  EXPECT_EQ(ReadCsv(dir + "/sim/force.csv").values.rows(), 3 * 201);
  const CsvTable grid = ReadCsv(dir + "/sim/grid.csv");
  EXPECT_EQ(grid.values.rows(), 41 * 41);
  for (const char* column :
       {"q1", "q2", "q3", "phi_true", "phi_learnt", "a_true1", "a_learnt3",
        "na_true1", "na_learnt2"}) {
    EXPECT_GE(grid.ColumnIndex(column), 0) << column;
  }
}

TEST(SimulateApp, WrongPotentialShowsAsLargeJointDifference) {
  // A wrong model (a bump at the quadratic's maximum, so its policy points
  // away from it) must show as a large joint difference, while the task is
  // still met: the task does not depend on the null-space policy.
  const std::string dir = test::TempSubdir("simulate_wrong");
  RowMatrix centres(1, 3);
  centres << 0.5, 0.5, 0.5;
  VectorXd weights(1);
  weights << 3.0;
  ModelFile file;
  file.method = nullspace::Method::kPotential;
  file.projection = nullspace::ProjectionMode::kKnown;
  file.model =
      std::make_shared<RbfPotential>(GaussianRbf(centres, 1.0), weights);
  WriteModelFile(dir + "/model.json", file);
  const test::AppResult result =
      RunApp("simulate --model " + dir + "/model.json --output " + dir +
             "/sim --grid_points 0 --tasks rmrc");
  ASSERT_EQ(result.status, 0) << result.err;
  const auto m = ParseMetrics(result.out);
  EXPECT_LE(m.at("rmrc_max_task_error_learnt"), 1e-6);
  // Twice the tolerance the learnt model meets above.
  EXPECT_GE(m.at("rmrc_max_joint_difference"), 0.1);
  EXPECT_FALSE(test::FileExists(dir + "/sim/grid.csv"));
  EXPECT_FALSE(test::FileExists(dir + "/sim/force.csv"));
}

TEST(SimulateApp, BadInputIsOneErrorLineAndNoOutput) {
  const std::string dir = test::TempSubdir("simulate_bad");
  test::AppResult result = RunApp("simulate --output " + dir + "/out");
  EXPECT_EQ(result.status, 1);
  EXPECT_EQ(result.err.rfind("error: simulate needs --model", 0), 0u)
      << result.err;
  result = RunApp("simulate --model " + dir + "/missing.json --output " + dir +
                  "/out");
  EXPECT_EQ(result.status, 1);
  EXPECT_NE(result.err.find("missing.json"), std::string::npos) << result.err;
  // A model of the wrong dimension.
  RowMatrix centres(1, 2);
  centres << 0.0, 0.0;
  VectorXd weights(1);
  weights << 1.0;
  ModelFile file;
  file.method = nullspace::Method::kPotential;
  file.projection = nullspace::ProjectionMode::kKnown;
  file.model =
      std::make_shared<RbfPotential>(GaussianRbf(centres, 1.0), weights);
  WriteModelFile(dir + "/two.json", file);
  result =
      RunApp("simulate --model " + dir + "/two.json --output " + dir + "/out");
  EXPECT_EQ(result.status, 1);
  EXPECT_NE(result.err.find("two.json: has dimension 2"), std::string::npos)
      << result.err;
  for (const std::string flags :
       {"--true_policy cubic", "--tasks walk", "--start 1,2", "--hand_move 5,5",
        "--time_step 0", "--force_weighting xyz"}) {
    file.model = std::make_shared<RbfPotential>(
        GaussianRbf(RowMatrix::Zero(1, 3), 1.0), weights);
    WriteModelFile(dir + "/three.json", file);
    result = RunApp("simulate --model " + dir + "/three.json --output " + dir +
                    "/out " + flags);
    EXPECT_EQ(result.status, 1) << flags;
    EXPECT_EQ(result.err.rfind("error: ", 0), 0u)
        << flags << ": " << result.err;
    EXPECT_EQ(result.err.find('\n'), result.err.size() - 1) << result.err;
  }
  EXPECT_FALSE(test::FileExists(dir + "/out"));
}

}  // namespace
}  // namespace nullspace
