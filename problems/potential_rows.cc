#include "problems/potential_rows.h"

#include <glog/logging.h>

#include <algorithm>
#include <cmath>
#include <vector>

#include "base/error.h"

namespace nullspace {
namespace {

// Basis gradients G (K×D, row k = ∇ψ_k) at x, in thread-local scratch.
const double* BasisGradients(const GaussianRbf& basis, const double* x) {
  thread_local std::vector<double> values;
  thread_local std::vector<double> gradients;
  values.resize(basis.size());
  gradients.resize(static_cast<size_t>(basis.size()) * basis.dim());
  basis.ValuesAndGradients(x, values.data(), gradients.data());
  return gradients.data();
}

}  // namespace

KnownProjectionRows::KnownProjectionRows(const GaussianRbf* basis,
                                         const Dataset* data,
                                         std::vector<int64_t> samples)
    : basis_(basis), data_(data), samples_(std::move(samples)) {
  CHECK(basis_ != nullptr && data_ != nullptr);
  CHECK(data_->has_u() && data_->has_projection());
  CHECK_EQ(basis_->dim(), data_->dim);
}

int64_t KnownProjectionRows::num_samples() const {
  return samples_.empty() ? data_->size()
                          : static_cast<int64_t>(samples_.size());
}

void KnownProjectionRows::Rows(int64_t n, double* jacobian,
                               double* target) const {
  const int64_t s = Sample(n);
  const int dim = data_->dim;
  const int k_count = basis_->size();
  const double* g = BasisGradients(*basis_, data_->x.row(s).data());
  const double* projection = data_->projection.row(s).data();  // row-major
  // B(i, k) = Σ_d N(i, d) G(k, d).
  for (int i = 0; i < dim; ++i) {
    const double* n_row = projection + static_cast<ptrdiff_t>(i) * dim;
    double* b = jacobian + static_cast<ptrdiff_t>(i) * k_count;
    for (int k = 0; k < k_count; ++k) {
      const double* gk = g + static_cast<ptrdiff_t>(k) * dim;
      double sum = 0.0;
      for (int d = 0; d < dim; ++d) sum += n_row[d] * gk[d];
      b[k] = sum;
    }
    target[i] = data_->u(s, i);
  }
}

UnknownProjectionRows::UnknownProjectionRows(const GaussianRbf* basis,
                                             const Dataset* data,
                                             std::vector<int64_t> samples)
    : basis_(basis), data_(data), samples_(std::move(samples)) {
  CHECK(basis_ != nullptr && data_ != nullptr);
  CHECK(data_->has_u());
  CHECK_EQ(basis_->dim(), data_->dim);
}

void UnknownProjectionRows::Rows(int64_t n, double* jacobian,
                                 double* target) const {
  const int64_t s = samples_[n];
  const int dim = data_->dim;
  const int k_count = basis_->size();
  const double* g = BasisGradients(*basis_, data_->x.row(s).data());
  const double* u = data_->u.row(s).data();
  double norm = 0.0;
  for (int d = 0; d < dim; ++d) norm += u[d] * u[d];
  norm = std::sqrt(norm);
  const double inverse = 1.0 / norm;
  for (int k = 0; k < k_count; ++k) {
    const double* gk = g + static_cast<ptrdiff_t>(k) * dim;
    double sum = 0.0;
    for (int d = 0; d < dim; ++d) sum += u[d] * gk[d];
    jacobian[k] = sum * inverse;
  }
  target[0] = norm;
}

std::vector<int64_t> SamplesWithAction(const Dataset& data, int64_t* left_out) {
  CHECK(data.has_u());
  const VectorXd norms = data.u.rowwise().norm();
  const double largest = norms.size() > 0 ? norms.maxCoeff() : 0.0;
  if (!(largest > 0.0)) {
    ThrowInputError(data.path,
                    "every action u is zero: the data carry no information "
                    "about the policy");
  }
  const double threshold = 1e-12 * largest;
  std::vector<int64_t> kept;
  kept.reserve(norms.size());
  for (int64_t n = 0; n < norms.size(); ++n) {
    if (norms(n) > threshold) kept.push_back(n);
  }
  if (left_out != nullptr) {
    *left_out =
        static_cast<int64_t>(norms.size()) - static_cast<int64_t>(kept.size());
  }
  return kept;
}

}  // namespace nullspace
