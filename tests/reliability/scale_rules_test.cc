// The data rules of datasets/training_checks.h are the same for every
// method and do not depend on the data's units: through `nullspace solve`,
// each case below ends the same way for potential, integrate, policy and
// euclid (issue 15, items 8 and 12).
//
// | data                                  | every method                      |
// |---------------------------------------|-----------------------------------|
// | u = 1e300 on two of three samples     | error "too large", no abort       |
// | u × 1e200                             | error "too large" (a reason)      |
// | u × 1e-300                            | error "too small"                 |
// | x × 1e200                             | error "too large" (states)        |
// | every state identical                 | error "at the same state"         |
// | u × 1e-50, u × 1e50                   | fitted: the same model, scaled    |

#include <cmath>
#include <string>
#include <vector>

#include "tests/reliability/reliability_util.h"
#include "tests/test_util.h"
#include <nullspace/base/error.h>
#include <nullspace/datasets/io/csv.h>
#include <nullspace/datasets/metrics.h>
#include <nullspace/models/model_file.h>

namespace nullspace {
namespace {

using test::FailsCleanly;
using test::FreshDir;
using test::RunApp;

const char* const kMethods[] = {"potential", "integrate", "policy", "euclid"};

// Three trajectories of a = −x in 2-D under N = I − ĉĉᵀ, with u scaled by
// `u_scale`, x by `x_scale`; `same_state` puts every sample at (0.3, −0.2).
std::string Demonstrations(double u_scale, double x_scale = 1.0,
                           bool same_state = false) {
  std::string text = "traj,x1,x2,u1,u2,N1_1,N1_2,N2_1,N2_2\n";
  const double directions[3][2] = {{1.0, 0.0}, {0.6, 0.8}, {0.0, 1.0}};
  for (int k = 0; k < 3; ++k) {
    const double c0 = directions[k][0], c1 = directions[k][1];
    const double n[2][2] = {{1 - c0 * c0, -c0 * c1}, {-c1 * c0, 1 - c1 * c1}};
    double x[2] = {0.9 - 0.5 * k, -0.7 + 0.6 * k};
    for (int t = 0; t < 12; ++t) {
      if (same_state) {
        x[0] = 0.3;
        x[1] = -0.2;
      }
      const double u[2] = {-(n[0][0] * x[0] + n[0][1] * x[1]),
                           -(n[1][0] * x[0] + n[1][1] * x[1])};
      std::string line = std::to_string(k);
      auto put = [&](double v) {
        line += ",";
        AppendCsvNumber(v, &line);
      };
      put(x_scale * x[0]);
      put(x_scale * x[1]);
      put(u_scale * u[0]);
      put(u_scale * u[1]);
      put(n[0][0]);
      put(n[0][1]);
      put(n[1][0]);
      put(n[1][1]);
      text += line + "\n";
      x[0] += 0.1 * u[0];
      x[1] += 0.1 * u[1];
    }
  }
  return text;
}

struct SolveRun {
  test::AppResult result;
  std::string dir, model;
};

SolveRun Solve(const std::string& name, const std::string& method,
               const std::string& csv,
               const std::string& projection = "known") {
  SolveRun run;
  run.dir = FreshDir(name + "_" + method + "_" + projection);
  run.model = run.dir + "/model.json";
  test::WriteTempFile(run.dir.substr(test::TempDir().size() + 1) + "/train.csv",
                      csv);
  const std::string problem = test::WriteTempFile(
      run.dir.substr(test::TempDir().size() + 1) + "/problem.yaml",
      "data: train.csv\nmethod: " + method + "\nprojection: " + projection +
          "\noutput: model.json\nsolver:\n  threads: 1\n");
  run.result = RunApp("solve '" + problem + "'");
  return run;
}

// Every method and both projections end with one clean error that contains
// `says` and names the data file; no model is written.
void ExpectSameErrorEverywhere(const std::string& name, const std::string& csv,
                               const std::string& says) {
  for (const char* method : kMethods) {
    for (const char* projection : {"known", "unknown"}) {
      if (std::string(method) == "integrate" &&
          std::string(projection) == "known") {
        continue;  // integrate has no known-projection variant
      }
      if (std::string(method) == "euclid" &&
          std::string(projection) == "known") {
        continue;  // neither has euclid
      }
      SCOPED_TRACE(std::string(method) + " / " + projection);
      const SolveRun run = Solve(name, method, csv, projection);
      EXPECT_TRUE(FailsCleanly(run.result, "train.csv"));
      EXPECT_NE(run.result.err.find(says), std::string::npos) << run.result.err;
      // No empty reason at the end of the line ("…: \n").
      EXPECT_EQ(run.result.err.find(": \n"), std::string::npos)
          << run.result.err;
      EXPECT_FALSE(test::FileExists(run.model));
    }
  }
}

TEST(ScaleRules, HugeActionsOnTinyDataDoNotAbort) {
  // The data: k-means got no point and CHECK-failed (exit 134).
  const std::string unknown = "x1,u1\n0,1e300\n1,1e300\n2,1\n";
  const std::string known = "x1,u1,N1_1\n0,1e300,1\n1,1e300,1\n2,1,1\n";
  for (const char* method : {"potential", "policy"}) {
    SCOPED_TRACE(method);
    const SolveRun a = Solve("tiny_huge", method, unknown, "unknown");
    EXPECT_TRUE(FailsCleanly(a.result, "train.csv"));
    EXPECT_NE(a.result.err.find("too large"), std::string::npos);
    const SolveRun b = Solve("tiny_huge", method, known, "known");
    EXPECT_TRUE(FailsCleanly(b.result, "train.csv"));
  }
}

TEST(ScaleRules, HugeActionsAreOneErrorForEveryMethod) {
  ExpectSameErrorEverywhere("huge_u", Demonstrations(1e200),
                            "the actions are too large");
}

TEST(ScaleRules, TinyActionsAreOneErrorForEveryMethod) {
  // potential called these "all zero" while policy fitted them.
  ExpectSameErrorEverywhere("tiny_u", Demonstrations(1e-300),
                            "the actions are too small");
}

TEST(ScaleRules, HugeStatesAreAnError) {
  ExpectSameErrorEverywhere("huge_x", Demonstrations(1.0, 1e200),
                            "the states are too large");
}

TEST(ScaleRules, IdenticalStatesCannotDetermineTheModel) {
  // Was: a model with held-out error ≈ 1 (potential, policy, euclid).
  ExpectSameErrorEverywhere("same_x", Demonstrations(1.0, 1.0, true),
                            "every sample is at the same state");
}

TEST(ScaleRules, UnitsInsideTheRangeGiveTheSameModelScaled) {
  // a = −x scaled by s: the predictions at a state scale by s.
  for (const char* method : {"potential", "policy"}) {
    SCOPED_TRACE(method);
    std::vector<double> first;
    for (const double s : {1.0, 1e-50, 1e50}) {
      const SolveRun run = Solve("units", method, Demonstrations(s));
      ASSERT_EQ(run.result.status, 0) << run.result.err;
      const ModelFile file = ReadModelFile(run.model);
      const double x[2] = {0.2, 0.1};
      double a[2];
      file.model->Evaluate(x, a);
      if (first.empty()) {
        first = {a[0], a[1]};
        EXPECT_NEAR(a[0], -0.2, 0.05);
        EXPECT_NEAR(a[1], -0.1, 0.05);
        continue;
      }
      // The same up to the solvers' tolerances (Ceres' are absolute).
      EXPECT_NEAR(a[0] / s, first[0], 1e-5 * std::abs(first[0]));
      EXPECT_NEAR(a[1] / s, first[1], 1e-5 * std::abs(first[1]));
    }
  }
}

// The metrics on any finite data: scaled values, the same ratios.
TEST(ScaleRules, MetricsOnHugeAndTinyValues) {
  RowMatrix truth(4, 2), estimate(4, 2);
  truth << 1, -1, -1, 1, 0.5, 0.25, -0.5, 0.0;
  estimate << 0.9, -1.1, -1, 1.2, 0.5, 0.2, -0.4, 0.1;
  const double base = Nupe(truth, estimate);
  for (const double s : {1e200, -1e200, 1e-200, 1e300}) {
    SCOPED_TRACE(s);
    const RowMatrix t = s * truth, e = s * estimate;
    EXPECT_NEAR(Nupe(t, e), base, 1e-12 * base);  // was "zero variance"
    RowMatrix projection(4, 4);
    for (int n = 0; n < 4; ++n) projection.row(n) << 1, 0, 0, 0;
    EXPECT_NEAR(Ncpe(t, e, projection), Ncpe(truth, estimate, projection),
                1e-12);
  }
  VectorXd phi(3), phi_hat(3);
  phi << 1e200, -1e200, 1e200;
  phi_hat << 0.0, 0.0, 0.0;
  // RMS of (1, −1, 1)·1e200 about its mean 1/3: √(8/9)·1e200. Was inf.
  EXPECT_NEAR(PotentialError(phi, phi_hat), std::sqrt(8.0 / 9.0) * 1e200,
              1e188);
  // A constant truth is still "zero variance", at any scale.
  const RowMatrix constant = RowMatrix::Constant(4, 2, 1e-300);
  EXPECT_THROW(Nupe(constant, estimate), InputError);
  EXPECT_THROW(Nupe(truth, RowMatrix(3, 2)), std::invalid_argument);
}

TEST(ScaleRules, EvaluateReportsAFinitePotentialErrorForHugePhi) {
  const std::string dir = FreshDir("huge_phi");
  const std::string model = test::WriteSmallModel(dir + "/model.json", 1);
  const std::string data = test::WriteTempFile(
      "huge_phi/test.csv", "x1,phi\n0,1e200\n1,-1e200\n2,1e200\n");
  const test::AppResult result =
      RunApp("evaluate --model '" + model + "' --data '" + data + "'");
  EXPECT_EQ(result.status, 0) << result.err;
  EXPECT_EQ(result.out.find("inf"), std::string::npos) << result.out;
  EXPECT_NE(result.out.find("potential_error 9.42"), std::string::npos)
      << result.out;
}

}  // namespace
}  // namespace nullspace
