// The one place that chooses how a linear least-squares fit is solved, with
// every threshold the choice uses:
//
//   ChooseSolverPath    the RBF potential's final fit
//   (solvers/selection/solver_path.h):
//                       accumulated normal equations or a Ceres path, by
//                       loss, Jacobian size and sparsity.
//   ChooseLinearSolver  the Ceres linear solver of every other Ceres fit
//                       (solvers/linalg/ceres_options.h MakeSolverOptions).
//   UsesNormalEquations whether a generic final fit (FitLinearRowsFinal,
//                       solvers/linalg/linear_fit_report.h) skips Ceres.
//
// An explicit `linear_solver` in the problem file is always obeyed;
// normal_equations with a robust loss is an InputError. The two dense
// thresholds are kept as they were (a change would change which models the
// auto settings produce): the generic fits switch DENSE_QR →
// DENSE_NORMAL_CHOLESKY at 10⁸ flops (rows·P²), the RBF path at 2·10⁹.
#ifndef NULLSPACE_SOLVERS_SELECTION_SOLVER_CHOICE_H_
#define NULLSPACE_SOLVERS_SELECTION_SOLVER_CHOICE_H_

#include <ceres/types.h>

#include <cstdint>
#include <string>

#include <nullspace/problems/problem_file.h>

namespace nullspace::internal {

// Ceres stores Jacobian non-zeros in an int: stay below this.
inline constexpr int64_t kCeresNonzeroLimit = int64_t{2000000000};
// Below this many Jacobian entries (rows·P), auto uses Ceres without a loss.
inline constexpr double kSmallJacobian = 2e6;
// Dense Ceres fits: DENSE_QR below this many flops (rows·P²), else
// DENSE_NORMAL_CHOLESKY; generic fits and the RBF potential path.
inline constexpr double kCeresDenseQrFlops = 1e8;
inline constexpr double kRbfDenseQrFlops = 2e9;

enum class SolverPath {
  kNormalEquations,
  kCeresSparse,
  kCeresDenseQr,
  kCeresDenseNormalCholesky,
};
const char* ToString(SolverPath path);

struct SolverPathChoice {
  SolverPath path = SolverPath::kNormalEquations;
  std::string reason;
};

// `rows`: scalar residuals, `parameters`: P, `near_fraction`: mean fraction
// of the P parameters one row touches. Throws InputError (naming `path`)
// for normal_equations with a robust loss and for a Ceres path past the
// non-zero limit.
SolverPathChoice ChooseSolverPath(const SolverSpec& solver, int64_t rows,
                                  int parameters, double near_fraction,
                                  const std::string& path);

// What the linear-solver choice depends on.
struct ProblemShape {
  int64_t residuals = 0;      // scalar residuals
  int64_t parameters = 0;     // total parameters
  bool block_sparse = false;  // many small parameter blocks (integrate)
};

// The Ceres linear solver that `kind` (or, for kAuto, `shape`) selects.
// kNormalEquations has no Ceres counterpart and maps to
// DENSE_NORMAL_CHOLESKY (or SPARSE_NORMAL_CHOLESKY when block sparse).
ceres::LinearSolverType ChooseLinearSolver(LinearSolverKind kind,
                                           const ProblemShape& shape);

// True when a generic final fit solves its normal equations instead of
// calling Ceres (`linear_solver: normal_equations`). Throws InputError naming
// `path` when that is asked with a robust loss.
bool UsesNormalEquations(const SolverSpec& solver, const std::string& path);

}  // namespace nullspace::internal

#endif  // NULLSPACE_SOLVERS_SELECTION_SOLVER_CHOICE_H_
