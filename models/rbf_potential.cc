#include "models/rbf_potential.h"

#include <cmath>

#include "base/argument_check.h"
#include "models/json_fields.h"
#include <nullspace/base/error.h>

namespace nullspace {

using internal::JsonMatrix;
using internal::JsonNumber;
using internal::JsonVector;
using internal::MatrixToJson;
using internal::RequireArgument;
using internal::VectorToJson;

RbfPotential::RbfPotential(GaussianRbf basis, VectorXd weights)
    : basis_(std::move(basis)), weights_(std::move(weights)) {
  RequireArgument(weights_.size() == basis_.size(),
                  "RbfPotential: one weight per centre needed");
  RequireArgument(weights_.allFinite(), "RbfPotential: weights must be finite");
}

double RbfPotential::Potential(const double* x) const {
  const int dim = basis_.dim();
  const double inverse_variance = 1.0 / (basis_.width() * basis_.width());
  double phi = 0.0;
  for (int k = 0; k < basis_.size(); ++k) {
    const double* c = basis_.centres().row(k).data();
    const double squared = SquaredDistance(x, c, dim);
    phi += weights_(k) * std::exp(-0.5 * inverse_variance * squared);
  }
  return phi;
}

void RbfPotential::Evaluate(const double* x, double* a) const {
  const int dim = basis_.dim();
  const double inverse_variance = 1.0 / (basis_.width() * basis_.width());
  for (int d = 0; d < dim; ++d) a[d] = 0.0;
  for (int k = 0; k < basis_.size(); ++k) {
    const double* c = basis_.centres().row(k).data();
    const double squared = SquaredDistance(x, c, dim);
    const double scale = -weights_(k) * inverse_variance *
                         std::exp(-0.5 * inverse_variance * squared);
    for (int d = 0; d < dim; ++d) a[d] += scale * (x[d] - c[d]);
  }
}

void RbfPotential::Hessian(const double* x, double* hessian) const {
  // ∂²ψ/∂x_i∂x_j = ψ ((x_i − c_i)(x_j − c_j)/σ⁴ − δ_ij/σ²).
  const int dim = basis_.dim();
  const double inverse_variance = 1.0 / (basis_.width() * basis_.width());
  for (int i = 0; i < dim * dim; ++i) hessian[i] = 0.0;
  for (int k = 0; k < basis_.size(); ++k) {
    const double* c = basis_.centres().row(k).data();
    const double squared = SquaredDistance(x, c, dim);
    const double scale =
        weights_(k) * std::exp(-0.5 * inverse_variance * squared);
    for (int i = 0; i < dim; ++i) {
      for (int j = 0; j < dim; ++j) {
        hessian[i * dim + j] +=
            scale * ((x[i] - c[i]) * (x[j] - c[j]) * inverse_variance *
                         inverse_variance -
                     (i == j ? inverse_variance : 0.0));
      }
    }
  }
}

nlohmann::json RbfPotential::ToJson() const {
  return {{"type", type()},
          {"width", basis_.width()},
          {"centres", MatrixToJson(basis_.centres())},
          {"weights", VectorToJson(weights_)}};
}

RbfPotential RbfPotential::FromJson(const nlohmann::json& json,
                                    const std::string& path) {
  const double width = JsonNumber(json, "width", path);
  if (!(width > 0.0)) ThrowInputError(path, "field 'width' must be > 0");
  RowMatrix centres = JsonMatrix(json, "centres", -1, -1, path);
  VectorXd weights = JsonVector(json, "weights", centres.rows(), path);
  return RbfPotential(GaussianRbf(std::move(centres), width),
                      std::move(weights));
}

}  // namespace nullspace
