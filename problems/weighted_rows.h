// A LinearRows problem with one non-negative weight per sample: rows and
// targets of sample n scaled by √ω_n, so that its squared residual counts
// ω_n times. Used to carry the weights of an iteratively reweighted robust
// fit into the normal-equations path (e.g. a robust hyper-parameter
// search). The wrapped rows must outlive this object.
#ifndef NULLSPACE_PROBLEMS_WEIGHTED_ROWS_H_
#define NULLSPACE_PROBLEMS_WEIGHTED_ROWS_H_

#include <glog/logging.h>

#include <cmath>
#include <memory>
#include <vector>

#include "problems/linear_rows.h"

namespace nullspace {

class WeightedRows : public LinearRows {
 public:
  // Requires weights.size() == rows->num_samples(), weights >= 0
  // (CHECKed). Takes ownership of `rows`.
  WeightedRows(std::unique_ptr<LinearRows> rows, std::vector<double> weights)
      : rows_(std::move(rows)), roots_(std::move(weights)) {
    CHECK_EQ(static_cast<int64_t>(roots_.size()), rows_->num_samples());
    for (double& w : roots_) {
      CHECK_GE(w, 0.0);
      w = std::sqrt(w);
    }
  }

  int num_parameters() const override { return rows_->num_parameters(); }
  int64_t num_samples() const override { return rows_->num_samples(); }
  int max_rows() const override { return rows_->max_rows(); }
  int NumRows(int64_t n) const override { return rows_->NumRows(n); }
  int EquationCount(int64_t n) const override {
    return rows_->EquationCount(n);
  }
  double ResidualOffset(int64_t n) const override {
    return roots_[n] * roots_[n] * rows_->ResidualOffset(n);
  }
  void Rows(int64_t n, double* jacobian, double* target) const override {
    rows_->Rows(n, jacobian, target);
    const int m = rows_->NumRows(n);
    const int p = rows_->num_parameters();
    const double s = roots_[n];
    for (int i = 0; i < m * p; ++i) jacobian[i] *= s;
    for (int i = 0; i < m; ++i) target[i] *= s;
  }

 private:
  std::unique_ptr<LinearRows> rows_;
  std::vector<double> roots_;  // √ω_n
};

}  // namespace nullspace

#endif  // NULLSPACE_PROBLEMS_WEIGHTED_ROWS_H_
