// The held-out part of a hyper-parameter search scored row by row, for the
// search that holds out one fold only (solvers/selection/
// hyperparameter_search.h, models with more parameters than
// all_folds_max_parameters): its normal equations would cost a fifth of
// the accumulation and their P×P sums for every width, while the rows of a
// fifth of a bounded subsample, evaluated once per width for every ridge
// candidate at once, cost a few matrix-vector products per sample. The
// errors are the same quantity as SquaredResidual(part's sums, w)
// (solvers/linalg/linear_least_squares.h), without its cancellation.
//
//   const HeldOutSums held = SumHeldOut(rows, samples, threads);
//   std::vector<double> squared = HeldOutSquaredResiduals(rows, samples,
//                                                         weights, threads);
#ifndef NULLSPACE_SOLVERS_SELECTION_HELD_OUT_ROWS_H_
#define NULLSPACE_SOLVERS_SELECTION_HELD_OUT_ROWS_H_

#include <cstdint>
#include <vector>

#include "problems/rows/linear_rows.h"
#include <nullspace/base/matrix.h>

namespace nullspace::internal {

// What the search needs of the held-out part besides its errors: the sums
// NormalEquations would hold for it, except BᵀB and Bᵀy.
struct HeldOutSums {
  int64_t samples = 0;  // samples summed
  int64_t rows = 0;     // scalar equations (EquationCount)
  double yy = 0.0;      // Σ ‖y_n‖² + ResidualOffset(n)
  double trace = 0.0;   // tr(BᵀB) = Σ ‖B_n‖²_F
};

// Over `samples` (indices into `rows`), on `threads` threads (0: every
// core), the same bit for bit for a given thread count.
HeldOutSums SumHeldOut(const LinearRows& rows,
                       const std::vector<int64_t>& samples, int threads);

// Σ_n ‖B_n w − y_n‖² + ResidualOffset(n) over `samples`, for every w of
// `weights` (null entries are skipped, their result is 0), in one pass.
std::vector<double> HeldOutSquaredResiduals(
    const LinearRows& rows, const std::vector<int64_t>& samples,
    const std::vector<const VectorXd*>& weights, int threads);

}  // namespace nullspace::internal

#endif  // NULLSPACE_SOLVERS_SELECTION_HELD_OUT_ROWS_H_
