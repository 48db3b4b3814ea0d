// Problem files: every key validated, errors name file:line:column and key.
#include <gtest/gtest.h>

#include "tests/test_util.h"
#include <nullspace/base/error.h>
#include <nullspace/problems/problem_file.h>

namespace nullspace {
namespace {

std::string ErrorOf(const std::string& text) {
  try {
    ParseProblem(text, "/p/problem.yaml");
  } catch (const InputError& e) {
    return e.what();
  }
  return "";
}

TEST(ProblemFile, ReadsEveryKeyAndResolvesPaths) {
  const ProblemSpec spec = ParseProblem(
      "data: train.csv\n"
      "method: euclid\n"
      "projection: unknown\n"
      "integration: euler\n"
      "tolerance: 1e-6\n"
      "reconstructed: recon.csv\n"
      "seed: 7\n"
      "model:\n"
      "  type: rbf\n"
      "  centres: 50\n"
      "  width: 0.25\n"
      "  regularization: 0\n"
      "  penalty: ridge\n"
      "solver:\n"
      "  loss: huber\n"
      "  loss_scale: 0.5\n"
      "  max_iterations: 20\n"
      "  threads: 2\n"
      "  linear_solver: sparse_normal_cholesky\n"
      "output: /abs/model.json\n",
      "/p/q/problem.yaml");
  EXPECT_EQ(spec.data, "/p/q/train.csv");
  EXPECT_EQ(spec.method, Method::kEuclid);
  EXPECT_EQ(spec.projection, ProjectionMode::kUnknown);
  EXPECT_EQ(spec.integration, IntegrationRule::kEuler);
  EXPECT_EQ(spec.tolerance, 1e-6);
  EXPECT_EQ(spec.reconstructed, "/p/q/recon.csv");
  EXPECT_EQ(spec.seed, 7u);
  EXPECT_EQ(spec.model.centres, 50);
  EXPECT_EQ(spec.model.width, 0.25);
  EXPECT_EQ(spec.model.regularization, 0.0);
  EXPECT_EQ(spec.model.penalty, PenaltyKind::kRidge);
  EXPECT_EQ(spec.solver.loss, LossKind::kHuber);
  EXPECT_EQ(spec.solver.loss_scale, 0.5);
  EXPECT_EQ(spec.solver.max_iterations, 20);
  EXPECT_EQ(spec.solver.threads, 2);
  EXPECT_EQ(spec.solver.linear_solver, LinearSolverKind::kSparseNormalCholesky);
  EXPECT_EQ(spec.output, "/abs/model.json");
}

TEST(ProblemFile, DefaultsAndAuto) {
  const ProblemSpec spec = ParseProblem(
      "data: d.csv\nmethod: potential\nmodel: {centres: auto, width: auto, "
      "regularization: auto}\n",
      "problem.yaml");
  EXPECT_EQ(spec.data, "d.csv");
  EXPECT_EQ(spec.projection, ProjectionMode::kAuto);
  EXPECT_EQ(spec.integration, IntegrationRule::kTrapezoid);
  EXPECT_FALSE(spec.model.centres.has_value());
  EXPECT_FALSE(spec.model.width.has_value());
  EXPECT_FALSE(spec.model.regularization.has_value());
  EXPECT_EQ(spec.model.penalty, PenaltyKind::kAuto);
  EXPECT_EQ(spec.solver.loss, LossKind::kNone);
  EXPECT_EQ(spec.output, "model.json");
}

TEST(ProblemFile, RejectsEveryBadInputNamingKeyAndPlace) {
  struct Case {
    const char* text;
    const char* prefix;    // file:line:column expected at the start
    const char* fragment;  // in the message
  };
  const Case cases[] = {
      {"data: d.csv\nmethod: potential\nmodle: {}\n", "/p/problem.yaml:3:1",
       "'modle' is not a known key"},
      {"data: d.csv\nmethod: potential\nmodel:\n  widht: 1\n",
       "/p/problem.yaml:4:3", "'model.widht' is not a known key"},
      {"data: d.csv\nmethod: potenial\n", "/p/problem.yaml:2:9",
       "'method' must be 'potential', 'integrate', 'policy', 'euclid', "
       "'component' or 'constraint'"},
      {"method: potential\n", "/p/problem.yaml", "'data' is missing"},
      {"data: d.csv\n", "/p/problem.yaml", "'method' is missing"},
      {"data: d.csv\nmethod: potential\nmodel:\n  width: -1\n",
       "/p/problem.yaml:4:10", "'model.width' must be a length > 0 or auto"},
      {"data: d.csv\nmethod: potential\nmodel:\n  width: 0\n",
       "/p/problem.yaml:4:10", "'model.width'"},
      {"data: d.csv\nmethod: potential\nmodel:\n  centres: 2.5\n",
       "/p/problem.yaml:4:12", "'model.centres' must be a count"},
      {"data: d.csv\nmethod: potential\nmodel:\n  centres: [1, 2]\n",
       "/p/problem.yaml:4:12", "must be a single value"},
      {"data: d.csv\nmethod: potential\nmodel:\n  penalty: l2\n",
       "/p/problem.yaml:4:12",
       "'model.penalty' must be 'auto', 'rkhs' or 'ridge'"},
      {"data: d.csv\nmethod: potential\nsolver:\n  loss: l1\n",
       "/p/problem.yaml:4:9",
       "'solver.loss' must be 'none', 'huber' or 'cauchy'"},
      {"data: d.csv\nmethod: potential\nsolver:\n  max_iterations: 0\n",
       "/p/problem.yaml:4:19", "'solver.max_iterations'"},
      {"data: d.csv\nmethod: potential\nsolver:\n  threads: -1\n",
       "/p/problem.yaml:4:12", "'solver.threads'"},
      {"data: d.csv\nmethod: potential\nsolver:\n  loss_scale: nan\n",
       "/p/problem.yaml:4:15", "'solver.loss_scale'"},
      {"data: d.csv\nmethod: potential\ntolerance: -1\n",
       "/p/problem.yaml:3:12", "'tolerance' must be a number >= 0"},
      {"data: d.csv\nmethod: potential\nprojection: maybe\n",
       "/p/problem.yaml:3:13", "'projection' must be"},
      {"data: d.csv\nmethod: potential\nintegration: rk4\n",
       "/p/problem.yaml:3:14", "'integration' must be"},
      {"data: d.csv\nmethod: potential\nmodel: rbf\n", "/p/problem.yaml:3:8",
       "'model' must be a mapping"},
      {"data: d.csv\nmethod: potential\nmethod: policy\n",
       "/p/problem.yaml:3:1", "appears twice"},
      {"data:\nmethod: potential\n", "/p/problem.yaml:1:1",
       "'data' has no value"},
      {"- data\n- method\n", "/p/problem.yaml", "must be a mapping"},
      {"data: [d.csv\n", "/p/problem.yaml:", "not valid YAML"},
      {"", "/p/problem.yaml", "must be a mapping"},
  };
  for (const Case& c : cases) {
    const std::string error = ErrorOf(c.text);
    EXPECT_EQ(error.rfind(c.prefix, 0), 0u) << c.text << " -> " << error;
    EXPECT_NE(error.find(c.fragment), std::string::npos)
        << c.text << " -> " << error;
  }
}

TEST(ProblemFile, EnumNamesRoundTrip) {
  for (Method m : {Method::kPotential, Method::kIntegrate, Method::kPolicy,
                   Method::kEuclid}) {
    Method back;
    ASSERT_TRUE(FromString(ToString(m), &back));
    EXPECT_EQ(back, m);
  }
  for (PenaltyKind p :
       {PenaltyKind::kAuto, PenaltyKind::kRkhs, PenaltyKind::kRidge}) {
    PenaltyKind back;
    ASSERT_TRUE(FromString(ToString(p), &back));
    EXPECT_EQ(back, p);
  }
  LossKind loss;
  EXPECT_FALSE(FromString("huberr", &loss));
}

TEST(ProblemFile, AppReportsMissingDataFileAndUnknownKey) {
  const std::string missing = test::WriteTempFile(
      "missing_data.yaml", "data: nowhere.csv\nmethod: potential\n");
  test::AppResult result = test::RunApp("solve " + missing);
  EXPECT_EQ(result.status, 1);
  EXPECT_EQ(result.err.rfind(
                "error: " + test::TempDir() + "/nowhere.csv: cannot open", 0),
            0u)
      << result.err;
  const std::string unknown = test::WriteTempFile(
      "unknown_key.yaml", "data: d.csv\nmethod: potential\nsovler: {}\n");
  result = test::RunApp("solve " + unknown);
  EXPECT_EQ(result.status, 1);
  EXPECT_EQ(result.err,
            "error: " + unknown +
                ":3:1: 'sovler' is not a known key (known here: "
                "columns, constraint, constraints, data, integration, method, "
                "model, observations, output, "
                "projection, reconstructed, robot, seed, solver, "
                "tolerance)\n");
}

}  // namespace
}  // namespace nullspace
