// Numerical edge cases for every method, run through `nullspace solve` as a
// user would: each ends with a clear error (status 1, one "error:" line
// naming the file, no signal) or with a documented degenerate answer whose
// model reads back and predicts finite values.
//
// | case                          | potential | integrate | policy | euclid |
// |-------------------------------|-----------|-----------|--------|--------|
// | D = 1                         | a ≈ truth | a ≈ truth | ≈      | ≈      |
// | a single sample               | error "every sample is at the same state"
// (all) | | a single trajectory           | solves    | solves    | solves |
// solves | | all samples at one state      | error "every sample is at the same
// state" (all) | | all actions zero              | error "every action u is
// zero" (all)      | | N = 0 everywhere (known)      | error "every projection
// N is zero"        | | width 1e-300 / 1e300, 0, nan  | error from the problem
// file (all)         | | width 1e-100 / 1e100          | error (singular) |
// error | best constant policy | same | | model dimension ≠ data's      | error
// naming the data file (predict, evaluate) | | fewer samples than parameters |
// solves (ridge) for every method           | | loss_scale 1e-300 (DISABLED)  |
// exit 0 with a ≈ 0 model: a silent wrong answer |

#include <cmath>
#include <string>
#include <vector>

#include "tests/reliability/reliability_util.h"
#include "tests/test_util.h"
#include <nullspace/base/random.h>
#include <nullspace/datasets/io/csv.h>
#include <nullspace/models/model_file.h>

