// The ridge term as a Ceres residual block: r = s·w over one parameter block
// of size P, Jacobian s·I. With s = √(λR) its squared norm is the λR‖w‖²
// of the linear least-squares objective (problems/rows/linear_rows.h).
#ifndef NULLSPACE_PROBLEMS_ROWS_RIDGE_COST_H_
#define NULLSPACE_PROBLEMS_ROWS_RIDGE_COST_H_

#include <ceres/cost_function.h>

namespace nullspace::internal {

class RidgeCost : public ceres::CostFunction {
 public:
  // Requires size >= 1 (CHECKed).
  RidgeCost(int size, double scale);

  bool Evaluate(double const* const* parameters, double* residuals,
                double** jacobians) const override;

 private:
  int size_;
  double scale_;
};

}  // namespace nullspace::internal

#endif  // NULLSPACE_PROBLEMS_ROWS_RIDGE_COST_H_
