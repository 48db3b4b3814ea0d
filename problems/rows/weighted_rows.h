// A LinearRows problem with one non-negative weight per sample: rows and
// targets of sample n scaled by √ω_n, so that its squared residual counts
// ω_n times. Used to carry the weights of an iteratively reweighted robust
// fit into the normal-equations path (e.g. a robust hyper-parameter
// search). The wrapped rows must outlive this object.
#ifndef NULLSPACE_PROBLEMS_ROWS_WEIGHTED_ROWS_H_
#define NULLSPACE_PROBLEMS_ROWS_WEIGHTED_ROWS_H_

#include <glog/logging.h>

#include <cmath>
#include <memory>
#include <vector>

#include "problems/rows/forwarding_rows.h"

namespace nullspace::internal {

class WeightedRows : public ForwardingRows {
 public:
  // Requires weights.size() == rows->num_samples(), weights >= 0
  // (CHECKed). Takes ownership of `rows`.
  WeightedRows(std::unique_ptr<LinearRows> rows, std::vector<double> weights)
      : ForwardingRows(std::move(rows)), roots_(std::move(weights)) {
    CHECK_EQ(static_cast<int64_t>(roots_.size()), wrapped().num_samples());
    for (double& w : roots_) {
      CHECK_GE(w, 0.0);
      w = std::sqrt(w);
    }
  }

  double ResidualOffset(int64_t n) const override {
    return roots_[n] * roots_[n] * wrapped().ResidualOffset(n);
  }
  void Rows(int64_t n, double* jacobian, double* target) const override {
    wrapped().Rows(n, jacobian, target);
    const int m = wrapped().NumRows(n);
    const int p = wrapped().num_parameters();
    const double s = roots_[n];
    for (int i = 0; i < m * p; ++i) jacobian[i] *= s;
    for (int i = 0; i < m; ++i) target[i] *= s;
  }

 private:
  std::vector<double> roots_;  // √ω_n
};

}  // namespace nullspace::internal

#endif  // NULLSPACE_PROBLEMS_ROWS_WEIGHTED_ROWS_H_
