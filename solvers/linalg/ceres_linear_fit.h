// Fits the parameters of a `LinearRows` problem (problems/rows/linear_rows.h)
// with Ceres, through the analytic cost function LinearRowsCost:
//
//     minimise ½ Σ_n ρ(‖B_n w − y_n‖²) + ½ λ·R·‖w‖²
//
// with ρ the problem file's loss (identity for `none`) and R the total
// number of rows, so that with ρ = identity this is exactly the objective
// of solvers/linalg/linear_least_squares.h (times R/2) and both paths agree.
// The ridge is its own residual block, never robustified.
//
//   CeresLinearFit fit = FitLinearRowsWithCeres(rows, ridge, spec.solver,
//                                               initial_w);
//   if (!fit.converged) report += "...";  // fit.report already says so
#ifndef NULLSPACE_SOLVERS_LINALG_CERES_LINEAR_FIT_H_
#define NULLSPACE_SOLVERS_LINALG_CERES_LINEAR_FIT_H_

#include <ceres/solver.h>

#include <string>

#include "problems/rows/linear_rows.h"
#include <nullspace/base/matrix.h>
#include <nullspace/problems/problem_file.h>

namespace nullspace::internal {

struct CeresLinearFit {
  VectorXd w;                      // the fitted parameters
  bool converged = false;          // Converged(summary)
  ceres::Solver::Summary summary;  // Ceres' own summary
  std::string report;              // DescribeSummary(summary)
};

// Samples per residual block without a robust loss (with one, 1).
inline constexpr int kSamplesPerResidualBlock = 64;

// `initial` (P values) is the starting point; zeros when empty. Requires at
// least one row. Never throws on a failed solve: `converged` is false and
// the report says why.
CeresLinearFit FitLinearRowsWithCeres(const LinearRows& rows, double ridge,
                                      const SolverSpec& solver,
                                      const VectorXd& initial = VectorXd());

}  // namespace nullspace::internal

#endif  // NULLSPACE_SOLVERS_LINALG_CERES_LINEAR_FIT_H_
