// A LinearRows problem in changed coordinates w = T v: sample n's rows
// become B_n T (targets unchanged), so that fitting v with a plain ridge
// ‖v‖² fits w with the penalty vᵀv = wᵀ T⁻ᵀT⁻¹ w. Used for the RKHS
// penalty of RBF potentials (solvers/selection/rkhs_penalty.h). Takes ownership
// of the wrapped rows, which may hold pointers to a basis that must outlive
// this object.
#ifndef NULLSPACE_PROBLEMS_ROWS_WHITENED_ROWS_H_
#define NULLSPACE_PROBLEMS_ROWS_WHITENED_ROWS_H_

#include <memory>

#include "problems/rows/forwarding_rows.h"
#include <nullspace/base/matrix.h>

namespace nullspace::internal {

class WhitenedRows : public ForwardingRows {
 public:
  // Requires transform.rows() == rows->num_parameters() (CHECKed).
  WhitenedRows(std::unique_ptr<LinearRows> rows, MatrixXd transform);

  int num_parameters() const override {
    return static_cast<int>(transform_.cols());
  }
  void Rows(int64_t n, double* jacobian, double* target) const override;

  const MatrixXd& transform() const { return transform_; }

 private:
  MatrixXd transform_;  // T: P × Q
};

}  // namespace nullspace::internal

#endif  // NULLSPACE_PROBLEMS_ROWS_WHITENED_ROWS_H_
