#include "solvers/linalg/kronecker_normal_equations.h"

#include <glog/logging.h>

#include <algorithm>
#include <cmath>
#include <memory>
#include <numeric>

#include "base/parallel_for.h"
#include "base/simd_dispatch.h"
#include "solvers/linalg/blas.h"

namespace nullspace::internal {
namespace {

// Row s of `features` (count × k) times √|g_s| into the top of `out`
// (g_s > 0) or its bottom (g_s < 0), g_s = weights[s·stride]; rows with
// g_s = 0 are skipped. Returns the number of positive rows; *negative_begin
// receives the first negative row.
// Once per instruction set (base/simd_dispatch.h): in the baseline's 2-wide
// stores these scaled copies were a sixth of the kernel's time.
NULLSPACE_SIMD_CLONES
int SplitScaledRows(const double* features, int count, int k,
                    const double* weights, int stride, double* out,
                    int* negative_begin) {
  int up = 0, down = count;
  for (int s = 0; s < count; ++s) {
    const double g = weights[static_cast<ptrdiff_t>(s) * stride];
    if (g == 0.0) continue;
    const double root = std::sqrt(std::abs(g));
    const double* __restrict f = features + static_cast<ptrdiff_t>(s) * k;
    double* __restrict o =
        out + static_cast<ptrdiff_t>(g > 0.0 ? up++ : --down) * k;
    for (int j = 0; j < k; ++j) o[j] = root * f[j];
  }
  *negative_begin = down;
  return up;
}

// Samples per kernel call (before the sign split): 1024 × 100 features is
// 0.8 MB, within a core's L2 cache.
constexpr int kBlockSamples = 1024;

// One thread's sums of the weighted Grams over a list of samples.
class KroneckerAccumulator {
 public:
  explicit KroneckerAccumulator(const KroneckerRows& rows)
      : rows_(rows),
        k_(rows.num_features()),
        d_(rows.block_dim()),
        pairs_(d_ * (d_ + 1) / 2),
        features_(static_cast<size_t>(kBlockSamples) * k_),
        weights_(static_cast<size_t>(kBlockSamples) * pairs_),
        scaled_(static_cast<size_t>(kBlockSamples) * k_),
        positive_(static_cast<size_t>(pairs_) * k_ * k_),
        negative_(static_cast<size_t>(pairs_) * k_ * k_),
        rhs_(static_cast<size_t>(k_) * d_),
        block_(static_cast<size_t>(std::max(rows.max_rows(), 1)) * d_),
        target_(static_cast<size_t>(std::max(rows.max_rows(), 1))),
        h_(static_cast<size_t>(d_)) {
    for (int d = 0; d < d_; ++d) {
      for (int e = 0; e <= d; ++e) pair_of_.push_back({d, e});
    }
  }

  // Adds samples begin…end into `*sums` (P×P, both triangles, added to).
  void Add(const int64_t* begin, const int64_t* end, NormalEquations* sums) {
    std::fill(positive_.begin(), positive_.end(), 0.0);
    std::fill(negative_.begin(), negative_.end(), 0.0);
    std::fill(rhs_.begin(), rhs_.end(), 0.0);
    double yy = 0.0;
    for (const int64_t* it = begin; it != end; ++it) {
      const int64_t n = *it;
      const int m = rows_.NumRows(n);
      ++sums->samples;
      sums->rows += rows_.EquationCount(n);
      yy += rows_.ResidualOffset(n);
      if (m == 0) continue;
      double* f = features_.data() + static_cast<size_t>(filled_) * k_;
      rows_.Factors(n, f, block_.data(), target_.data());
      double* g = weights_.data() + static_cast<size_t>(filled_) * pairs_;
      double* hv = h_.data();
      std::fill(h_.begin(), h_.end(), 0.0);
      for (int p = 0; p < pairs_; ++p) g[p] = 0.0;
      for (int j = 0; j < m; ++j) {
        const double* r = block_.data() + static_cast<size_t>(j) * d_;
        const double y = target_[j];
        yy += y * y;
        int p = 0;
        for (int d = 0; d < d_; ++d) {
          hv[d] += r[d] * y;
          for (int e = 0; e <= d; ++e, ++p) g[p] += r[d] * r[e];
        }
      }
      for (int k = 0; k < k_; ++k) {
        double* out = rhs_.data() + static_cast<size_t>(k) * d_;
        for (int d = 0; d < d_; ++d) out[d] += f[k] * hv[d];
      }
      if (++filled_ == kBlockSamples) Flush();
    }
    Flush();
    sums->yy += yy;
    Finish(sums);
  }

