// Problem YAML → `nullspace solve` → `nullspace evaluate` / `predict`, as a
// user runs them, on the seed experiment written by `nullspace generate`.
#include <gtest/gtest.h>

#include <cstdio>
#include <cstdlib>
#include <nlohmann/json.hpp>
#include <string>

#include "tests/test_util.h"

namespace nullspace {
namespace {

using test::FileExists;
using test::ReadFile;
using test::RunApp;
using test::TempDir;
using test::WriteTempFile;

// The value printed on the `name value` line of `out`.
double Metric(const std::string& out, const std::string& name) {
  const size_t at = out.find(name + " ");
  if (at == std::string::npos) return -1.0;
  return std::strtod(out.c_str() + at + name.size() + 1, nullptr);
}

class PotentialEndToEnd : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    dir_ = TempDir();
    for (const char* potential : {"quadratic", "sinusoidal"}) {
      for (int seed : {1, 2}) {
        const std::string path =
            dir_ + "/" + potential + std::to_string(seed) + ".csv";
        const test::AppResult r = RunApp(
            "generate seed --potential " + std::string(potential) + " --seed " +
            std::to_string(seed) + " --output '" + path + "'");
        ASSERT_EQ(r.status, 0) << r.err;
      }
    }
  }
  static std::string dir_;
};
std::string PotentialEndToEnd::dir_;

TEST_F(PotentialEndToEnd, SolveEvaluatePredictForEveryPotentialMethod) {
  struct Case {
    const char* name;
    const char* yaml;
    double max_nupe;
  };
  const Case cases[] = {
      {"known", "data: quadratic1.csv\nmethod: potential\nprojection: known\n",
       5e-3},
      {"unknown",
       "data: quadratic1.csv\nmethod: potential\nprojection: unknown\n", 1e-2},
      {"integrate",
       "data: quadratic1.csv\nmethod: integrate\nintegration: trapezoid\n",
       1e-2},
      {"huber",
       "data: quadratic1.csv\nmethod: potential\nsolver:\n  loss: huber\n  "
       "loss_scale: 0.01\n  threads: 1\n",
       5e-3},
  };
  for (const Case& c : cases) {
    const std::string problem =
        WriteTempFile(std::string(c.name) + ".yaml",
                      std::string(c.yaml) + "output: " + c.name + ".json\n");
    const test::AppResult solve = RunApp("solve '" + problem + "'");
    ASSERT_EQ(solve.status, 0) << solve.err;
    EXPECT_NE(solve.out.find("width"), std::string::npos) << solve.out;
    EXPECT_NE(solve.out.find("ceres: CONVERGENCE"), std::string::npos)
        << solve.out;
    const std::string model = dir_ + "/" + c.name + ".json";
    ASSERT_TRUE(FileExists(model));
    const nlohmann::json json = nlohmann::json::parse(ReadFile(model));
    EXPECT_TRUE(json["hyperparameters"]["width"].is_number());
    EXPECT_TRUE(json["hyperparameters"]["regularization"].is_number());
    EXPECT_TRUE(json["hyperparameters"]["centres"].is_number_integer());
    EXPECT_EQ(json["model"]["type"], "rbf_potential");

    const test::AppResult evaluate =
        RunApp("evaluate --model '" + model + "' --data '" + dir_ +
               "/quadratic2.csv'");
    ASSERT_EQ(evaluate.status, 0) << evaluate.err;
    const double nupe = Metric(evaluate.out, "nUPE");
    std::printf("[ accuracy ] end-to-end %s: %s", c.name, evaluate.out.c_str());
    EXPECT_GE(nupe, 0.0) << evaluate.out;
    EXPECT_LT(nupe, c.max_nupe) << evaluate.out;
    EXPECT_GE(Metric(evaluate.out, "nCPE"), 0.0) << evaluate.out;
    EXPECT_GE(Metric(evaluate.out, "potential_error"), 0.0) << evaluate.out;

    const std::string out = dir_ + "/" + c.name + "_predicted.csv";
    const test::AppResult predict =
        RunApp("predict --model '" + model + "' --input '" + dir_ +
               "/quadratic2.csv' --output '" + out + "'");
    ASSERT_EQ(predict.status, 0) << predict.err;
    const std::string predicted = ReadFile(out);
    EXPECT_EQ(predicted.rfind("x1,x2,x3,a1,a2,a3,phi", 0), 0u)
        << predicted.substr(0, 80);
  }
}

TEST_F(PotentialEndToEnd, BadInputIsOneErrorLineAndNoModel) {
  // All-zero actions under the unknown projection.
  const std::string data = WriteTempFile(
      "zero.csv", "x1,x2,u1,u2\n0,0,0,0\n1,0,0,0\n0,1,0,0\n1,1,0,0\n");
  const std::string problem =
      WriteTempFile("zero.yaml",
                    "data: zero.csv\nmethod: potential\nprojection: unknown\n"
                    "output: zero.json\n");
  const test::AppResult r = RunApp("solve '" + problem + "'");
  EXPECT_EQ(r.status, 1);
  EXPECT_EQ(r.err.rfind("error: ", 0), 0u) << r.err;
  EXPECT_NE(r.err.find("zero.csv"), std::string::npos) << r.err;
  EXPECT_FALSE(FileExists(dir_ + "/zero.json"));
  // integrate without trajectories.
  const std::string no_traj =
      WriteTempFile("notraj.yaml",
                    "data: zero.csv\nmethod: integrate\noutput: notraj.json\n");
  const test::AppResult r2 = RunApp("solve '" + no_traj + "'");
  EXPECT_EQ(r2.status, 1) << r2.out;
  EXPECT_EQ(r2.err.rfind("error: ", 0), 0u) << r2.err;
  EXPECT_FALSE(FileExists(dir_ + "/notraj.json"));
  (void)data;
}

}  // namespace
}  // namespace nullspace
