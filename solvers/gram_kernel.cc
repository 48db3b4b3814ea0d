#include "solvers/gram_kernel.h"

#include <algorithm>
#include <cstdlib>
#include <cstring>

#if defined(__x86_64__) && (defined(__GNUC__) || defined(__clang__))
#include <immintrin.h>
#define NULLSPACE_GRAM_AVX2 1
#endif

namespace nullspace {
namespace {

// In row-major terms of c (row l at c + l·ldc): C[l][k] += Σ_r A[r][l]A[r][k]
// for k >= l, which is the column-major lower triangle.
void ScalarGram(const double* a, int rows, int cols, int lda, double* c,
                int ldc, int l_begin, int l_end, int k_begin) {
  for (int l = l_begin; l < l_end; ++l) {
    double* c_row = c + static_cast<long>(l) * ldc;
    for (int k = std::max(k_begin, l); k < cols; ++k) {
      double sum = 0.0;
      for (int r = 0; r < rows; ++r) {
        const double* ar = a + static_cast<long>(r) * lda;
        sum += ar[l] * ar[k];
      }
      c_row[k] += sum;
    }
  }
}

#ifdef NULLSPACE_GRAM_AVX2
// 4 values of l × 8 values of k, accumulated in 8 registers.
__attribute__((target("avx2,fma"))) void Tile4x8(const double* a, int rows,
                                                 int lda, int l0, int lrows,
                                                 int k0, double* c, int ldc) {
  __m256d acc[4][2];
  for (int i = 0; i < 4; ++i) {
    acc[i][0] = _mm256_setzero_pd();
    acc[i][1] = _mm256_setzero_pd();
  }
  int li[4];
  for (int i = 0; i < 4; ++i) li[i] = l0 + std::min(i, lrows - 1);
  for (int r = 0; r < rows; ++r) {
    const double* ar = a + static_cast<long>(r) * lda;
    const __m256d x0 = _mm256_loadu_pd(ar + k0);
    const __m256d x1 = _mm256_loadu_pd(ar + k0 + 4);
    for (int i = 0; i < 4; ++i) {
      const __m256d b = _mm256_broadcast_sd(ar + li[i]);
      acc[i][0] = _mm256_fmadd_pd(b, x0, acc[i][0]);
      acc[i][1] = _mm256_fmadd_pd(b, x1, acc[i][1]);
    }
  }
  for (int i = 0; i < lrows; ++i) {
    double* out = c + static_cast<long>(l0 + i) * ldc + k0;
    _mm256_storeu_pd(out, _mm256_add_pd(_mm256_loadu_pd(out), acc[i][0]));
    _mm256_storeu_pd(out + 4,
                     _mm256_add_pd(_mm256_loadu_pd(out + 4), acc[i][1]));
  }
}

__attribute__((target("avx2,fma"))) void VectorGram(const double* a, int rows,
                                                    int cols, int lda,
                                                    double* c, int ldc) {
  const int full = cols / 8 * 8;  // columns covered by 8-wide tiles
  for (int l0 = 0; l0 < cols; l0 += 4) {
    const int lrows = std::min(4, cols - l0);
    for (int k0 = l0 / 8 * 8; k0 < full; k0 += 8) {
      Tile4x8(a, rows, lda, l0, lrows, k0, c, ldc);
    }
    ScalarGram(a, rows, cols, lda, c, ldc, l0, l0 + lrows, full);
  }
}

// 8 values of l × 16 values of k, in 16 AVX-512 registers.
__attribute__((target("avx512f"))) void Tile8x16(const double* a, int rows,
                                                 int lda, int l0, int lrows,
                                                 int k0, double* c, int ldc) {
  __m512d acc[8][2];
  for (int i = 0; i < 8; ++i) {
    acc[i][0] = _mm512_setzero_pd();
    acc[i][1] = _mm512_setzero_pd();
  }
  int li[8];
  for (int i = 0; i < 8; ++i) li[i] = l0 + std::min(i, lrows - 1);
  for (int r = 0; r < rows; ++r) {
    const double* ar = a + static_cast<long>(r) * lda;
    const __m512d x0 = _mm512_loadu_pd(ar + k0);
    const __m512d x1 = _mm512_loadu_pd(ar + k0 + 8);
    for (int i = 0; i < 8; ++i) {
      const __m512d b = _mm512_set1_pd(ar[li[i]]);
      acc[i][0] = _mm512_fmadd_pd(b, x0, acc[i][0]);
      acc[i][1] = _mm512_fmadd_pd(b, x1, acc[i][1]);
    }
  }
  for (int i = 0; i < lrows; ++i) {
    double* out = c + static_cast<long>(l0 + i) * ldc + k0;
    _mm512_storeu_pd(out, _mm512_add_pd(_mm512_loadu_pd(out), acc[i][0]));
    _mm512_storeu_pd(out + 8,
                     _mm512_add_pd(_mm512_loadu_pd(out + 8), acc[i][1]));
  }
}

__attribute__((target("avx512f,avx2,fma"))) void Vector512Gram(
    const double* a, int rows, int cols, int lda, double* c, int ldc) {
  const int full16 = cols / 16 * 16;
  const int full8 = cols / 8 * 8;
  for (int l0 = 0; l0 < cols; l0 += 8) {
    const int lrows = std::min(8, cols - l0);
    int k0 = l0 / 16 * 16;
    for (; k0 < full16; k0 += 16) Tile8x16(a, rows, lda, l0, lrows, k0, c, ldc);
    // An 8-wide remainder with the AVX2 tile (two rows of 4).
    for (; k0 < full8; k0 += 8) {
      for (int h = 0; h < lrows; h += 4) {
        if (k0 + 8 <= l0 + h) continue;
        Tile4x8(a, rows, lda, l0 + h, std::min(4, lrows - h), k0, c, ldc);
      }
    }
    ScalarGram(a, rows, cols, lda, c, ldc, l0, l0 + lrows, full8);
  }
}

bool HasAvx512() {
  // NULLSPACE_NO_AVX512=1 falls back to AVX2 (for comparisons).
  static const bool has = __builtin_cpu_supports("avx512f") &&
                          std::getenv("NULLSPACE_NO_AVX512") == nullptr;
  return has;
}

bool HasAvx2() {
  static const bool has =
      __builtin_cpu_supports("avx2") && __builtin_cpu_supports("fma");
  return has;
}
#endif

}  // namespace

bool GramKernelIsVectorised() {
#ifdef NULLSPACE_GRAM_AVX2
  return HasAvx2();
#else
  return false;
#endif
}

void AddLowerGram(const double* a, int rows, int cols, int lda, double* c,
                  int ldc) {
  if (rows <= 0 || cols <= 0) return;
#ifdef NULLSPACE_GRAM_AVX2
  if (HasAvx512()) {
    Vector512Gram(a, rows, cols, lda, c, ldc);
    return;
  }
  if (HasAvx2()) {
    VectorGram(a, rows, cols, lda, c, ldc);
    return;
  }
#endif
  ScalarGram(a, rows, cols, lda, c, ldc, 0, cols, 0);
}

}  // namespace nullspace
