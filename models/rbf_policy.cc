#include "models/rbf_policy.h"

#include <cmath>

#include "base/argument_check.h"
#include "models/json_fields.h"
#include <nullspace/base/error.h>

namespace nullspace {

using internal::JsonField;
using internal::JsonMatrix;
using internal::JsonNumber;
using internal::MatrixToJson;
using internal::RequireArgument;

RbfPolicy::RbfPolicy(GaussianRbf basis, RowMatrix weights, bool normalised)
    : basis_(std::move(basis)),
      weights_(std::move(weights)),
      normalised_(normalised) {
  RequireArgument(
      weights_.rows() == basis_.size() && weights_.cols() == basis_.dim(),
      "RbfPolicy: weights must be K×D (centres × dimension)");
  RequireArgument(weights_.allFinite(), "RbfPolicy: weights must be finite");
}

void RbfPolicy::Features(const double* x, double* features) const {
  basis_.Values(x, features);
  if (!normalised_) return;
  double sum = 0.0;
  for (int k = 0; k < basis_.size(); ++k) sum += features[k];
  // Far from every centre all features underflow; fall back to uniform
  // weights rather than dividing by zero.
  if (!(sum > 1e-300)) {
    for (int k = 0; k < basis_.size(); ++k) features[k] = 1.0 / basis_.size();
    return;
  }
  for (int k = 0; k < basis_.size(); ++k) features[k] /= sum;
}

void RbfPolicy::Evaluate(const double* x, double* a) const {
  const int dim = basis_.dim();
  const double inverse_variance = 1.0 / (basis_.width() * basis_.width());
  for (int d = 0; d < dim; ++d) a[d] = 0.0;
  double sum = 0.0;
  for (int k = 0; k < basis_.size(); ++k) {
    const double* c = basis_.centres().row(k).data();
    const double squared = SquaredDistance(x, c, dim);
    const double psi = std::exp(-0.5 * inverse_variance * squared);
    sum += psi;
    const double* w = weights_.row(k).data();
    for (int d = 0; d < dim; ++d) a[d] += psi * w[d];
  }
  if (normalised_) {
    if (sum > 1e-300) {
      for (int d = 0; d < dim; ++d) a[d] /= sum;
    } else {
      for (int d = 0; d < dim; ++d) a[d] = weights_.col(d).mean();
    }
  }
}

nlohmann::json RbfPolicy::ToJson() const {
  return {{"type", type()},
          {"width", basis_.width()},
          {"normalised", normalised_},
          {"centres", MatrixToJson(basis_.centres())},
          {"weights", MatrixToJson(weights_)}};
}

RbfPolicy RbfPolicy::FromJson(const nlohmann::json& json,
                              const std::string& path) {
  const double width = JsonNumber(json, "width", path);
  if (!(width > 0.0)) ThrowInputError(path, "field 'width' must be > 0");
  const nlohmann::json& normalised = JsonField(json, "normalised", path);
  if (!normalised.is_boolean()) {
    ThrowInputError(path, "field 'normalised' must be true or false");
  }
  RowMatrix centres = JsonMatrix(json, "centres", -1, -1, path);
  RowMatrix weights =
      JsonMatrix(json, "weights", centres.rows(), centres.cols(), path);
  return RbfPolicy(GaussianRbf(std::move(centres), width), std::move(weights),
                   normalised.get<bool>());
}

}  // namespace nullspace
