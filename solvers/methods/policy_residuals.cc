#include "solvers/methods/policy_residuals.h"

#include <glog/logging.h>

#include "datasets/training_checks.h"

namespace nullspace::internal {
namespace {

// Appends samples of equal block size.
PolicyResiduals Empty(const std::string& path, const std::string& kind,
                      int dim) {
  PolicyResiduals r;
  r.path = path;
  r.kind = kind;
  r.dim = dim;
  r.begin.push_back(0);
  return r;
}

}  // namespace

PolicyResiduals PolicyResiduals::Subset(
    const std::vector<int64_t>& samples) const {
  PolicyResiduals out = Empty(path, kind, dim);
  out.left_out = left_out;
  int64_t total = 0;
  for (int64_t n : samples) total += RowCount(n);
  out.x.resize(static_cast<Eigen::Index>(samples.size()), dim);
  out.rows.resize(total, dim);
  out.targets.resize(total);
  int64_t at = 0;
  for (size_t i = 0; i < samples.size(); ++i) {
    const int64_t n = samples[i];
    out.x.row(static_cast<Eigen::Index>(i)) = x.row(n);
    const int64_t count = RowCount(n);
    out.rows.middleRows(at, count) = rows.middleRows(begin[n], count);
    out.targets.segment(at, count) = targets.segment(begin[n], count);
    at += count;
    out.begin.push_back(at);
    out.source.push_back(source[n]);
  }
  return out;
}

PolicyResiduals KnownProjectionResiduals(const Dataset& data) {
  CHECK(data.has_u() && data.has_projection());
  const int dim = data.dim;
  PolicyResiduals r = Empty(data.path, "known projection", dim);
  const int64_t n = data.size();
  r.x = data.x;
  r.rows.resize(n * dim, dim);
  r.targets.resize(n * dim);
  for (int64_t i = 0; i < n; ++i) {
    r.rows.middleRows(i * dim, dim) = data.Projection(i);
    r.targets.segment(i * dim, dim) = data.u.row(i).transpose();
    r.begin.push_back((i + 1) * dim);
    r.source.push_back(i);
  }
  return r;
}

PolicyResiduals InconsistencyResiduals(const Dataset& data,
                                       InconsistencyWeighting weighting,
                                       double largest_norm) {
  CHECK(data.has_u());
  const int dim = data.dim;
  PolicyResiduals r = Empty(data.path,
                            weighting == InconsistencyWeighting::kByNorm
                                ? "norm-weighted inconsistency"
                                : "inconsistency",
                            dim);
  const int64_t n = data.size();
  const VectorXd norms = ActionNorms(data.u);
  const double largest = largest_norm > 0.0 ? largest_norm
                         : n > 0            ? norms.maxCoeff()
                                            : 0.0;
  std::vector<int64_t> kept;
  for (int64_t i = 0; i < n; ++i) {
    if (!IsZeroAction(norms(i), largest)) kept.push_back(i);
  }
  r.left_out = n - static_cast<int64_t>(kept.size());
  const Eigen::Index m = static_cast<Eigen::Index>(kept.size());
  r.x.resize(m, dim);
  r.rows.resize(m, dim);
  r.targets.resize(m);
  for (Eigen::Index k = 0; k < m; ++k) {
    const int64_t i = kept[k];
    r.x.row(k) = data.x.row(i);
    const double w =
        weighting == InconsistencyWeighting::kByNorm ? norms(i) / largest : 1.0;
    r.rows.row(k) = w * data.u.row(i) / norms(i);
    r.targets(k) = w * norms(i);
    r.begin.push_back(k + 1);
    r.source.push_back(i);
  }
  return r;
}

PolicyResiduals ReconstructionResiduals(const EuclidReconstruction& rec,
                                        const std::string& path) {
  const int dim = rec.dim;
  PolicyResiduals r = Empty(path, "reconstructed points", dim);
  int64_t samples = 0, total = 0;
  for (const EuclidPoint& p : rec.points) {
    if (p.rank == 0) continue;
    ++samples;
    total += p.rank;
  }
  r.x.resize(samples, dim);
  r.rows.resize(total, dim);
  r.targets.resize(total);
  int64_t s = 0, at = 0;
  for (size_t i = 0; i < rec.points.size(); ++i) {
    const EuclidPoint& p = rec.points[i];
    if (p.rank == 0) {
      ++r.left_out;
      continue;
    }
    r.x.row(s) = p.state.transpose();
    const RowMatrix weighted =
        p.singular_values.asDiagonal() * p.span.transpose();
    r.rows.middleRows(at, p.rank) = weighted;
    r.targets.segment(at, p.rank) = weighted * p.policy;
    at += p.rank;
    r.begin.push_back(at);
    r.source.push_back(static_cast<int64_t>(i));
    ++s;
  }
  return r;
}

PolicyResiduals DirectResiduals(const RowMatrix& x, const RowMatrix& targets,
                                const std::string& path) {
  CHECK_EQ(x.rows(), targets.rows());
  CHECK_EQ(x.cols(), targets.cols());
  const int dim = static_cast<int>(x.cols());
  PolicyResiduals r = Empty(path, "direct", dim);
  const int64_t n = x.rows();
  r.x = x;
  r.rows.resize(n * dim, dim);
  r.targets.resize(n * dim);
  for (int64_t i = 0; i < n; ++i) {
    r.rows.middleRows(i * dim, dim) = RowMatrix::Identity(dim, dim);
    r.targets.segment(i * dim, dim) = targets.row(i).transpose();
    r.begin.push_back((i + 1) * dim);
    r.source.push_back(i);
  }
  return r;
}

}  // namespace nullspace::internal
