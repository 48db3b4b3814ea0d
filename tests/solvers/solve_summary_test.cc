// Solve(spec): reads the data itself (or streams it), dispatches, and fills
// the typed summary; the one solver-choice file's thresholds.
#include <gtest/gtest.h>

#include <cmath>
#include <string>

#include "solvers/selection/solver_choice.h"
#include "tests/test_util.h"
#include <nullspace/base/error.h>
#include <nullspace/datasets/dataset.h>
#include <nullspace/datasets/simulation/presets.h>
#include <nullspace/problems/problem_file.h>
#include <nullspace/solvers/solve.h>

namespace nullspace {

using internal::ChooseLinearSolver;
using internal::kCeresDenseQrFlops;
using internal::ProblemShape;
using internal::UsesNormalEquations;

namespace {

TEST(SolveSummaryTest, SolveReadsTheDataAndSummarisesTheFit) {
  SeedExperimentOptions options;
  options.trajectories = 10;
  options.steps = 20;
  const Dataset data = GenerateSeedExperiment(options);
  const std::string dir = test::TempDir();
  WriteDataset(dir + "/data.csv", data);
  const ProblemSpec spec =
      ParseProblem("data: data.csv\nmethod: potential\n", dir + "/p.yaml");

  const SolveResult from_file = Solve(spec);
  const SolveResult in_memory = Solve(spec, ReadDataset(spec.data, {}));
  const SolveSummary& summary = from_file.summary;
  EXPECT_EQ(summary.method, Method::kPotential);
  EXPECT_EQ(summary.projection, ProjectionMode::kKnown);  // N columns present
  EXPECT_EQ(summary.samples, data.size());
  EXPECT_EQ(summary.dim, data.dim);
  EXPECT_FALSE(summary.streamed);
  EXPECT_GE(summary.read_seconds, 0.0);
  EXPECT_LT(in_memory.summary.read_seconds, 0.0);  // not read by Solve
  EXPECT_TRUE(summary.converged);
  EXPECT_EQ(summary.converged, from_file.converged);
  EXPECT_FALSE(summary.solver_path.empty());
  EXPECT_TRUE(std::isfinite(summary.relative_residual));
  EXPECT_LT(summary.relative_residual, 1e-2);
  // Same model whichever overload; FullReport = data line + solver lines,
  // the deprecated `report` the solver lines alone.
  EXPECT_EQ(from_file.model.training["samples"],
            in_memory.model.training["samples"]);
  EXPECT_EQ(summary.solver_report, from_file.report);
  EXPECT_EQ(summary.FullReport().rfind("data: " + spec.data + " read in ", 0),
            0u);
  EXPECT_NE(summary.FullReport().find(from_file.report), std::string::npos);
  EXPECT_EQ(in_memory.summary.FullReport(), in_memory.report);
  const std::string brief = summary.BriefReport();
  EXPECT_EQ(brief.find('\n'), brief.size() - 1);
  EXPECT_NE(brief.find("potential, projection known, " +
                       std::to_string(data.size()) + " samples"),
            std::string::npos)
      << brief;
  EXPECT_NE(brief.find(", converged"), std::string::npos) << brief;
}

TEST(SolveSummaryTest, MissingDataFileIsAnInputError) {
  const std::string dir = test::TempDir();
  const ProblemSpec spec =
      ParseProblem("data: absent.csv\nmethod: potential\n", dir + "/p.yaml");
  EXPECT_THROW(Solve(spec), InputError);
}

TEST(SolverChoiceTest, CeresDenseSolverSwitchesAtItsFlopThreshold) {
  ProblemShape shape;
  shape.parameters = 100;
  shape.residuals = static_cast<int64_t>(kCeresDenseQrFlops / 1e4) - 1;
  EXPECT_EQ(ChooseLinearSolver(LinearSolverKind::kAuto, shape),
            ceres::DENSE_QR);
  shape.residuals += 2;
  EXPECT_EQ(ChooseLinearSolver(LinearSolverKind::kAuto, shape),
            ceres::DENSE_NORMAL_CHOLESKY);
  shape.block_sparse = true;
  EXPECT_EQ(ChooseLinearSolver(LinearSolverKind::kAuto, shape),
            ceres::DENSE_SCHUR);
  EXPECT_EQ(ChooseLinearSolver(LinearSolverKind::kDenseQr, shape),
            ceres::DENSE_QR);
}

TEST(SolverChoiceTest, NormalEquationsAreExplicitAndHaveNoRobustLoss) {
  SolverSpec solver;
  EXPECT_FALSE(UsesNormalEquations(solver, "p.yaml"));
  solver.linear_solver = LinearSolverKind::kNormalEquations;
  EXPECT_TRUE(UsesNormalEquations(solver, "p.yaml"));
  solver.loss = LossKind::kHuber;
  EXPECT_THROW(UsesNormalEquations(solver, "p.yaml"), InputError);
}

}  // namespace
}  // namespace nullspace