 private:
  // The pending samples' weighted Grams into the sums.
  void Flush() {
    if (filled_ == 0) return;
    const size_t kk = static_cast<size_t>(k_) * k_;
    for (int p = 0; p < pairs_; ++p) {
      int down = filled_;
      const int up =
          SplitScaledRows(features_.data(), filled_, k_, weights_.data() + p,
                          pairs_, scaled_.data(), &down);
      AddNormalEquationsBlock(scaled_.data(), up, k_, k_, nullptr,
                              positive_.data() + p * kk, k_, nullptr);
      AddNormalEquationsBlock(scaled_.data() + static_cast<size_t>(down) * k_,
                              filled_ - down, k_, k_, nullptr,
                              negative_.data() + p * kk, k_, nullptr);
    }
    filled_ = 0;
  }

  // Block (d, e) of BᵀB at entries (k·D + d, l·D + e), and its mirror.
  void Finish(NormalEquations* sums) const {
    const size_t kk = static_cast<size_t>(k_) * k_;
    MatrixXd& lhs = sums->lhs;
    for (int p = 0; p < pairs_; ++p) {
      const int d = pair_of_[p].first, e = pair_of_[p].second;
      const double* plus = positive_.data() + p * kk;
      const double* minus = negative_.data() + p * kk;
      for (int l = 0; l < k_; ++l) {
        for (int k = 0; k < k_; ++k) {
          // Column-major K×K, lower triangle: (max, min).
          const size_t at = k >= l ? static_cast<size_t>(l) * k_ + k
                                   : static_cast<size_t>(k) * k_ + l;
          const double v = plus[at] - minus[at];
          lhs(k * d_ + d, l * d_ + e) += v;
          if (d != e) lhs(l * d_ + e, k * d_ + d) += v;
        }
      }
    }
    for (int i = 0; i < k_ * d_; ++i) sums->rhs(i) += rhs_[i];
  }

  const KroneckerRows& rows_;
  const int k_, d_, pairs_;
  std::vector<std::pair<int, int>> pair_of_;
  std::vector<double> features_;  // pending samples' f, kBlockSamples × K
  std::vector<double> weights_;   // their (G)_de, kBlockSamples × pairs
  std::vector<double> scaled_;    // √|g| f of one pair
  std::vector<double> positive_, negative_;  // per pair, K×K column-major
  std::vector<double> rhs_;                  // Σ f ⊗ h, K×D row-major
  std::vector<double> block_, target_;       // one sample's R_n and y_n
  std::vector<double> h_;                    // its R_nᵀ y_n
  int filled_ = 0;
};

}  // namespace

std::vector<NormalEquations> AccumulateKroneckerParts(
    const KroneckerRows& rows, const std::vector<int>& part, int parts,
    int threads) {
  return SumPartsOnThreads(
      rows.num_samples(), rows.num_parameters(), part, parts, threads,
      [&rows]() -> SampleAdder {
        auto accumulator = std::make_shared<KroneckerAccumulator>(rows);
        return [accumulator](const int64_t* begin, const int64_t* end,
                             NormalEquations* sums) {
          accumulator->Add(begin, end, sums);
        };
      });
}

double KroneckerSquaredResidual(const KroneckerRows& rows, const VectorXd& w,
                                int threads) {
  const int64_t s = rows.num_samples();
  const int k_count = rows.num_features(), dim = rows.block_dim();
  CHECK_EQ(w.size(), rows.num_parameters());
  const int64_t min_per_worker = 256;
  std::vector<double> sums(ParallelWorkers(s, threads, min_per_worker), 0.0);
  auto work = [&](int64_t begin, int64_t end, int t) {
    const int rows_max = std::max(rows.max_rows(), 1);
    std::vector<double> f(k_count), r(static_cast<size_t>(rows_max) * dim),
        y(rows_max), a(dim);
    double sum = 0.0;
    for (int64_t n = begin; n < end; ++n) {
      const int m = rows.NumRows(n);
      sum += rows.ResidualOffset(n);
      if (m == 0) continue;
      rows.Factors(n, f.data(), r.data(), y.data());
      std::fill(a.begin(), a.end(), 0.0);
      for (int k = 0; k < k_count; ++k) {
        const double* wk = w.data() + static_cast<ptrdiff_t>(k) * dim;
        for (int d = 0; d < dim; ++d) a[d] += f[k] * wk[d];
      }
      for (int j = 0; j < m; ++j) {
        double v = -y[j];
        for (int d = 0; d < dim; ++d) v += r[j * dim + d] * a[d];
        sum += v * v;
      }
    }
    sums[t] = sum;
  };
  ParallelFor(s, threads, min_per_worker, work);
  return std::accumulate(sums.begin(), sums.end(), 0.0);
}

}  // namespace nullspace::internal
