// Which solver path fits the weights of an RBF potential, chosen by problem
// size, sparsity and loss, and the fit itself (the final, all-data fit of
// solvers/methods/potential_solver.cc).
//
// Paths (all solve the same truncated problem,
// problems/rows/truncated_rbf_rows.h, and agree to rounding; tests/scale/
// checks 1e-8):
//
//   normal_equations        accumulated normal equations, sparse-aware
//                           (solvers/linalg/sparse_normal_equations.h),
//                           Cholesky; no Jacobian, memory P², any N. No robust
//                           loss.
//   ceres_sparse            Ceres SPARSE_NORMAL_CHOLESKY (SuiteSparse), the
//                           weights split into blocks of 8 spatially ordered
//                           centres, residuals batched 256 rows per block
//                           (one sample per block with a robust loss).
//   ceres_dense_qr / ceres_dense_normal_cholesky
//                           Ceres over one dense weight block.
//
// `linear_solver: auto` picks (solvers/selection/solver_choice.h, with the
// thresholds): no loss and more than kSmallJacobian Jacobian entries (rows·P) →
// normal_equations (the cheapest for a linear problem, and the only one past
// Ceres' limits); otherwise Ceres: ceres_sparse when a sample touches under
// half of the centres, else Ceres dense (DENSE_QR below ~2·10⁹ flops,
// DENSE_NORMAL_CHOLESKY above); and refuses a Ceres path whose Jacobian would
// pass Ceres' 32-bit non-zero limit. An explicit `linear_solver` is obeyed
// (normal_equations with a robust loss is an error). The choice and its reason
// go into the report and into the model file's "training" ("path",
// "path_reason", "near_fraction", "truncation_radius", "jacobian_nonzeros").
#ifndef NULLSPACE_SOLVERS_SELECTION_SOLVER_PATH_H_
#define NULLSPACE_SOLVERS_SELECTION_SOLVER_PATH_H_

#include <cstdint>
#include <string>
#include <vector>

#include "problems/rows/projection_factors.h"
#include "solvers/linalg/linear_fit_report.h"
#include "solvers/selection/solver_choice.h"
#include <nullspace/base/matrix.h>
#include <nullspace/datasets/dataset.h>
#include <nullspace/models/gaussian_rbf.h>
#include <nullspace/problems/problem_file.h>

namespace nullspace::internal {

// Relative cut-off of the truncated Gaussians.
inline constexpr double kRbfCutoff = 1e-8;

// The hyper-parameter search's sample budget: at most `max_samples`, and
// no more than gives 250 rows per weight (samples of `rows_per_sample`
// rows, `parameters` weights), at least 2000. The many search candidates
// then cost less than the final fit over all samples.
int64_t SearchSampleBudget(int64_t max_samples, int rows_per_sample,
                           int parameters);

// A permutation of the centres (rows of `centres`) by recursive bisection
// along the widest coordinate, so that centres with neighbouring indices
// are near: order[i] is the original index of the i-th centre.
std::vector<int> SpatialOrder(const RowMatrix& centres);

// The final fit of a potential's weights over `basis` on the samples of
// `data` (known: all samples, projected-gradient residual; unknown:
// `samples`, those with u ≠ 0), ridge λ per row as in
// solvers/linalg/linear_least_squares.h. Chooses the path as above. Returns the
// weights in the basis' centre order with the report and "training".
FinalLinearFit FitPotentialWeights(const GaussianRbf& basis,
                                   const Dataset& data, bool known,
                                   const std::vector<int64_t>& samples,
                                   double ridge, const SolverSpec& solver,
                                   const std::string& path,
                                   const ProjectionFactors* factors = nullptr);

}  // namespace nullspace::internal

#endif  // NULLSPACE_SOLVERS_SELECTION_SOLVER_PATH_H_
