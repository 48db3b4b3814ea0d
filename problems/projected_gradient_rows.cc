#include "problems/projected_gradient_rows.h"

#include <algorithm>
#include <cmath>

// Compiled once per instruction set and dispatched when the program loads
// (GCC's target_clones, by CPU features: x86-64-v4 = AVX-512, v3 = AVX2 +
// FMA; other compilers build the baseline only).
#if defined(__GNUC__) && !defined(__clang__) && defined(__x86_64__)
#define NULLSPACE_VECTOR_CLONES \
  __attribute__((target_clones("arch=x86-64-v4", "arch=x86-64-v3", "default")))
#else
#define NULLSPACE_VECTOR_CLONES
#endif

// exp has vector variants in glibc's libmvec (linked through libm): with
// this declaration, -fopenmp-simd and -fno-math-errno (CMakeLists.txt) the
// `omp simd` loop below calls them, 2, 4 or 8 values at a time by clone
// (accurate to 4 ulp). GCC only, as the clones; elsewhere the scalar exp.
#if defined(__GNUC__) && !defined(__clang__) && defined(__x86_64__)
extern "C" {
#pragma omp declare simd notinbranch
double exp(double) noexcept;
}
#endif

namespace nullspace {
namespace {

// dx (D × m) and coefficient (m) are scratch.
NULLSPACE_VECTOR_CLONES
void RowsKernel(const double* __restrict x, int dim,
                const double* __restrict centres, int m,
                double inverse_variance, const double* __restrict projection,
                int rows, double* __restrict b, double* __restrict dx,
                double* __restrict coefficient) {
  for (int j = 0; j < m; ++j) coefficient[j] = 0.0;
  for (int d = 0; d < dim; ++d) {
    const double xd = x[d];
    const double* __restrict c = centres + static_cast<long>(d) * m;
    double* __restrict out = dx + static_cast<long>(d) * m;
    for (int j = 0; j < m; ++j) {
      const double t = xd - c[j];
      out[j] = t;
      coefficient[j] += t * t;
    }
  }
  // ∂ψ_j/∂x = −ψ_j/σ² (x − c_j).
  const double half = -0.5 * inverse_variance;
#pragma omp simd
  for (int j = 0; j < m; ++j) {
    coefficient[j] = -inverse_variance * ::exp(half * coefficient[j]);
  }
  for (int d = 0; d < dim; ++d) {
    double* __restrict g = dx + static_cast<long>(d) * m;
    for (int j = 0; j < m; ++j) g[j] *= coefficient[j];
  }
  for (int i = 0; i < rows; ++i) {
    const double* __restrict p = projection + static_cast<long>(i) * dim;
    double* __restrict out = b + static_cast<long>(i) * m;
    const double p0 = p[0];
    for (int j = 0; j < m; ++j) out[j] = p0 * dx[j];
    for (int d = 1; d < dim; ++d) {
      const double pd = p[d];
      const double* __restrict g = dx + static_cast<long>(d) * m;
      for (int j = 0; j < m; ++j) out[j] += pd * g[j];
    }
  }
}

}  // namespace

std::vector<double> CentresByDimension(const RowMatrix& centres) {
  const long k = centres.rows();
  const long dim = centres.cols();
  std::vector<double> by_dim(static_cast<size_t>(k * dim));
  for (long j = 0; j < k; ++j)
    for (long d = 0; d < dim; ++d) by_dim[d * k + j] = centres(j, d);
  return by_dim;
}

void ProjectedGradientRows(const double* x, int dim, const double* centres,
                           int m, double inverse_variance,
                           const double* projection, int rows, double* b) {
  thread_local std::vector<double> dx, coefficient;
  dx.resize(static_cast<size_t>(dim) * m);
  coefficient.resize(m);
  RowsKernel(x, dim, centres, m, inverse_variance, projection, rows, b,
             dx.data(), coefficient.data());
}

double NormWeightedDirection(const double* u, int dim, double scale,
                             double* direction) {
  double squared = 0.0;
  for (int d = 0; d < dim; ++d) squared += u[d] * u[d];
  const double norm = std::sqrt(squared);
  const double weight = std::min(1.0, norm / scale);
  for (int d = 0; d < dim; ++d) direction[d] = weight * (u[d] / norm);
  return weight * norm;
}

double ActionScale(const RowMatrix& u) {
  if (u.rows() == 0) return 0.0;
  return std::sqrt(u.squaredNorm() / static_cast<double>(u.rows()));
}

}  // namespace nullspace
