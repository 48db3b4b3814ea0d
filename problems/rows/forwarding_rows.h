// The base of LinearRows that change one aspect of another problem (sample
// weights, coordinates) and pass everything else through unchanged. Every
// LinearRows method is forwarded here, so a method added to LinearRows
// reaches the wrapped problem by default instead of silently taking the
// base's default in one of the wrappers.
#ifndef NULLSPACE_PROBLEMS_ROWS_FORWARDING_ROWS_H_
#define NULLSPACE_PROBLEMS_ROWS_FORWARDING_ROWS_H_

#include <glog/logging.h>

#include <memory>

#include "problems/rows/linear_rows.h"

namespace nullspace::internal {

class ForwardingRows : public LinearRows {
 public:
  // Takes ownership of `rows` (not null, CHECKed).
  explicit ForwardingRows(std::unique_ptr<LinearRows> rows)
      : rows_(std::move(rows)) {
    CHECK(rows_ != nullptr);
  }

  int num_parameters() const override { return rows_->num_parameters(); }
  int64_t num_samples() const override { return rows_->num_samples(); }
  int max_rows() const override { return rows_->max_rows(); }
  int NumRows(int64_t n) const override { return rows_->NumRows(n); }
  void Rows(int64_t n, double* jacobian, double* target) const override {
    rows_->Rows(n, jacobian, target);
  }
  int EquationCount(int64_t n) const override {
    return rows_->EquationCount(n);
  }
  double ResidualOffset(int64_t n) const override {
    return rows_->ResidualOffset(n);
  }

 protected:
  const LinearRows& wrapped() const { return *rows_; }

 private:
  std::unique_ptr<LinearRows> rows_;
};

}  // namespace nullspace::internal

#endif  // NULLSPACE_PROBLEMS_ROWS_FORWARDING_ROWS_H_
