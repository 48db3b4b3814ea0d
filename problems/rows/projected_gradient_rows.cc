#include "problems/rows/projected_gradient_rows.h"

#include <algorithm>
#include <cmath>
#include <cstdint>

#include "base/simd_dispatch.h"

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

namespace nullspace::internal {
namespace {

// Eight doubles as one value (GCC/clang vector extension): one AVX-512
// register in the x86-64-v4 clone, two AVX2 or four SSE2 ones in the
// others. Read and written in place through LANES (any 8-byte alignment).
typedef double Lanes __attribute__((vector_size(64), aligned(8), may_alias));
#define LANES(pointer) (*reinterpret_cast<Lanes*>(pointer))
#define CONST_LANES(pointer) (*reinterpret_cast<const Lanes*>(pointer))

// dx (D × m) and coefficient (m) are scratch.
NULLSPACE_SIMD_CLONES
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
  // b(i, ·) = Σ_d M(i, d) g(d, ·), 32 centres at a time with the sums in
  // four vectors over every d (one store per entry rather than one per d:
  // this loop was most of the kernel's time).
  for (int i = 0; i < rows; ++i) {
    const double* __restrict p = projection + static_cast<long>(i) * dim;
    double* __restrict out = b + static_cast<long>(i) * m;
    const double p0 = p[0];
    int j = 0;
    for (; j + 32 <= m; j += 32) {
      Lanes s0 = p0 * CONST_LANES(dx + j), s1 = p0 * CONST_LANES(dx + j + 8);
      Lanes s2 = p0 * CONST_LANES(dx + j + 16);
      Lanes s3 = p0 * CONST_LANES(dx + j + 24);
      for (int d = 1; d < dim; ++d) {
        const double pd = p[d];
        const double* g = dx + static_cast<long>(d) * m + j;
        s0 += pd * CONST_LANES(g);
        s1 += pd * CONST_LANES(g + 8);
        s2 += pd * CONST_LANES(g + 16);
        s3 += pd * CONST_LANES(g + 24);
      }
      LANES(out + j) = s0;
      LANES(out + j + 8) = s1;
      LANES(out + j + 16) = s2;
      LANES(out + j + 24) = s3;
    }
    for (; j + 8 <= m; j += 8) {
      Lanes s = p0 * CONST_LANES(dx + j);
      for (int d = 1; d < dim; ++d) {
        s += p[d] * CONST_LANES(dx + static_cast<long>(d) * m + j);
      }
      LANES(out + j) = s;
    }
    for (; j < m; ++j) {
      double s = p0 * dx[j];
      for (int d = 1; d < dim; ++d)
        s += p[d] * dx[static_cast<long>(d) * m + j];
      out[j] = s;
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
  // Scratch on 64-byte boundaries (a cache line; whole AVX-512 loads).
  thread_local std::vector<double> scratch;
  scratch.resize(static_cast<size_t>(dim + 1) * m + 8);
  double* dx = scratch.data();
  while (reinterpret_cast<uintptr_t>(dx) % 64 != 0) ++dx;
  RowsKernel(x, dim, centres, m, inverse_variance, projection, rows, b, dx,
             dx + static_cast<size_t>(dim) * m);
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

double ActionScale(const ConstRowMatrixRef& u) {
  if (u.rows() == 0) return 0.0;
  return std::sqrt(u.squaredNorm() / static_cast<double>(u.rows()));
}

}  // namespace nullspace::internal
