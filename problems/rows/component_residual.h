// The residual of null-space component learning (Towell, Howard and
// Vijayakumar 2010; CCL's `ccl_learnv_ncl`). A raw command is
// u = u_task + v with v = N a orthogonal to the task part, so the model
// v̂(x) = Wᵀb(x) (models/rbf_policy.h, K×D weights W) is fitted by
//   min Σ_n ‖P_v̂ u_n − v̂_n‖²,   P_v = v vᵀ/‖v‖².
// Since P_v u − v = v (uᵀv/‖v‖² − 1), the vector residual has the norm of
// the scalar one used here:
//   r_n = (u_nᵀv̂_n − v̂_nᵀv̂_n) / s_n,   s_n = √(‖v̂_n‖² + ε²),
// one scalar per sample instead of D (same objective, D× smaller
// Jacobian). ε (tiny, set from the data's scale) keeps r and its Jacobian
// finite at v̂ = 0 and leaves the objective unchanged elsewhere to ~ε².
// Analytic Jacobian:
//   ∂r/∂v = (u − 2v)/s − r v/s²,   ∂r/∂W_kd = b_k(x_n) (∂r/∂v)_d.
//
// One cost covers a batch of samples (rows [begin, end) of the features and
// commands), so that Ceres sees few large blocks; with a robust loss use
// batches of one sample (the loss acts per residual block).
#ifndef NULLSPACE_PROBLEMS_ROWS_COMPONENT_RESIDUAL_H_
#define NULLSPACE_PROBLEMS_ROWS_COMPONENT_RESIDUAL_H_

#include <ceres/cost_function.h>

#include <cstdint>

#include <nullspace/base/matrix.h>

namespace nullspace::internal {

class ComponentCost : public ceres::CostFunction {
 public:
  // `features` S×K and `commands` S×D must outlive the cost. Requires
  // 0 <= begin < end <= S (CHECKed).
  ComponentCost(const RowMatrix& features, const ConstRowMatrixRef& commands,
                int64_t begin, int64_t end, double epsilon);

  bool Evaluate(double const* const* parameters, double* residuals,
                double** jacobians) const override;

 private:
  const RowMatrix& features_;
  const ConstRowMatrixRef commands_;  // views the caller's
  int64_t begin_, end_;
  double epsilon_squared_;
};

// The per-sample residual r and ∂r/∂v for one sample (`gradient` may be
// null); shared by the cost and the held-out scores.
double ComponentResidual(const double* u, const double* v, int dim,
                         double epsilon_squared, double* gradient);

}  // namespace nullspace::internal

#endif  // NULLSPACE_PROBLEMS_ROWS_COMPONENT_RESIDUAL_H_
