#include "solvers/methods/euclid_reconstruction.h"

#include <glog/logging.h>

#include <Eigen/SVD>
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <sstream>

#include "base/format.h"
#include "base/parallel_for.h"
#include "solvers/linalg/linear_least_squares.h"
#include "solvers/methods/state_index.h"

namespace nullspace::internal {

int64_t CountRepeatedRows(const ConstRowMatrixRef& m,
                          const std::vector<Eigen::Index>& rows) {
  std::vector<Eigen::Index> order(rows);
  auto less = [&](Eigen::Index a, Eigen::Index b) {
    for (Eigen::Index c = 0; c < m.cols(); ++c) {
      if (m(a, c) != m(b, c)) return m(a, c) < m(b, c);
    }
    return false;
  };
  std::sort(order.begin(), order.end(), less);
  int64_t repeated = 0;
  for (size_t i = 1; i < order.size(); ++i) {
    if (m.row(order[i]) == m.row(order[i - 1])) ++repeated;
  }
  return repeated;
}

EuclidPoint SolveEuclidPoint(const RowMatrix& observations,
                             const EuclidOptions& options) {
  const Eigen::Index dim = observations.cols();
  CHECK_GE(dim, 1);
  EuclidPoint point;
  point.policy = VectorXd::Zero(dim);
  point.span = RowMatrix(dim, 0);
  point.singular_values = VectorXd(0);
  point.count = observations.rows();

  // Non-zero observations; u = 0 says 0ᵀa = 0, no information.
  std::vector<Eigen::Index> used;
  std::vector<double> norms;
  for (Eigen::Index i = 0; i < observations.rows(); ++i) {
    const double norm = observations.row(i).stableNorm();
    if (norm == 0.0) {
      ++point.zero_actions;
      continue;
    }
    used.push_back(i);
    norms.push_back(norm);
  }
  point.duplicates = CountRepeatedRows(observations, used);
  if (used.empty()) return point;

  // Row i: a_iᵀ a = ‖a_i‖². Kept unscaled: noise ε in an observation
  // enters this equation with a size independent of ‖a_i‖, while dividing
  // by ‖a_i‖ would amplify the noise of short observations.
  const Eigen::Index m = static_cast<Eigen::Index>(used.size());
  MatrixXd a(m, dim);
  VectorXd d(m);
  for (Eigen::Index i = 0; i < m; ++i) {
    a.row(i) = observations.row(used[i]);
    d(i) = norms[i] * norms[i];
  }
  Eigen::JacobiSVD<MatrixXd> svd(a, Eigen::ComputeThinU | Eigen::ComputeThinV);
  const VectorXd& s = svd.singularValues();
  int rank = 0;
  while (rank < s.size() && s(rank) > options.rank_threshold * s(0)) ++rank;
  point.rank = rank;
  if (rank == 0) return point;
  const MatrixXd v = svd.matrixV().leftCols(rank);
  const VectorXd coefficients = (svd.matrixU().leftCols(rank).transpose() * d)
                                    .cwiseQuotient(s.head(rank));
  point.policy = v * coefficients;
  point.span = v;
  point.singular_values = s.head(rank);
  point.condition = rank <= 1 ? 1.0 : s(0) / s(rank - 1);
  const VectorXd misfit = a * point.policy - d;
  double sum = 0.0;
  for (Eigen::Index i = 0; i < m; ++i) {
    sum += (misfit(i) / norms[i]) * (misfit(i) / norms[i]);
  }
  point.residual = std::sqrt(sum / static_cast<double>(m));
  return point;
}

EuclidReconstruction ReconstructPolicy(const ConstRowMatrixRef& x,
                                       const ConstRowMatrixRef& u,
                                       const EuclidOptions& options) {
  CHECK_EQ(x.rows(), u.rows());
  CHECK_EQ(x.cols(), u.cols());
  CHECK_GE(x.rows(), 1);
  EuclidReconstruction result;
  result.dim = static_cast<int>(x.cols());
  result.tolerance = options.tolerance;
  const StateIndex index(x);
  std::vector<StateGroup> groups = GroupStates(index, options.tolerance);
  // The points' least squares on `threads` threads, each a contiguous
  // range of points.
  const int64_t count = static_cast<int64_t>(groups.size());
  result.points.resize(groups.size());
  auto solve_range = [&](int64_t begin, int64_t end) {
    RowMatrix observations;
    for (int64_t p = begin; p < end; ++p) {
      StateGroup& group = groups[p];
      observations.resize(static_cast<Eigen::Index>(group.rows.size()),
                          x.cols());
      for (size_t i = 0; i < group.rows.size(); ++i) {
        observations.row(static_cast<Eigen::Index>(i)) = u.row(group.rows[i]);
      }
      EuclidPoint& point = result.points[p];
      point = SolveEuclidPoint(observations, options);
      point.state = std::move(group.state);
      point.rows = std::move(group.rows);
      point.extent = group.extent;
    }
  };
  ParallelFor(count, options.threads, /*min_per_worker=*/512, solve_range);
  std::vector<double> residuals;
  for (const EuclidPoint& point : result.points) {
    if (point.rank == result.dim) {
      ++result.full_rank;
      result.max_condition = std::max(result.max_condition, point.condition);
    } else if (point.rank > 0) {
      ++result.rank_deficient;
    } else {
      ++result.no_information;
    }
    if (point.count - point.zero_actions == 1) ++result.single_observation;
    if (point.condition > options.ill_conditioned) ++result.ill_conditioned;
    if (point.extent > options.tolerance) ++result.chained;
    result.zero_actions += point.zero_actions;
    result.duplicates += point.duplicates;
    if (point.rank > 0) {
      residuals.push_back(point.residual);
      result.max_residual = std::max(result.max_residual, point.residual);
    }
  }
  if (!residuals.empty()) {
    std::nth_element(residuals.begin(),
                     residuals.begin() + residuals.size() / 2, residuals.end());
    result.median_residual = residuals[residuals.size() / 2];
  }
  return result;
}

std::string EuclidReconstruction::Report() const {
  std::ostringstream out;
  out << "euclid reconstruction (Theorem 3.1): " << points.size()
      << " points (tolerance " << tolerance << ")\n";
  out << "  full rank (rank " << dim << "): " << full_rank
      << ", rank-deficient: " << rank_deficient
      << " (only the component in the observed span), no information: "
      << no_information << "\n";
  out << "  largest condition number (full-rank points): "
      << (full_rank > 0 ? Format("%.3g", max_condition) : std::string("n/a"))
      << "; residual median " << Format("%.3g", median_residual) << ", max "
      << Format("%.3g", max_residual) << "\n";
  if (single_observation > 0) {
    out << "  warning: " << single_observation
        << " points have a single observation (rank 1: not reconstructible "
           "beyond the observation itself)\n";
  }
  if (zero_actions > 0) {
    out << "  warning: " << zero_actions
        << " rows have u = 0 and carry no equation\n";
  }
  if (duplicates > 0) {
    out << "  warning: " << duplicates
        << " rows repeat an observation at their point (no new rank)\n";
  }
  if (ill_conditioned > 0) {
    out << "  warning: " << ill_conditioned
        << " points are ill-conditioned (near-parallel constraints amplify "
           "noise by the condition number)\n";
  }
  if (chained > 0) {
    out << "  warning: " << chained
        << " points chain rows further apart than the tolerance\n";
  }
  return out.str();
}

std::vector<std::string> EuclidReconstruction::Columns() const {
  std::vector<std::string> columns;
  for (int d = 1; d <= dim; ++d) columns.push_back("x" + std::to_string(d));
  for (int d = 1; d <= dim; ++d) columns.push_back("a" + std::to_string(d));
  columns.insert(columns.end(), {"rank", "count", "condition", "residual"});
  return columns;
}

RowMatrix EuclidReconstruction::Table() const {
  RowMatrix table(static_cast<Eigen::Index>(points.size()), 2 * dim + 4);
  for (size_t i = 0; i < points.size(); ++i) {
    const EuclidPoint& p = points[i];
    auto row = table.row(static_cast<Eigen::Index>(i));
    row.head(dim) = p.state.transpose();
    row.segment(dim, dim) = p.policy.transpose();
    row(2 * dim) = p.rank;
    row(2 * dim + 1) = static_cast<double>(p.count);
    row(2 * dim + 2) = p.condition;
    row(2 * dim + 3) = p.residual;
  }
  return table;
}

}  // namespace nullspace::internal
