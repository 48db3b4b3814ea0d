// The normal equations of KroneckerRows (problems/rows/kronecker_rows.h) from
// their Kronecker structure, without forming the rows:
//
//     BᵀB = Σ_n (f_n f_nᵀ) ⊗ G_n,  G_n = R_nᵀR_n (D×D),
//
// so block (d, e) of BᵀB (entries k·D + d, l·D + e) is the weighted Gram
// Σ_n (G_n)_de f_n f_nᵀ of the K features. The D(D+1)/2 blocks d >= e are
// each summed by the rank-k kernel (solvers/linalg/blas.h
// AddNormalEquationsBlock) over blocks of samples, the rows √|g| f_n of
// positive and negative weights g into two sums (the kernel adds AᵀA only). Per
// sample this costs D(D+1)/2 · K² / 2 multiply-adds against (K·D)² / 2 · rows_n
// for the rows: 1.75× fewer for one row (unknown projection, D = 7), 8–10×
// fewer for the known projection's D rows. Bᵀy = Σ_n f_n ⊗ (R_nᵀ y_n).
//
// AccumulatePartNormalEquations (solvers/linalg/linear_least_squares.h) sends
// every KroneckerRows here, so the search, the final fit and the local fits
// take this path; results are deterministic for a given thread count (threads
// add their slices in a fixed order) and equal the rows' sums to rounding.
#ifndef NULLSPACE_SOLVERS_LINALG_KRONECKER_NORMAL_EQUATIONS_H_
#define NULLSPACE_SOLVERS_LINALG_KRONECKER_NORMAL_EQUATIONS_H_

#include <vector>

#include "problems/rows/kronecker_rows.h"
#include "solvers/linalg/linear_least_squares.h"
#include <nullspace/base/matrix.h>

namespace nullspace::internal {

// As AccumulatePartNormalEquations: sample n to part[n] (< 0: nowhere;
// empty `part`: all to part 0).
std::vector<NormalEquations> AccumulateKroneckerParts(
    const KroneckerRows& rows, const std::vector<int>& part, int parts,
    int threads);

// Σ_n ‖R_n Wᵀ f_n − y_n‖² + offsets, W = w as K×D row-major (exact,
// O(K·D) per sample instead of the rows' O(K·D·rows_n)).
double KroneckerSquaredResidual(const KroneckerRows& rows, const VectorXd& w,
                                int threads);

}  // namespace nullspace::internal

#endif  // NULLSPACE_SOLVERS_LINALG_KRONECKER_NORMAL_EQUATIONS_H_