namespace nullspace {
namespace {

using test::FailsCleanly;
using test::FreshDir;
using test::RunApp;

const char* const kMethods[] = {"potential", "integrate", "policy", "euclid"};

// Demonstrations of a = −x (φ = −‖x‖²/2): `trajectories` runs of `steps`
// samples, x_{t+1} = x_t + 0.05 u_t, each run under one random constraint
// N = I − ĉĉᵀ (no constraint when D = 1).
struct Demo {
  int dim = 2;
  int trajectories = 6;
  int steps = 15;
  bool zero_u = false;     // every u = 0
  bool zero_n = false;     // every N = 0 (u stays N_true a)
  bool one_state = false;  // every x the same, constraints differ
  unsigned seed = 5;
};

std::string DemoCsv(const Demo& demo) {
  Random random(demo.seed);
  const int d = demo.dim;
  std::vector<std::string> columns = {"traj"};
  for (const char* p : {"x", "u"}) {
    for (int i = 1; i <= d; ++i) columns.push_back(p + std::to_string(i));
  }
  for (int r = 1; r <= d; ++r) {
    for (int c = 1; c <= d; ++c) {
      columns.push_back("N" + std::to_string(r) + "_" + std::to_string(c));
    }
  }
  std::string text;
  for (size_t i = 0; i < columns.size(); ++i) {
    text += (i ? "," : "") + columns[i];
  }
  text += "\n";
  const std::vector<double> fixed_x(d, 0.3);
  for (int k = 0; k < demo.trajectories; ++k) {
    std::vector<double> x(d), c(d);
    double norm = 0.0;
    for (int i = 0; i < d; ++i) {
      x[i] = random.Uniform(-1.0, 1.0);
      c[i] = random.Normal();
      norm += c[i] * c[i];
    }
    norm = std::sqrt(norm);
    RowMatrix n = RowMatrix::Identity(d, d);
    if (d > 1) {
      for (int r = 0; r < d; ++r) {
        for (int s = 0; s < d; ++s) n(r, s) -= c[r] * c[s] / (norm * norm);
      }
    }
    for (int t = 0; t < demo.steps; ++t) {
      if (demo.one_state) x = fixed_x;
      std::vector<double> u(d, 0.0);
      for (int r = 0; r < d; ++r) {
        for (int s = 0; s < d; ++s) u[r] += n(r, s) * -x[s];
      }
      std::string line = std::to_string(k);
      auto put = [&](double v) {
        line += ",";
        AppendCsvNumber(v, &line);
      };
      for (int i = 0; i < d; ++i) put(x[i]);
      for (int i = 0; i < d; ++i) put(demo.zero_u ? 0.0 : u[i]);
      for (int r = 0; r < d; ++r) {
        for (int s = 0; s < d; ++s) put(demo.zero_n ? 0.0 : n(r, s));
      }
      text += line + "\n";
      for (int i = 0; i < d; ++i) x[i] += 0.05 * u[i];
    }
  }
  return text;
}

struct SolveRun {
  test::AppResult result;
  std::string dir, data, problem, model;
};

// Writes train.csv and problem.yaml ("data", "method", `extra` keys) into a
// fresh folder and runs `nullspace solve`.
SolveRun Solve(const std::string& name, const std::string& method,
               const std::string& csv, const std::string& extra = "") {
  SolveRun run;
  run.dir = FreshDir(name + "_" + method);
  run.data = run.dir + "/train.csv";
  run.problem = run.dir + "/problem.yaml";
  run.model = run.dir + "/model.json";
  test::WriteTempFile(name + "_" + method + "/train.csv", csv);
  test::WriteTempFile(name + "_" + method + "/problem.yaml",
                      "data: train.csv\nmethod: " + method +
                          "\noutput: model.json\n" +
                          (extra.find("solver:") == std::string::npos
                               ? "solver:\n  threads: 1\n"
                               : "") +
                          extra);
  run.result = RunApp("solve '" + run.problem + "'");
  return run;
}

// The model was written, reads back, and predicts finite values at `x`
// (a D-vector); returns the prediction.
std::vector<double> ExpectFiniteModel(const SolveRun& run,
                                      const std::vector<double>& x) {
  EXPECT_EQ(run.result.signal, 0);
  EXPECT_EQ(run.result.status, 0) << run.result.err;
  if (run.result.status != 0) return {};
  const ModelFile file = ReadModelFile(run.model);
  EXPECT_EQ(file.dim(), static_cast<int>(x.size()));
  std::vector<double> a(x.size());
  file.model->Evaluate(x.data(), a.data());
  for (const double v : a) EXPECT_TRUE(std::isfinite(v)) << run.problem;
  return a;
}

// Skips the test for methods not in this build yet.
#define SKIP_IF_UNAVAILABLE(run)                                            \
  if ((run).result.err.find("is not available yet") != std::string::npos) { \
    GTEST_SKIP() << (run).result.err;                                       \
  }

TEST(EdgeCase, OneDimension) {
  Demo demo;
  demo.dim = 1;
  for (const char* method : kMethods) {
    SCOPED_TRACE(method);
    const SolveRun run = Solve("d1", method, DemoCsv(demo));
    if (run.result.err.find("is not available yet") != std::string::npos) {
      continue;
    }
    const std::vector<double> a = ExpectFiniteModel(run, {0.3});
    if (!a.empty()) {
      EXPECT_NEAR(a[0], -0.3, 0.1);
    }
  }
}

// What a case must end in.
enum class Expect {
  kSolves,  // status 0, a finite model
  kError,   // status 1, one "error:" line naming the data file
  kEither,  // one of the two (not yet pinned for this method)
};

struct EdgeCaseRow {
  const char* name;
  const char* method;
  Demo demo;
  const char* extra;  // more problem-file keys
  Expect expect;
  // With kSolves: a at x = (0.3, …) must be within `tolerance` of −x
  // (0 skips the check).
  double tolerance = 0.0;
};

Demo Single() {
  Demo d;
  d.trajectories = 1;
  d.steps = 1;
  return d;
}
Demo OneTrajectory() {
  Demo d;
  d.trajectories = 1;
  d.steps = 30;
  return d;
}
Demo OneState() {
  Demo d;
  d.one_state = true;
  return d;
}
Demo Few() {
  Demo d;
  d.trajectories = 1;
  d.steps = 5;
  return d;
}

std::vector<EdgeCaseRow> EdgeCaseRows() {
  const char* fixed_k = "model:\n  centres: 50\n";
  const char* tiny = "model:\n  width: 1e-100\n";
  const char* huge = "model:\n  width: 1e100\n";
  return {
      // One sample is one state: nothing fixes a model away from it, the
      // same rule for every method (datasets/training_checks.h).
      {"single", "potential", Single(), "", Expect::kError},
      {"single", "integrate", Single(), "", Expect::kError},
      {"single", "policy", Single(), "", Expect::kError},
      {"single", "euclid", Single(), "", Expect::kError},
      {"one_trajectory", "potential", OneTrajectory(), "", Expect::kSolves},
      {"one_trajectory", "integrate", OneTrajectory(), "", Expect::kSolves},
      {"one_trajectory", "policy", OneTrajectory(), "", Expect::kSolves},
      {"one_trajectory", "euclid", OneTrajectory(), "", Expect::kSolves},
      // Every sample at x = (0.3, 0.3) under 6 different constraints: a
      // there is determined (Euclid's theorem), but no model over the state
      // space is (no length scale, no held-out state): an error for every
      // method, as for integrate, where nothing moves.
      {"one_state", "potential", OneState(), "", Expect::kError},
      {"one_state", "policy", OneState(), "", Expect::kError},
      {"one_state", "euclid", OneState(), "", Expect::kError},
      {"one_state", "integrate", OneState(), "", Expect::kError},
      // A ridge-regularised fit of 50 centres to 5 samples: finite.
      {"few", "potential", Few(), fixed_k, Expect::kSolves},
      {"few", "integrate", Few(), fixed_k, Expect::kSolves},
      {"few", "policy", Few(), fixed_k, Expect::kSolves},
      {"few", "euclid", Few(), fixed_k, Expect::kSolves},
      // Widths the problem file accepts but that make every feature 0 (or
      // every feature 1): singular, an error rather than NaN.
      {"tiny_width", "potential", Demo(), tiny, Expect::kError},
      {"tiny_width", "integrate", Demo(), tiny, Expect::kError},
      // The normalised RBF policy degenerates to the best constant policy
      // (every ψ 0, or every ψ 1), and the report shows the poor fit
      // (relative squared residual ≈ 0.9).
      {"tiny_width", "policy", Demo(), tiny, Expect::kSolves},
      {"tiny_width", "euclid", Demo(), tiny, Expect::kSolves},
      {"huge_width", "potential", Demo(), huge, Expect::kError},
      {"huge_width", "integrate", Demo(), huge, Expect::kError},
      {"huge_width", "policy", Demo(), huge, Expect::kSolves},
      {"huge_width", "euclid", Demo(), huge, Expect::kSolves},
  };
}

TEST(EdgeCase, Table) {
  int ran = 0;
  for (const EdgeCaseRow& row : EdgeCaseRows()) {
    SCOPED_TRACE(std::string(row.name) + " / " + row.method);
    const SolveRun run =
        Solve(row.name, row.method, DemoCsv(row.demo), row.extra);
    if (run.result.err.find("is not available yet") != std::string::npos) {
      continue;
    }
    ++ran;
    EXPECT_EQ(run.result.signal, 0) << run.result.err;
    const bool solved = run.result.status == 0;
    if (row.expect == Expect::kError ||
        (row.expect == Expect::kEither && !solved)) {
      EXPECT_TRUE(FailsCleanly(run.result, run.dir));
      EXPECT_FALSE(test::FileExists(run.model));
      continue;
    }
    const std::vector<double> x(static_cast<size_t>(row.demo.dim), 0.3);
    const std::vector<double> a = ExpectFiniteModel(run, x);
    if (row.tolerance > 0.0 && !a.empty()) {
      for (const double v : a) EXPECT_NEAR(v, -0.3, row.tolerance);
    }
  }
  if (ran == 0) GTEST_SKIP() << "no method available in this build";
}

// DISABLED: a silent wrong answer, not in files this suite's author owns.
// `solver.loss: huber` with `loss_scale: 1e-300` (accepted: any value > 0)
// makes every robust gradient ~1e-300, Ceres stops at once on its gradient
// tolerance ("CONVERGENCE after 1 iterations") and `solve` exits 0 with a
// model whose a(0.3, 0.3) ≈ (−2e-12, −2e-12) instead of ≈ (−0.3, −0.3)
// (potential, integrate; policy and euclid give ≈ −7e-11).
// Scales down to 1e-12 still fit; 1e-14 already gives (−0.04, −0.05).
// The fix belongs in the Ceres options (gradient tolerance relative to the
// loss scale) or as a lower bound on loss_scale in the problem file.
TEST(EdgeCase, TinyLossScaleStillFits) {
  for (const char* method : kMethods) {
    SCOPED_TRACE(method);
    const SolveRun run = Solve("tiny_loss_scale", method, DemoCsv(Demo()),
                               "solver:\n  loss: huber\n  loss_scale: 1e-300\n"
                               "  threads: 1\n");
    if (run.result.err.find("is not available yet") != std::string::npos) {
      continue;
    }
    if (run.result.status != 0) {
      EXPECT_TRUE(FailsCleanly(run.result, run.dir));
      continue;
    }
    const std::vector<double> a = ExpectFiniteModel(run, {0.3, 0.3});
    for (const double v : a) EXPECT_NEAR(v, -0.3, 0.1);
  }
}

TEST(EdgeCase, AllActionsZeroIsAnError) {
  Demo demo;
  demo.zero_u = true;
  for (const char* method : kMethods) {
    const SolveRun run = Solve("zero_u", method, DemoCsv(demo));
    EXPECT_TRUE(FailsCleanly(run.result, run.data)) << method;
    EXPECT_NE(run.result.err.find("every action u is zero"), std::string::npos)
        << run.result.err;
    EXPECT_FALSE(test::FileExists(run.model));
  }
}

TEST(EdgeCase, NoDegreeOfFreedomAnywhereIsAnError) {
  Demo demo;
  demo.zero_n = true;
  for (const char* method : {"potential", "policy"}) {
    const SolveRun run =
        Solve("zero_n", method, DemoCsv(demo), "projection: known\n");
    EXPECT_TRUE(FailsCleanly(run.result, run.data)) << method;
    EXPECT_NE(run.result.err.find("every projection N is zero"),
              std::string::npos)
        << run.result.err;
  }
  // Consistent data: N = 0 forces u = N a = 0 too.
  demo.zero_u = true;
  for (const char* method : kMethods) {
    const SolveRun run = Solve("zero_nu", method, DemoCsv(demo));
    EXPECT_TRUE(FailsCleanly(run.result, run.data)) << method;
  }
}

TEST(EdgeCase, IntegrateNeedsAStep) {
  Demo demo;
  demo.steps = 1;
  const SolveRun run = Solve("no_step", "integrate", DemoCsv(demo));
  EXPECT_TRUE(FailsCleanly(run.result, run.data));
  EXPECT_NE(run.result.err.find("two consecutive samples"), std::string::npos)
      << run.result.err;
}

TEST(EdgeCase, WidthsBeyondDoubleRangeAreRejected) {
  const std::string csv = DemoCsv(Demo());
  for (const char* width : {"1e-300", "1e300", "0", "-1", "nan", "inf"}) {
    const SolveRun run = Solve("width", "potential", csv,
                               std::string("model:\n  width: ") + width + "\n");
    EXPECT_TRUE(FailsCleanly(run.result, run.problem)) << width;
    EXPECT_NE(run.result.err.find("model.width"), std::string::npos)
        << run.result.err;
  }
}

TEST(EdgeCase, ModelDimensionDiffersFromTheData) {
  const std::string dir = FreshDir("dim_mismatch");
  const std::string model = test::WriteSmallModel(dir + "/model.json", 2);
  const std::string data = dir + "/test.csv";
  WriteCsv(data, {"x1", "x2", "x3", "a1", "a2", "a3"},
           RowMatrix::Constant(2, 6, 0.1));
  EXPECT_TRUE(FailsCleanly(RunApp("predict --model '" + model + "' --input '" +
                                  data + "' --output '" + dir + "/out.csv'"),
                           data));
  EXPECT_TRUE(FailsCleanly(
      RunApp("evaluate --model '" + model + "' --data '" + data + "'"), data));
  EXPECT_FALSE(test::FileExists(dir + "/out.csv"));
}

}  // namespace
}  // namespace nullspace
