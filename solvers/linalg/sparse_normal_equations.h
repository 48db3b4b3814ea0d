// Normal equations of a sparse linear least-squares problem
// (problems/rows/truncated_rbf_rows.h: each sample touches only its near
// parameters), accumulated without ever forming the Jacobian.
//
// Samples are taken in batches of consecutive ones (about `batch_rows`
// scalar rows; consecutive samples of a trajectory are near each other, so
// they share most of their parameters). A batch's rows are written densely
// over the union of its parameters, folded in with a BLAS rank-k update
// (solvers/linalg/blas.h) and scattered into the P×P sums; batches that touch
// every parameter are gathered into blocks of 512 rows and added directly. The
// cost per sample is O(rows·m_union²) instead of O(rows·P²), linear in the
// samples; memory is P² per thread, independent of the samples. Threads split
// the samples and each keeps its own sums.
//
//   NormalEquations eq;
//   SparseAccumulationStats stats;
//   AccumulateSparseNormalEquations(rows, threads, &eq, &stats);
//   RidgeSolution w = SolveRidge(eq, ridge);   //
//   solvers/linalg/linear_least_squares.h
//
// The result equals AccumulateNormalEquations on the same rows up to
// rounding (summation order).
#ifndef NULLSPACE_SOLVERS_LINALG_SPARSE_NORMAL_EQUATIONS_H_
#define NULLSPACE_SOLVERS_LINALG_SPARSE_NORMAL_EQUATIONS_H_

#include <cstdint>

#include "problems/rows/truncated_rbf_rows.h"
#include "solvers/linalg/linear_least_squares.h"

namespace nullspace::internal {

struct SparseAccumulationStats {
  int64_t batches = 0;
  double mean_near = 0.0;         // parameters touched per sample
  double mean_union = 0.0;        // parameters touched per batch
  int64_t jacobian_nonzeros = 0;  // Σ rows_n · near_n (never stored)
};

// Adds all samples of `rows` into `*sums` (which must have P =
// rows.num_parameters(), e.g. NormalEquations(P), and may already hold
// sums: streaming adds chunk after chunk). `threads` as in
// base/parallel_for.h (0: every core). `stats` may be null.
void AccumulateSparseNormalEquations(const LocalLinearRows& rows, int threads,
                                     NormalEquations* sums,
                                     SparseAccumulationStats* stats = nullptr,
                                     int batch_rows = 256);

}  // namespace nullspace::internal

#endif  // NULLSPACE_SOLVERS_LINALG_SPARSE_NORMAL_EQUATIONS_H_
