#include "solvers/selection/solver_choice.h"

#include <algorithm>
#include <cstdio>

#include <nullspace/base/error.h>

namespace nullspace::internal {
namespace {

void ThrowNormalEquationsWithLoss(const std::string& path) {
  ThrowInputError(path,
                  "linear_solver: normal_equations has no robust loss; "
                  "use loss: none or another linear solver");
}

}  // namespace

const char* ToString(SolverPath path) {
  switch (path) {
    case SolverPath::kNormalEquations:
      return "normal_equations";
    case SolverPath::kCeresSparse:
      return "ceres_sparse_normal_cholesky";
    case SolverPath::kCeresDenseQr:
      return "ceres_dense_qr";
    case SolverPath::kCeresDenseNormalCholesky:
      return "ceres_dense_normal_cholesky";
  }
  return "?";
}

SolverPathChoice ChooseSolverPath(const SolverSpec& solver, int64_t rows,
                                  int parameters, double near_fraction,
                                  const std::string& path) {
  SolverPathChoice choice;
  const bool robust = solver.loss != LossKind::kNone;
  const double dense_nonzeros = static_cast<double>(rows) * parameters;
  const double sparse_nonzeros =
      static_cast<double>(rows) *
      std::min(1.0, near_fraction * 2.0 + 8.0 / parameters) *
      parameters;  // blocks round the near set up
  char line[256];
  switch (solver.linear_solver) {
    case LinearSolverKind::kNormalEquations:
      if (robust) {
        ThrowNormalEquationsWithLoss(path);
      }
      choice.path = SolverPath::kNormalEquations;
      choice.reason = "requested";
      break;
    case LinearSolverKind::kSparseNormalCholesky:
      choice.path = SolverPath::kCeresSparse;
      choice.reason = "requested";
      break;
    case LinearSolverKind::kDenseQr:
      choice.path = SolverPath::kCeresDenseQr;
      choice.reason = "requested";
      break;
    case LinearSolverKind::kDenseNormalCholesky:
      choice.path = SolverPath::kCeresDenseNormalCholesky;
      choice.reason = "requested";
      break;
    case LinearSolverKind::kAuto:
      if (!robust && dense_nonzeros > kSmallJacobian) {
        choice.path = SolverPath::kNormalEquations;
        std::snprintf(line, sizeof(line),
                      "auto: no robust loss and a large problem (%.3g "
                      "Jacobian entries): its normal equations are "
                      "accumulated, no Jacobian stored",
                      dense_nonzeros);
        choice.reason = line;
      } else if (!robust) {
        // Small: Ceres, the reference path, with its full summary.
        choice.path = near_fraction < 0.5
                          ? SolverPath::kCeresSparse
                          : (dense_nonzeros * parameters < kRbfDenseQrFlops
                                 ? SolverPath::kCeresDenseQr
                                 : SolverPath::kCeresDenseNormalCholesky);
        choice.reason = "auto: small problem, no robust loss";
      } else if (near_fraction < 0.5) {
        choice.path = SolverPath::kCeresSparse;
        std::snprintf(line, sizeof(line),
                      "auto: robust loss and a sample touches %.1f%% of the "
                      "centres",
                      100.0 * near_fraction);
        choice.reason = line;
      } else {
        const double flops = dense_nonzeros * parameters;
        choice.path = flops < kRbfDenseQrFlops
                          ? SolverPath::kCeresDenseQr
                          : SolverPath::kCeresDenseNormalCholesky;
        std::snprintf(line, sizeof(line),
                      "auto: robust loss and a sample touches %.1f%% of the "
                      "centres (dense)",
                      100.0 * near_fraction);
        choice.reason = line;
      }
      break;
  }
  const double nonzeros = choice.path == SolverPath::kCeresSparse
                              ? sparse_nonzeros
                              : dense_nonzeros;
  if (choice.path != SolverPath::kNormalEquations &&
      nonzeros > static_cast<double>(kCeresNonzeroLimit)) {
    std::snprintf(line, sizeof(line),
                  "the Jacobian would have about %.3g non-zeros, past Ceres' "
                  "32-bit limit; use loss: none with linear_solver: auto or "
                  "normal_equations",
                  nonzeros);
    ThrowInputError(path, line);
  }
  return choice;
}

ceres::LinearSolverType ChooseLinearSolver(LinearSolverKind kind,
                                           const ProblemShape& shape) {
  switch (kind) {
    case LinearSolverKind::kDenseQr:
      return ceres::DENSE_QR;
    case LinearSolverKind::kDenseNormalCholesky:
      return ceres::DENSE_NORMAL_CHOLESKY;
    case LinearSolverKind::kSparseNormalCholesky:
      return ceres::SPARSE_NORMAL_CHOLESKY;
    case LinearSolverKind::kNormalEquations:
      return shape.block_sparse ? ceres::SPARSE_NORMAL_CHOLESKY
                                : ceres::DENSE_NORMAL_CHOLESKY;
    case LinearSolverKind::kAuto:
      break;
  }
  if (shape.block_sparse) return ceres::DENSE_SCHUR;
  const double flops = static_cast<double>(shape.residuals) *
                       static_cast<double>(shape.parameters) *
                       static_cast<double>(shape.parameters);
  return flops < kCeresDenseQrFlops ? ceres::DENSE_QR
                                    : ceres::DENSE_NORMAL_CHOLESKY;
}

bool UsesNormalEquations(const SolverSpec& solver, const std::string& path) {
  if (solver.linear_solver != LinearSolverKind::kNormalEquations) return false;
  if (solver.loss != LossKind::kNone) ThrowNormalEquationsWithLoss(path);
  return true;
}

}  // namespace nullspace::internal
