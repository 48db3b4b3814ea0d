#include "problems/rows/ridge_cost.h"

#include <glog/logging.h>

namespace nullspace::internal {

RidgeCost::RidgeCost(int size, double scale) : size_(size), scale_(scale) {
  CHECK_GE(size, 1);
  set_num_residuals(size);
  mutable_parameter_block_sizes()->push_back(size);
}

bool RidgeCost::Evaluate(double const* const* parameters, double* residuals,
                         double** jacobians) const {
  for (int i = 0; i < size_; ++i) residuals[i] = scale_ * parameters[0][i];
  if (jacobians != nullptr && jacobians[0] != nullptr) {
    double* j = jacobians[0];
    for (int i = 0; i < size_ * size_; ++i) j[i] = 0.0;
    for (int i = 0; i < size_; ++i) j[i * size_ + i] = scale_;
  }
  return true;
}

}  // namespace nullspace::internal
