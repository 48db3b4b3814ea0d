#include "solvers/linalg/ceres_linear_fit.h"

#include <ceres/ceres.h>
#include <glog/logging.h>

#include <cmath>

#include "problems/rows/linear_rows_cost.h"
#include "problems/rows/ridge_cost.h"
#include "solvers/linalg/ceres_options.h"

namespace nullspace::internal {

CeresLinearFit FitLinearRowsWithCeres(const LinearRows& rows, double ridge,
                                      const SolverSpec& solver,
                                      const VectorXd& initial) {
  const int p = rows.num_parameters();
  CeresLinearFit fit;
  fit.w = initial.size() == p ? initial : VectorXd::Zero(p);
  int64_t total_rows = 0;
  for (int64_t n = 0; n < rows.num_samples(); ++n)
    total_rows += rows.EquationCount(n);
  CHECK_GT(total_rows, 0);

  ceres::Problem::Options problem_options;
  ceres::Problem problem(problem_options);
  // A robust loss ρ_a(s) = a²·ρ_1(s/a²): solve with residuals / a and the
  // unit loss — the same minimiser, with Ceres' tolerances relative to a.
  const double scale = ResidualScale(solver);
  AddLinearRowsResiduals(rows, fit.w.data(), MakeUnitScaleLoss(solver),
                         kSamplesPerResidualBlock, &problem, scale);
  if (ridge > 0.0) {
    problem.AddResidualBlock(
        new RidgeCost(
            p, scale * std::sqrt(ridge * static_cast<double>(total_rows))),
        nullptr, fit.w.data());
  }
  const ProblemShape shape{total_rows + (ridge > 0.0 ? p : 0), p, false};
  const ceres::Solver::Options options = MakeSolverOptions(solver, shape);
  SolveQuietly(options, &problem, &fit.summary);
  fit.converged = Converged(fit.summary) && fit.w.allFinite();
  fit.report = DescribeSummary(fit.summary);
  return fit;
}

}  // namespace nullspace::internal
