// The known-projection residual N_n ∇φ(x_n) − u_n in fewer rows. When N is
// an orthogonal projection (N = Nᵀ = N²) of rank r < D, a factor M (r × D)
// with N = MᵀM gives, for every gradient g,
//
//     ‖N g − u‖² = gᵀN g − 2uᵀN g + uᵀu = ‖M g − M u‖² + (‖u‖² − ‖M u‖²),
//
// so the sample's D rows can be replaced by the r rows M g − M u plus a
// constant that no weight changes. The normal equations are then summed
// from r instead of D rows per sample (on the 7-link arm with one- and
// two-dimensional tasks, 5.5 instead of 7: −21 % of the rank-k updates).
// M = √D_r L_rᵀ P from the pivoted LDLᵀ factorisation P N Pᵀ = L D Lᵀ
// (Eigen::LDLT), keeping the pivots above 10⁻¹² of the largest (projections
// computed in double precision leave rounding pivots of ~10⁻¹⁴).
//
// A sample keeps its D rows (M = N, target u, constant 0) unless MᵀM
// reproduces N (to 10⁻¹¹ of its largest entry; so N is symmetric) and
// M Mᵀ = I (to 10⁻¹¹; so N² = N): non-orthogonal projections (dynamically
// consistent ones, datasets/simulation/force_control.h), full-rank and noisy N
// are used as they are.
//
//   const ProjectionFactors factors = FactorProjections(data, threads);
//   KnownProjectionRows rows(&basis, &data, {}, &factors);
//
// Only for least squares: a robust loss sees a sample's squared norm, and
// a loss of ‖M g − M u‖² is not a loss of ‖N g − u‖².
#ifndef NULLSPACE_PROBLEMS_ROWS_PROJECTION_FACTORS_H_
#define NULLSPACE_PROBLEMS_ROWS_PROJECTION_FACTORS_H_

#include <algorithm>
#include <cstdint>
#include <numeric>
#include <vector>

#include <nullspace/base/matrix.h>
#include <nullspace/datasets/dataset.h>

namespace nullspace::internal {

struct ProjectionFactors {
  int dim = 0;
  // rank(N_n) rows per sample: M_n in the first ranks[n] rows of a D × D
  // block (row-major) of `factor`, M_n u_n in the first ranks[n] of D
  // values of `target`.
  // (Eigen vectors: not zero-filled before the threads write them.)
  std::vector<int> ranks;
  VectorXd factor;
  VectorXd target;
  // ‖u_n‖² − ‖M_n u_n‖² per sample (0 when N_n is kept whole).
  VectorXd omitted;
  int max_rank = 0;

  int64_t num_samples() const { return static_cast<int64_t>(ranks.size()); }
  // Samples whose N was replaced by a shorter factor.
  int64_t reduced() const {
    return std::count_if(ranks.begin(), ranks.end(),
                         [&](int r) { return r < dim; });
  }
  // Σ ranks, against D per sample unreduced.
  int64_t total_rows() const {
    return std::accumulate(ranks.begin(), ranks.end(), int64_t{0});
  }
  int rank(int64_t n) const { return ranks[n]; }
  const double* rows(int64_t n) const { return factor.data() + n * dim * dim; }
  const double* targets(int64_t n) const { return target.data() + n * dim; }
};

// The known-projection residual rows of sample s: M_s and M_s u_s from
// `factors`, or N_s and u_s (D rows) when `factors` is null.
struct KnownResidualRows {
  const double* projection;  // rows × D, row-major
  const double* target;      // rows values
  int rows;
};
inline KnownResidualRows KnownRowsOf(const Dataset& data,
                                     const ProjectionFactors* factors,
                                     int64_t s) {
  if (factors != nullptr) {
    return {factors->rows(s), factors->targets(s), factors->rank(s)};
  }
  return {data.projection.row(s).data(), data.u.row(s).data(), data.dim};
}

// Factors every sample of `data` (needs the projection and u; CHECKed) on
// `threads` threads (0: all cores).
ProjectionFactors FactorProjections(const Dataset& data, int threads);

}  // namespace nullspace::internal

#endif  // NULLSPACE_PROBLEMS_ROWS_PROJECTION_FACTORS_H_
