#include "problems/rows/potential_rows.h"

#include <glog/logging.h>

#include <algorithm>
#include <cmath>
#include <vector>

#include "datasets/training_checks.h"
#include "problems/rows/projected_gradient_rows.h"
#include <nullspace/base/error.h>

namespace nullspace::internal {

KnownProjectionRows::KnownProjectionRows(const GaussianRbf* basis,
                                         const Dataset* data,
                                         std::vector<int64_t> samples,
                                         const ProjectionFactors* factors)
    : basis_(basis),
      data_(data),
      samples_(std::move(samples)),
      factors_(factors),
      max_rows_(factors ? factors->max_rank : data->dim) {
  CHECK(basis_ != nullptr && data_ != nullptr);
  CHECK(data_->has_u() && data_->has_projection());
  CHECK_EQ(basis_->dim(), data_->dim);
  CHECK(factors_ == nullptr || factors_->num_samples() == data_->size());
  centres_by_dim_ = CentresByDimension(basis_->centres());
}

int64_t KnownProjectionRows::num_samples() const {
  return samples_.empty() ? data_->size()
                          : static_cast<int64_t>(samples_.size());
}

void KnownProjectionRows::Rows(int64_t n, double* jacobian,
                               double* target) const {
  const int64_t s = Sample(n);
  const int dim = data_->dim;
  const double width = basis_->width();
  // B(i, k) = Σ_d N(i, d) ∂ψ_k/∂x_d, or M_n in place of N_n.
  const KnownResidualRows known = KnownRowsOf(*data_, factors_, s);
  ProjectedGradientRows(data_->x.row(s).data(), dim, centres_by_dim_.data(),
                        basis_->size(), 1.0 / (width * width), known.projection,
                        known.rows, jacobian);
  std::copy(known.target, known.target + known.rows, target);
}

UnknownProjectionRows::UnknownProjectionRows(const GaussianRbf* basis,
                                             const Dataset* data,
                                             std::vector<int64_t> samples,
                                             double action_scale)
    : basis_(basis),
      data_(data),
      samples_(std::move(samples)),
      action_scale_(action_scale) {
  CHECK(basis_ != nullptr && data_ != nullptr);
  CHECK(data_->has_u());
  CHECK_EQ(basis_->dim(), data_->dim);
  if (!(action_scale_ > 0.0)) action_scale_ = ActionScale(data_->u);
  CHECK_GT(action_scale_, 0.0) << "no sample with u != 0";
  centres_by_dim_ = CentresByDimension(basis_->centres());
}

void UnknownProjectionRows::Rows(int64_t n, double* jacobian,
                                 double* target) const {
  const int64_t s = samples_[n];
  const int dim = data_->dim;
  const double* u = data_->u.row(s).data();
  thread_local std::vector<double> direction;
  direction.resize(dim);
  const double weighted_norm =
      NormWeightedDirection(u, dim, action_scale_, direction.data());
  const double width = basis_->width();
  // b(k) = c ûᵀ∇ψ_k.
  ProjectedGradientRows(data_->x.row(s).data(), dim, centres_by_dim_.data(),
                        basis_->size(), 1.0 / (width * width), direction.data(),
                        1, jacobian);
  target[0] = weighted_norm;
}

std::unique_ptr<LinearRows> MakePotentialRows(
    const GaussianRbf* basis, const Dataset* data, bool known,
    std::vector<int64_t> samples, double action_scale,
    const ProjectionFactors* factors) {
  if (known) {
    return std::make_unique<KnownProjectionRows>(basis, data,
                                                 std::move(samples), factors);
  }
  return std::make_unique<UnknownProjectionRows>(
      basis, data, std::move(samples), action_scale);
}

std::vector<int64_t> SamplesWithAction(const Dataset& data, int64_t* left_out) {
  CHECK(data.has_u());
  const VectorXd norms = ActionNorms(data.u);
  const double largest = norms.size() > 0 ? norms.maxCoeff() : 0.0;
  if (!(largest > 0.0)) {
    ThrowInputError(data.path,
                    "every action u is zero: the data carry no information "
                    "about the policy");
  }
  std::vector<int64_t> kept;
  kept.reserve(norms.size());
  for (int64_t n = 0; n < norms.size(); ++n) {
    if (!IsZeroAction(norms(n), largest)) kept.push_back(n);
  }
  if (left_out != nullptr) {
    *left_out =
        static_cast<int64_t>(norms.size()) - static_cast<int64_t>(kept.size());
  }
  return kept;
}

}  // namespace nullspace::internal
