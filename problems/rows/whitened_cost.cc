#include "problems/rows/whitened_cost.h"

#include <glog/logging.h>

#include <vector>

namespace nullspace::internal {

WhitenedCost::WhitenedCost(ceres::CostFunction* cost, const MatrixXd* transform)
    : cost_(cost), transform_(transform) {
  CHECK(cost_ != nullptr && transform_ != nullptr);
  const std::vector<int32_t>& sizes = cost_->parameter_block_sizes();
  CHECK(!sizes.empty());
  CHECK_EQ(sizes[0], transform_->rows());
  *mutable_parameter_block_sizes() = sizes;
  (*mutable_parameter_block_sizes())[0] =
      static_cast<int32_t>(transform_->cols());
  set_num_residuals(cost_->num_residuals());
}

bool WhitenedCost::Evaluate(double const* const* parameters, double* residuals,
                            double** jacobians) const {
  const int p = static_cast<int>(transform_->rows());
  const int q = static_cast<int>(transform_->cols());
  const int m = num_residuals();
  const VectorXd w = *transform_ * Eigen::Map<const VectorXd>(parameters[0], q);
  const size_t blocks = parameter_block_sizes().size();
  std::vector<const double*> inner(parameters, parameters + blocks);
  inner[0] = w.data();
  std::vector<double*> inner_jacobians;
  RowMatrix jacobian_w;
  if (jacobians != nullptr) {
    inner_jacobians.assign(jacobians, jacobians + blocks);
    if (jacobians[0] != nullptr) {
      jacobian_w.resize(m, p);
      inner_jacobians[0] = jacobian_w.data();
    }
  }
  if (!cost_->Evaluate(
          inner.data(), residuals,
          jacobians != nullptr ? inner_jacobians.data() : nullptr)) {
    return false;
  }
  if (jacobians != nullptr && jacobians[0] != nullptr) {
    Eigen::Map<RowMatrix>(jacobians[0], m, q).noalias() =
        jacobian_w * *transform_;
  }
  return true;
}

}  // namespace nullspace::internal
