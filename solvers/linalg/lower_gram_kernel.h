// The rank-k update C += AᵀA (lower triangle) of every normal-equations
// accumulation, on x86-64 CPUs with AVX-512: the hot loop of the linear fits.
//
// Why not OpenBLAS' dsyrk alone: for the shapes the accumulators use (a few
// hundred weights, 512 rows per call) dsyrk stays well under the core's
// AVX-512 peak, and this kernel is faster on the same blocks
// (bench/machine_limits_benchmark.cc BM_SyrkBlas / BM_SyrkKernel; figures in
// docs/performance.md, "Measurements behind the code"). It packs the rows
// into panels of 8 weights (one 64-byte line per row and panel) and sums
// 24 × 8 tiles of C in 24 vector registers, each entry's sum taken over the
// rows in order (so the result does not depend on how the rows are split
// into calls). Beyond kMaxKernelWeights weights fewer rows fit in one
// packing pass and OpenBLAS' blocked dsyrk is as fast or faster; there, and
// on CPUs without AVX-512, AddNormalEquationsBlock (solvers/linalg/blas.h)
// calls dsyrk and dgemv.
#ifndef NULLSPACE_SOLVERS_LINALG_LOWER_GRAM_KERNEL_H_
#define NULLSPACE_SOLVERS_LINALG_LOWER_GRAM_KERNEL_H_

namespace nullspace::internal {

// The widest C that AddNormalEquationsBlock gives this kernel (the measured
// crossover with dsyrk, see above).
inline constexpr int kMaxKernelWeights = 1000;

// True when the CPU and the operating system run AVX-512F code.
bool LowerGramKernelAvailable();

// C += AᵀA and b += Aᵀy as AddNormalEquationsBlock (solvers/linalg/blas.h: same
// layouts and invariant, entries above the diagonal of C are not touched),
// by the AVX-512 kernel; b is summed while the rows are packed. y and b may
// be null (C only). Requires LowerGramKernelAvailable(); any rows ≥ 0 and
// cols ≥ 1.
void AddNormalEquationsAvx512(const double* a, int rows, int cols, int lda,
                              const double* y, double* c, int ldc, double* b);

// C += AᵀA alone (benchmarks, tests).
inline void AddLowerGramAvx512(const double* a, int rows, int cols, int lda,
                               double* c, int ldc) {
  AddNormalEquationsAvx512(a, rows, cols, lda, nullptr, c, ldc, nullptr);
}

}  // namespace nullspace::internal

#endif  // NULLSPACE_SOLVERS_LINALG_LOWER_GRAM_KERNEL_H_
