#include "problems/rows/projection_factors.h"

#include <glog/logging.h>

#include <Eigen/Cholesky>
#include <algorithm>
#include <cmath>
#include <vector>

#include "base/parallel_for.h"

namespace nullspace::internal {
namespace {

// Relative size of a pivot that counts as zero, and of the largest entry
// of N by which the checks may miss.
constexpr double kPivotTolerance = 1e-12;
constexpr double kCheckTolerance = 1e-11;

constexpr int kSmall = 12;
using SmallMatrix =
    Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, 0, kSmall, kSmall>;

// Factors samples [begin, end) into their blocks of `factors` (sized).
// Matrix: MatrixXd, or a small fixed-capacity matrix (no heap, faster) for
// D up to kSmall.
template <typename Matrix>
void FactorRange(const Dataset& data, int64_t begin, int64_t end,
                 ProjectionFactors* factors) {
  using Vector = Eigen::Matrix<double, Eigen::Dynamic, 1, 0,
                               Matrix::MaxRowsAtCompileTime, 1>;
  const int dim = data.dim;
  Matrix n_matrix(dim, dim), m_matrix(dim, dim), check(dim, dim);
  Matrix upper(dim, dim), lt_p(dim, dim), gram(dim, dim);
  Eigen::PermutationMatrix<Eigen::Dynamic, Matrix::MaxRowsAtCompileTime, int>
      permutation(dim);
  Eigen::LDLT<Matrix> ldlt(dim);
  Vector u(dim), mu(dim), pivots(dim);
  std::vector<int> kept;
  for (int64_t s = begin; s < end; ++s) {
    n_matrix = data.Projection(s);
    u = data.u.row(s).transpose();
    const double scale = std::max(n_matrix.cwiseAbs().maxCoeff(), 1e-300);
    const double tolerance = kCheckTolerance * scale;
    int rank = dim;
    bool factored = false;
    ldlt.compute(n_matrix);  // reads the lower triangle only
    pivots = ldlt.vectorD();
    const double largest = pivots.cwiseAbs().maxCoeff();
    kept.clear();
    for (int i = 0; i < dim; ++i) {
      if (pivots(i) > kPivotTolerance * largest) kept.push_back(i);
    }
    // (info() may flag the zero pivots of a semidefinite N: the result is
    // checked instead.)
    if (static_cast<int>(kept.size()) < dim) {
      // Rows √D_i (Lᵀ P)_i: with P N Pᵀ = L D Lᵀ, N = (LᵀP)ᵀ D (LᵀP).
      upper = ldlt.matrixU();  // Lᵀ
      permutation = ldlt.transpositionsP();
      lt_p.noalias() = upper * permutation;
      rank = static_cast<int>(kept.size());
      for (int i = 0; i < rank; ++i) {
        m_matrix.row(i) = std::sqrt(pivots(kept[i])) * lt_p.row(kept[i]);
      }
      // N = MᵀM (so N is symmetric) and M Mᵀ = I (so N² = N).
      check.noalias() =
          m_matrix.topRows(rank).transpose() * m_matrix.topRows(rank);
      if ((check - n_matrix).cwiseAbs().maxCoeff() <= tolerance) {
        if (rank == 0) {
          factored = true;  // N = 0: the sample only adds ‖u‖²
        } else {
          gram.resize(rank, rank);
          gram.noalias() =
              m_matrix.topRows(rank) * m_matrix.topRows(rank).transpose();
          gram.diagonal().array() -= 1.0;
          factored = gram.cwiseAbs().maxCoeff() <= kCheckTolerance;
        }
      }
    }
    double* rows = factors->factor.data() + s * dim * dim;
    double* target = factors->target.data() + s * dim;
    if (factored) {
      mu.head(rank).noalias() = m_matrix.topRows(rank) * u;
      for (int i = 0; i < rank; ++i) {
        for (int d = 0; d < dim; ++d) rows[i * dim + d] = m_matrix(i, d);
        target[i] = mu(i);
      }
      factors->omitted(s) =
          std::max(0.0, u.squaredNorm() - mu.head(rank).squaredNorm());
    } else {
      rank = dim;
      std::copy(data.Projection(s).data(),
                data.Projection(s).data() + dim * dim, rows);
      for (int i = 0; i < dim; ++i) target[i] = u(i);
      factors->omitted(s) = 0.0;
    }
    factors->ranks[s] = rank;
  }
}

}  // namespace

ProjectionFactors FactorProjections(const Dataset& data, int threads) {
  CHECK(data.has_projection() && data.has_u());
  const int64_t samples = data.size();
  const int dim = data.dim;
  ProjectionFactors factors;
  factors.dim = dim;
  factors.ranks.resize(samples);
  factors.factor.resize(static_cast<size_t>(samples) * dim * dim);
  factors.target.resize(static_cast<size_t>(samples) * dim);
  factors.omitted.resize(samples);
  ParallelFor(samples, threads, /*min_per_worker=*/2000,
              [&](int64_t begin, int64_t end) {
                if (dim <= kSmall) {
                  FactorRange<SmallMatrix>(data, begin, end, &factors);
                } else {
                  FactorRange<MatrixXd>(data, begin, end, &factors);
                }
              });
  for (int rank : factors.ranks) {
    factors.max_rank = std::max(factors.max_rank, rank);
  }
  return factors;
}

}  // namespace nullspace::internal
