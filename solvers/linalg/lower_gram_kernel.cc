#include "solvers/linalg/lower_gram_kernel.h"

#include <glog/logging.h>

#include <algorithm>
#include <cstdint>
#include <cstdlib>

#include "base/simd_dispatch.h"

#if defined(__x86_64__)
#include <immintrin.h>
#endif

namespace nullspace::internal {

#if defined(__x86_64__)

namespace {

constexpr int kLanes = 8;  // doubles per AVX-512 register
// Packed rows per pass: 1 MiB of them, so that one pass stays in a core's L2
// cache (2 MiB on the reference machine) while every tile sweeps it.
constexpr int64_t kPassDoubles = int64_t{1} << 17;

// The packed rows of the calling thread, reused from call to call.
class PackBuffer {
 public:
  ~PackBuffer() { std::free(data_); }
  double* Get(int64_t doubles) {
    if (doubles > size_) {
      std::free(data_);
      data_ = static_cast<double*>(std::aligned_alloc(
          64, static_cast<size_t>(doubles) * sizeof(double)));
      CHECK(data_ != nullptr)
          << "out of memory packing " << doubles << " doubles";
      size_ = doubles;
    }
    return data_;
  }

 private:
  double* data_ = nullptr;
  int64_t size_ = 0;
};

thread_local PackBuffer pack_buffer;

// Lanes of an 8-row slice of C starting at row i0 that lie in column j of
// the lower triangle of a cols × cols matrix: i0 + t < cols and i0 + t >= j.
inline __mmask8 LowerLanes(int i0, int j, int cols) {
  unsigned bits = 0xFF;
  const int below = j - i0;  // lanes before the diagonal
  if (below >= kLanes) return 0;
  if (below > 0) bits &= 0xFFu << below;
  const int inside = cols - i0;  // lanes before the last row
  if (inside <= 0) return 0;
  if (inside < kLanes) bits &= (1u << inside) - 1;
  return static_cast<__mmask8>(bits & 0xFF);
}

// Copies rows 0 … m−1 of A into panels of 8 columns: panel q holds columns
// 8q … 8q+7 (zeros past the last column), its row k at out + (q·m + k)·8.
// With `y`, also adds Aᵀy to b on the way (b += Σ_k y_k·row k, in row
// order), so that the right-hand side costs no second pass over the rows.
NULLSPACE_TARGET_AVX512 void PackRows(const double* a, int m, int cols, int lda,
                                      const double* y, double* out, double* b) {
  const int panels = (cols + kLanes - 1) / kLanes;
  for (int q = 0; q < panels; ++q) {
    const int width = std::min(kLanes, cols - q * kLanes);
    const __mmask8 lanes = static_cast<__mmask8>((1u << width) - 1);
    const double* column = a + q * kLanes;
    double* panel = out + static_cast<int64_t>(q) * m * kLanes;
    __m512d sum = _mm512_setzero_pd();
    for (int k = 0; k < m; ++k) {
      const __m512d row =
          _mm512_maskz_loadu_pd(lanes, column + static_cast<int64_t>(k) * lda);
      _mm512_store_pd(panel + static_cast<int64_t>(k) * kLanes, row);
      if (y != nullptr) sum = _mm512_fmadd_pd(_mm512_set1_pd(y[k]), row, sum);
    }
    if (y != nullptr) {
      double* bq = b + q * kLanes;
      _mm512_mask_storeu_pd(
          bq, lanes, _mm512_add_pd(_mm512_maskz_loadu_pd(lanes, bq), sum));
    }
  }
}

// Adds the packed rows' products to the tile of C made of row panels
// ip … ip+MR−1 and column panel jp: MR × 8 vectors of 8 sums, each summed
// over the m rows in order, in registers (24 of the 32 when MR = 3). Only
// the lanes in the lower triangle of the cols × cols matrix are read and
// written (masked, so the lanes past the end of C are never touched).
template <int MR>
NULLSPACE_TARGET_AVX512 void AddTile(const double* packed, int m, int ip,
                                     int jp, int cols, double* c, int ldc) {
  const int j0 = jp * kLanes;
  __mmask8 lanes[kLanes][MR];
  __m512d sum[kLanes][MR];
  for (int j = 0; j < kLanes; ++j) {
    for (int r = 0; r < MR; ++r) {
      const int i0 = (ip + r) * kLanes;
      lanes[j][r] = j0 + j < cols ? LowerLanes(i0, j0 + j, cols) : 0;
      sum[j][r] = _mm512_maskz_loadu_pd(
          lanes[j][r], c + static_cast<int64_t>(j0 + j) * ldc + i0);
    }
  }
  const double* rows[MR];
  for (int r = 0; r < MR; ++r) {
    rows[r] = packed + static_cast<int64_t>(ip + r) * m * kLanes;
  }
  const double* columns = packed + static_cast<int64_t>(jp) * m * kLanes;
  for (int k = 0; k < m; ++k) {
    __m512d row[MR];
    for (int r = 0; r < MR; ++r) row[r] = _mm512_load_pd(rows[r] + k * kLanes);
    for (int j = 0; j < kLanes; ++j) {
      const __m512d column = _mm512_set1_pd(columns[k * kLanes + j]);
      for (int r = 0; r < MR; ++r) {
        sum[j][r] = _mm512_fmadd_pd(row[r], column, sum[j][r]);
      }
    }
  }
  for (int j = 0; j < kLanes; ++j) {
    for (int r = 0; r < MR; ++r) {
      const int i0 = (ip + r) * kLanes;
      _mm512_mask_storeu_pd(c + static_cast<int64_t>(j0 + j) * ldc + i0,
                            lanes[j][r], sum[j][r]);
    }
  }
}

}  // namespace

bool LowerGramKernelAvailable() { return internal::CpuHasAvx512(); }

NULLSPACE_TARGET_AVX512 void AddNormalEquationsAvx512(const double* a, int rows,
                                                      int cols, int lda,
                                                      const double* y,
                                                      double* c, int ldc,
                                                      double* b) {
  if (rows <= 0 || cols <= 0) return;
  const int panels = (cols + kLanes - 1) / kLanes;
  const int pass_rows = static_cast<int>(std::max<int64_t>(
      kLanes,
      std::min<int64_t>(rows, kPassDoubles / (int64_t{panels} * kLanes))));
  double* packed = pack_buffer.Get(int64_t{pass_rows} * panels * kLanes);
  for (int k0 = 0; k0 < rows; k0 += pass_rows) {
    const int m = std::min(pass_rows, rows - k0);
    PackRows(a + static_cast<int64_t>(k0) * lda, m, cols, lda,
             y != nullptr ? y + k0 : nullptr, packed, b);
    // Lower triangle: row panels from the diagonal panel down, three at a
    // time.
    for (int jp = 0; jp < panels; ++jp) {
      int ip = jp;
      for (; ip + 3 <= panels; ip += 3) {
        AddTile<3>(packed, m, ip, jp, cols, c, ldc);
      }
      if (panels - ip == 2) AddTile<2>(packed, m, ip, jp, cols, c, ldc);
      if (panels - ip == 1) AddTile<1>(packed, m, ip, jp, cols, c, ldc);
    }
  }
}

#else  // not x86-64: AddNormalEquationsBlock always calls OpenBLAS.

bool LowerGramKernelAvailable() { return false; }

void AddNormalEquationsAvx512(const double*, int, int, int, const double*,
                              double*, int, double*) {
  LOG(FATAL) << "AddNormalEquationsAvx512 called on a CPU without AVX-512";
}

#endif

}  // namespace nullspace::internal
