#include "models/local_linear_policy.h"

#include <cmath>
#include <limits>

#include "base/argument_check.h"
#include "models/json_fields.h"
#include <nullspace/base/error.h>
#include <nullspace/models/gaussian_rbf.h>

namespace nullspace {

using internal::JsonMatrix;
using internal::JsonNumber;
using internal::MatrixToJson;
using internal::RequireArgument;

LocalLinearPolicy::LocalLinearPolicy(RowMatrix centres, double width,
                                     RowMatrix weights)
    : centres_(std::move(centres)),
      width_(width),
      weights_(std::move(weights)) {
  RequireArgument(centres_.rows() >= 1 && centres_.cols() >= 1,
                  "LocalLinearPolicy: at least one centre of dimension >= 1 "
                  "needed");
  RequireArgument(centres_.allFinite(),
                  "LocalLinearPolicy: centres must be finite");
  RequireArgument(width_ > 0.0 && std::isfinite(1.0 / (width_ * width_)),
                  "LocalLinearPolicy: width must be > 0 with 1/width² finite");
  RequireArgument(weights_.rows() == centres_.rows() * (centres_.cols() + 1) &&
                      weights_.cols() == centres_.cols(),
                  "LocalLinearPolicy: weights must be K(D+1)×D");
  RequireArgument(weights_.allFinite(),
                  "LocalLinearPolicy: weights must be finite");
}

void LocalLinearPolicy::Activations(const double* x,
                                    double* activations) const {
  const int dim = this->dim();
  double nearest = std::numeric_limits<double>::infinity();
  for (int k = 0; k < size(); ++k) {
    const double* c = centres_.row(k).data();
    const double squared = SquaredDistance(x, c, dim);
    activations[k] = squared;
    if (squared < nearest) nearest = squared;
  }
  const double scale = -0.5 / (width_ * width_);
  for (int k = 0; k < size(); ++k) {
    activations[k] = std::isfinite(activations[k])
                         ? std::exp(scale * (activations[k] - nearest))
                         : 0.0;
  }
}

void LocalLinearPolicy::Evaluate(const double* x, double* a) const {
  const int dim = this->dim();
  for (int d = 0; d < dim; ++d) a[d] = 0.0;
  // Two passes (nearest distance, then the blend) so nothing is allocated.
  double nearest = std::numeric_limits<double>::infinity();
  for (int k = 0; k < size(); ++k) {
    const double* c = centres_.row(k).data();
    const double squared = SquaredDistance(x, c, dim);
    if (squared < nearest) nearest = squared;
  }
  const double scale = -0.5 / (width_ * width_);
  double sum = 0.0;
  for (int k = 0; k < size(); ++k) {
    const double* c = centres_.row(k).data();
    const double squared = SquaredDistance(x, c, dim);
    if (!(squared < std::numeric_limits<double>::infinity())) continue;
    const double w = std::exp(scale * (squared - nearest));
    if (w == 0.0) continue;
    sum += w;
    const int first = k * (dim + 1);
    for (int e = 0; e < dim; ++e) {
      double local = weights_(first + dim, e);  // the constant term
      for (int d = 0; d < dim; ++d)
        local += (x[d] - c[d]) * weights_(first + d, e);
      a[e] += w * local;
    }
  }
  if (!(sum > 0.0)) {
    // Every squared distance overflowed: fall back to the first model's
    // constant term rather than dividing by zero.
    for (int d = 0; d < dim; ++d) a[d] = weights_(dim, d);
    return;
  }
  for (int d = 0; d < dim; ++d) a[d] /= sum;  // sum >= 1 (nearest has w = 1)
}

nlohmann::json LocalLinearPolicy::ToJson() const {
  return {{"type", type()},
          {"width", width_},
          {"centres", MatrixToJson(centres_)},
          {"weights", MatrixToJson(weights_)}};
}

LocalLinearPolicy LocalLinearPolicy::FromJson(const nlohmann::json& json,
                                              const std::string& path) {
  const double width = JsonNumber(json, "width", path);
  if (!(width > 0.0) || !std::isfinite(1.0 / (width * width))) {
    ThrowInputError(path, "field 'width' must be > 0");
  }
  RowMatrix centres = JsonMatrix(json, "centres", -1, -1, path);
  if (centres.rows() < 1 || centres.cols() < 1) {
    ThrowInputError(path, "field 'centres' must have at least one row");
  }
  RowMatrix weights =
      JsonMatrix(json, "weights", centres.rows() * (centres.cols() + 1),
                 centres.cols(), path);
  return LocalLinearPolicy(std::move(centres), width, std::move(weights));
}

}  // namespace nullspace
