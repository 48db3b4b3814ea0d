// A LinearRows problem in changed coordinates w = T v: sample n's rows
// become B_n T (targets unchanged), so that fitting v with a plain ridge
// ‖v‖² fits w with the penalty vᵀv = wᵀ T⁻ᵀT⁻¹ w. Used for the RKHS
// penalty of RBF potentials (solvers/rkhs_penalty.h). Takes ownership of
// the wrapped rows, which may hold pointers to a basis that must outlive
// this object.
#ifndef NULLSPACE_PROBLEMS_WHITENED_ROWS_H_
#define NULLSPACE_PROBLEMS_WHITENED_ROWS_H_

#include <memory>

#include "base/matrix.h"
#include "problems/linear_rows.h"

namespace nullspace {

class WhitenedRows : public LinearRows {
 public:
  // Requires transform.rows() == rows->num_parameters() (CHECKed).
  WhitenedRows(std::unique_ptr<LinearRows> rows, MatrixXd transform);

  int num_parameters() const override {
    return static_cast<int>(transform_.cols());
  }
  int64_t num_samples() const override { return rows_->num_samples(); }
  int max_rows() const override { return rows_->max_rows(); }
  int NumRows(int64_t n) const override { return rows_->NumRows(n); }
  int EquationCount(int64_t n) const override {
    return rows_->EquationCount(n);
  }
  double ResidualOffset(int64_t n) const override {
    return rows_->ResidualOffset(n);
  }
  void Rows(int64_t n, double* jacobian, double* target) const override;

  const MatrixXd& transform() const { return transform_; }

 private:
  std::unique_ptr<LinearRows> rows_;
  MatrixXd transform_;  // T: P × Q
};

}  // namespace nullspace

#endif  // NULLSPACE_PROBLEMS_WHITENED_ROWS_H_
