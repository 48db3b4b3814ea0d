#include "problems/rows/component_residual.h"

#include <glog/logging.h>

#include <cmath>

namespace nullspace::internal {

double ComponentResidual(const double* u, const double* v, int dim,
                         double epsilon_squared, double* gradient) {
  double uv = 0.0, vv = 0.0;
  for (int d = 0; d < dim; ++d) {
    uv += u[d] * v[d];
    vv += v[d] * v[d];
  }
  const double s = std::sqrt(vv + epsilon_squared);
  const double r = (uv - vv) / s;
  if (gradient != nullptr) {
    for (int d = 0; d < dim; ++d) {
      gradient[d] = (u[d] - 2.0 * v[d]) / s - r * v[d] / (s * s);
    }
  }
  return r;
}

ComponentCost::ComponentCost(const RowMatrix& features,
                             const ConstRowMatrixRef& commands, int64_t begin,
                             int64_t end, double epsilon)
    : features_(features),
      commands_(commands),
      begin_(begin),
      end_(end),
      epsilon_squared_(epsilon * epsilon) {
  CHECK(0 <= begin && begin < end && end <= features.rows());
  CHECK_EQ(features.rows(), commands.rows());
  set_num_residuals(static_cast<int>(end - begin));
  mutable_parameter_block_sizes()->push_back(
      static_cast<int>(features.cols() * commands.cols()));
}

bool ComponentCost::Evaluate(double const* const* parameters, double* residuals,
                             double** jacobians) const {
  const int k = static_cast<int>(features_.cols());
  const int dim = static_cast<int>(commands_.cols());
  const Eigen::Map<const RowMatrix> w(parameters[0], k, dim);
  double* jacobian = jacobians != nullptr ? jacobians[0] : nullptr;
  Eigen::VectorXd v(dim), gradient(dim);
  for (int64_t n = begin_; n < end_; ++n) {
    const int i = static_cast<int>(n - begin_);
    v.noalias() = w.transpose() * features_.row(n).transpose();
    residuals[i] = ComponentResidual(
        commands_.row(n).data(), v.data(), dim, epsilon_squared_,
        jacobian != nullptr ? gradient.data() : nullptr);
    if (jacobian != nullptr) {
      double* row = jacobian + static_cast<int64_t>(i) * k * dim;
      const double* b = features_.row(n).data();
      for (int j = 0; j < k; ++j) {
        for (int d = 0; d < dim; ++d) row[j * dim + d] = b[j] * gradient[d];
      }
    }
  }
  return true;
}

}  // namespace nullspace::internal
