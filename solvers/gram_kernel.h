// The inner kernel of every normal-equations accumulation: C += AᵀA for a
// block of Jacobian rows A (rows × cols, row-major), lower triangle only.
//
// The library is built without -march flags, so Eigen vectorises with SSE2
// only; this kernel is compiled for AVX2+FMA with a function attribute and
// chosen at run time when the CPU has them (a portable scalar loop
// otherwise). On this project's machines it is several times faster than
// Eigen's rankUpdate.
//
//   AddLowerGram(a.data(), rows, cols, cols, c.data(), c.rows());
//
// With AVX-512 (8×16 register tiles) when present, AVX2+FMA (4×8) else.
//
// Invariant of the output: entries (k, l) with k >= l of the column-major
// cols × cols matrix `c` (leading dimension ldc) receive Σ_r A(r,k)·A(r,l);
// entries above the diagonal may also be written and must be ignored (mirror
// the lower triangle when done).
#ifndef NULLSPACE_SOLVERS_GRAM_KERNEL_H_
#define NULLSPACE_SOLVERS_GRAM_KERNEL_H_

namespace nullspace {

// `a`: rows × cols, row r at a + r·lda (lda >= cols). `c`: column-major,
// column l at c + l·ldc (ldc >= cols).
void AddLowerGram(const double* a, int rows, int cols, int lda, double* c,
                  int ldc);

// True when the AVX2+FMA kernel is used on this CPU.
bool GramKernelIsVectorised();

}  // namespace nullspace

#endif  // NULLSPACE_SOLVERS_GRAM_KERNEL_H_
