// Multi-threaded fits give the same result run after run: the normal
// equations by their fixed merge order, Ceres' Schur paths by running on
// one thread (its eliminator adds chunks in the order its threads finish
// them; integrate on 10⁴ samples with 2 threads gave weights up to 3e-5
// apart between runs before).
#include <gtest/gtest.h>

#include "solvers/linalg/ceres_options.h"
#include "solvers/methods/integrate_solver.h"
#include "tests/potential/synthetic_data.h"
#include <nullspace/models/rbf_potential.h>

namespace nullspace {

using internal::FitIntegrate;
using internal::MakeSolverOptions;
using internal::ProblemShape;
using internal::RbfFitOptions;

namespace {

TEST(ReproducibilityTest, CeresSchurPathsRunOnOneThread) {
  SolverSpec solver;
  solver.threads = 2;
  ProblemShape shape;
  shape.residuals = 10000;
  shape.parameters = 300;
  shape.block_sparse = true;
  const ceres::Solver::Options schur = MakeSolverOptions(solver, shape);
  EXPECT_EQ(schur.linear_solver_type, ceres::DENSE_SCHUR);
  EXPECT_EQ(schur.num_threads, 1);
  shape.block_sparse = false;
  const ceres::Solver::Options dense = MakeSolverOptions(solver, shape);
  EXPECT_NE(dense.linear_solver_type, ceres::DENSE_SCHUR);
  EXPECT_EQ(dense.num_threads, 2);
}

TEST(ReproducibilityTest, IntegrateOnTwoThreadsRepeatsBitForBit) {
  test::TrajectoryOptions options;
  options.trajectories = 60;
  options.steps = 30;
  const Dataset data =
      test::MakeTrajectoryData(test::QuadraticPotential, options);
  ProblemSpec spec;
  spec.path = "problem.yaml";
  spec.method = Method::kIntegrate;
  spec.model.centres = 40;
  spec.solver.threads = 2;  // auto: Ceres DENSE_SCHUR at this size
  const SolveResult first = FitIntegrate(spec, data, RbfFitOptions());
  ASSERT_EQ(first.model.training["solver"], "ceres");
  const auto& w = static_cast<const RbfPotential&>(*first.model.model);
  for (int run = 0; run < 3; ++run) {
    const SolveResult again = FitIntegrate(spec, data, RbfFitOptions());
    const auto& v = static_cast<const RbfPotential&>(*again.model.model);
    EXPECT_EQ(v.weights(), w.weights()) << "run " << run;
  }
}

}  // namespace
}  // namespace nullspace
