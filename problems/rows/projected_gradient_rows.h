// The row builder shared by every Gaussian RBF potential residual
// (problems/rows/potential_rows.h, problems/rows/truncated_rbf_rows.h): at a
// state x,
//
//     b(i, j) = Σ_d M(i, d) ∂ψ_j/∂x_d(x),   ∂ψ_j/∂x_d = −ψ_j(x)(x_d − c_jd)/σ²,
//
// for m centres c_j, with M the projection N (D×D, known projection) or the
// action's direction ûᵀ (1×D, unknown projection). The centres are stored
// dimension-major (coordinate d of centre j at centres[d·m + j]) so that
// every loop runs over the centres, contiguous in memory: the compiler
// vectorises them, and with GCC on x86-64 the kernel is compiled for
// AVX-512, AVX2+FMA and the baseline and picked at run time (the library
// itself is built without -march flags).
//
//   const std::vector<double> by_dim = CentresByDimension(basis.centres());
//   ProjectedGradientRows(x, D, by_dim.data(), K, 1 / (σ·σ), n, D, b);
//
// Equals the row-by-row formula up to rounding (operation order).
#ifndef NULLSPACE_PROBLEMS_ROWS_PROJECTED_GRADIENT_ROWS_H_
#define NULLSPACE_PROBLEMS_ROWS_PROJECTED_GRADIENT_ROWS_H_

#include <vector>

#include <nullspace/base/matrix.h>

namespace nullspace::internal {

// The rows of `centres` (K × D) dimension-major: D × K, row-major.
std::vector<double> CentresByDimension(const RowMatrix& centres);

// Writes b (rows × m, row-major). `x`: D values; `centres`: D × m
// dimension-major; `projection`: rows × D row-major. Thread-safe (scratch
// is thread-local).
void ProjectedGradientRows(const double* x, int dim, const double* centres,
                           int m, double inverse_variance,
                           const double* projection, int rows, double* b);

// The unknown-projection row of one sample (‖u‖ > 0), weighted by
// c = min(1, ‖u‖/scale): c·û into `direction` (dim values); returns the
// target c·‖u‖. scale > 0 (ActionScale).
double NormWeightedDirection(const double* u, int dim, double scale,
                             double* direction);

// The RMS action norm sqrt(Σ_n ‖u_n‖² / rows) over all rows of `u`: the
// scale of the norm weighting. 0 when every u is zero.
double ActionScale(const ConstRowMatrixRef& u);

}  // namespace nullspace::internal

#endif  // NULLSPACE_PROBLEMS_ROWS_PROJECTED_GRADIENT_ROWS_H_
