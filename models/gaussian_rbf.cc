#include "models/gaussian_rbf.h"

#include <cmath>

#include "base/argument_check.h"

namespace nullspace {

using internal::RequireArgument;

GaussianRbf::GaussianRbf(RowMatrix centres, double width)
    : centres_(std::move(centres)),
      width_(width),
      inverse_variance_(1.0 / (width * width)) {
  RequireArgument(centres_.rows() >= 1 && centres_.cols() >= 1,
                  "GaussianRbf: at least one centre of dimension >= 1 needed");
  RequireArgument(centres_.allFinite(), "GaussianRbf: centres must be finite");
  RequireArgument(width > 0.0 && std::isfinite(inverse_variance_),
                  "GaussianRbf: width must be > 0 with 1/width² finite");
}

void GaussianRbf::Values(const double* x, double* values) const {
  const int d_count = dim();
  for (int k = 0; k < size(); ++k) {
    const double* c = centres_.row(k).data();
    const double squared = SquaredDistance(x, c, d_count);
    values[k] = std::exp(-0.5 * inverse_variance_ * squared);
  }
}

void GaussianRbf::ValuesAndGradients(const double* x, double* values,
                                     double* gradients) const {
  const int d_count = dim();
  for (int k = 0; k < size(); ++k) {
    const double* c = centres_.row(k).data();
    const double squared = SquaredDistance(x, c, d_count);
    const double value = std::exp(-0.5 * inverse_variance_ * squared);
    values[k] = value;
    double* g = gradients + static_cast<ptrdiff_t>(k) * d_count;
    for (int d = 0; d < d_count; ++d) {
      g[d] = -value * (x[d] - c[d]) * inverse_variance_;
    }
  }
}

}  // namespace nullspace
