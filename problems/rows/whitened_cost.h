// A Ceres cost function in changed coordinates of its first parameter block:
// w = T v. Wraps a cost r(w, p₁, …) as r(T v, p₁, …) with ∂r/∂v = ∂r/∂w · T,
// so that a problem built from costs over the RBF weights w can be solved
// over whitened coordinates v (solvers/selection/rkhs_penalty.h) without
// rewriting them. The other parameter blocks pass through. Takes ownership of
// `cost`; `transform` (rows = size of the cost's first block) must outlive
// this.
#ifndef NULLSPACE_PROBLEMS_ROWS_WHITENED_COST_H_
#define NULLSPACE_PROBLEMS_ROWS_WHITENED_COST_H_

#include <ceres/cost_function.h>

#include <memory>

#include <nullspace/base/matrix.h>

namespace nullspace::internal {

class WhitenedCost : public ceres::CostFunction {
 public:
  WhitenedCost(ceres::CostFunction* cost, const MatrixXd* transform);

  bool Evaluate(double const* const* parameters, double* residuals,
                double** jacobians) const override;

 private:
  std::unique_ptr<ceres::CostFunction> cost_;
  const MatrixXd* transform_;  // T: P × Q
};

}  // namespace nullspace::internal

#endif  // NULLSPACE_PROBLEMS_ROWS_WHITENED_COST_H_
