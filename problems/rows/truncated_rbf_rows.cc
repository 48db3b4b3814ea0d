#include "problems/rows/truncated_rbf_rows.h"

#include <glog/logging.h>

#include <algorithm>
#include <cmath>
#include <nanoflann.hpp>
#include <utility>

#include "problems/rows/projected_gradient_rows.h"

namespace nullspace::internal {

struct NearCentres::Tree {
  // nanoflann dataset adaptor over the rows of a RowMatrix.
  struct Points {
    const RowMatrix* m;
    size_t kdtree_get_point_count() const { return m->rows(); }
    double kdtree_get_pt(size_t i, size_t d) const { return (*m)(i, d); }
    template <class Box>
    bool kdtree_get_bbox(Box&) const {
      return false;
    }
  };
  using Index = nanoflann::KDTreeSingleIndexAdaptor<
      nanoflann::L2_Simple_Adaptor<double, Points>, Points, -1, int>;
  RowMatrix centres;
  VectorXd low, high;  // bounding box of the centres
  Points points;
  std::unique_ptr<Index> index;
};

NearCentres::NearCentres(const RowMatrix& centres, double radius)
    : tree_(std::make_unique<Tree>()), radius_(radius) {
  CHECK_GT(centres.rows(), 0);
  tree_->centres = centres;
  tree_->points.m = &tree_->centres;
  tree_->low = centres.colwise().minCoeff().transpose();
  tree_->high = centres.colwise().maxCoeff().transpose();
  tree_->index = std::make_unique<Tree::Index>(
      static_cast<int>(centres.cols()), tree_->points,
      nanoflann::KDTreeSingleIndexAdaptorParams(8));
  tree_->index->buildIndex();
}

NearCentres::~NearCentres() = default;

void NearCentres::Find(const double* x, std::vector<int>* out) const {
  // When the whole bounding box is within the radius, every centre is.
  const int dim = static_cast<int>(tree_->low.size());
  double farthest = 0.0;
  for (int d = 0; d < dim; ++d) {
    const double e = std::max(std::abs(x[d] - tree_->low(d)),
                              std::abs(x[d] - tree_->high(d)));
    farthest += e * e;
  }
  if (farthest <= radius_ * radius_) {
    out->resize(tree_->centres.rows());
    for (size_t i = 0; i < out->size(); ++i) (*out)[i] = static_cast<int>(i);
    return;
  }
  thread_local std::vector<std::pair<int, double>> matches;
  matches.clear();
  nanoflann::SearchParams params;
  params.sorted = false;
  tree_->index->radiusSearch(x, radius_ * radius_, matches, params);
  out->resize(matches.size());
  for (size_t i = 0; i < matches.size(); ++i) (*out)[i] = matches[i].first;
  std::sort(out->begin(), out->end());
}

double TruncationRadius(double width, double cutoff) {
  CHECK(cutoff > 0.0 && cutoff < 1.0);
  return width * std::sqrt(2.0 * std::log(1.0 / cutoff));
}

TruncatedPotentialRows::TruncatedPotentialRows(const GaussianRbf* basis,
                                               const Dataset* data, bool known,
                                               std::vector<int64_t> samples,
                                               double cutoff,
                                               double action_scale,
                                               const ProjectionFactors* factors)
    : basis_(basis),
      data_(data),
      known_(known),
      samples_(std::move(samples)),
      action_scale_(action_scale),
      factors_(known ? factors : nullptr),
      max_rows_(!known     ? 1
                : factors_ ? factors_->max_rank
                           : data->dim),
      near_(basis->centres(), TruncationRadius(basis->width(), cutoff)) {
  CHECK(data_->has_u());
  CHECK(!known_ || data_->has_projection());
  CHECK(factors_ == nullptr || factors_->num_samples() == data_->size());
  CHECK_EQ(basis_->dim(), data_->dim);
  if (!known_ && !(action_scale_ > 0.0)) {
    action_scale_ = ActionScale(data_->u);
    CHECK_GT(action_scale_, 0.0) << "no sample with u != 0";
  }
  centres_by_dim_ = CentresByDimension(basis_->centres());
}

int64_t TruncatedPotentialRows::num_samples() const {
  return samples_.empty() ? data_->size()
                          : static_cast<int64_t>(samples_.size());
}

void TruncatedPotentialRows::LocalRows(int64_t n, std::vector<int>* parameters,
                                       double* jacobian, double* target) const {
  const int64_t s = Sample(n);
  const int dim = data_->dim;
  const double* x = data_->x.row(s).data();
  near_.Find(x, parameters);
  const int m = static_cast<int>(parameters->size());
  const int k_count = basis_->size();
  // The near centres dimension-major: all of them (ascending, so in order)
  // as stored, a subset gathered.
  const double* centres = centres_by_dim_.data();
  thread_local std::vector<double> gathered;
  if (m < k_count) {
    gathered.resize(static_cast<size_t>(dim) * m);
    for (int d = 0; d < dim; ++d) {
      const double* from =
          centres_by_dim_.data() + static_cast<size_t>(d) * k_count;
      double* to = gathered.data() + static_cast<size_t>(d) * m;
      for (int j = 0; j < m; ++j) to[j] = from[(*parameters)[j]];
    }
    centres = gathered.data();
  }
  const double inverse_variance = 1.0 / (basis_->width() * basis_->width());
  const double* u = data_->u.row(s).data();
  if (known_) {
    const KnownResidualRows known = KnownRowsOf(*data_, factors_, s);
    ProjectedGradientRows(x, dim, centres, m, inverse_variance,
                          known.projection, known.rows, jacobian);
    std::copy(known.target, known.target + known.rows, target);
  } else {
    thread_local std::vector<double> direction;
    direction.resize(dim);
    target[0] = NormWeightedDirection(u, dim, action_scale_, direction.data());
    ProjectedGradientRows(x, dim, centres, m, inverse_variance,
                          direction.data(), 1, jacobian);
  }
}

void TruncatedPotentialRows::Rows(int64_t n, double* jacobian,
                                  double* target) const {
  thread_local std::vector<int> parameters;
  thread_local std::vector<double> local;
  const int k_count = basis_->size();
  const int rows = NumRows(n);
  local.resize(static_cast<size_t>(rows) * k_count);
  LocalRows(n, &parameters, local.data(), target);
  SpreadLocalRows(local.data(), parameters, rows, k_count, jacobian);
}

void SpreadLocalRows(const double* local, const std::vector<int>& parameters,
                     int rows, int p, double* dense) {
  const int m = static_cast<int>(parameters.size());
  std::fill(dense, dense + static_cast<size_t>(rows) * p, 0.0);
  for (int i = 0; i < rows; ++i) {
    for (int j = 0; j < m; ++j) {
      dense[static_cast<size_t>(i) * p + parameters[j]] =
          local[static_cast<size_t>(i) * m + j];
    }
  }
}

double TruncatedPotentialRows::NearFraction(int64_t max_samples) const {
  const int64_t s = num_samples();
  if (s == 0) return 0.0;
  const int64_t count = std::min(s, std::max<int64_t>(max_samples, 1));
  std::vector<int> near;
  double total = 0.0;
  for (int64_t i = 0; i < count; ++i) {
    const int64_t n = s * i / count;
    near_.Find(data_->x.row(Sample(n)).data(), &near);
    total += static_cast<double>(near.size());
  }
  return total / (static_cast<double>(count) * basis_->size());
}

}  // namespace nullspace::internal
