// The residual of constraint learning (Lin, Howard and Vijayakumar 2015;
// CCL's `ccl_learna_*`): null-space motions u_n = N(x_n) a(x_n) are
// annihilated by the constraint rows, A(x_n) u_n = 0, so the k orthonormal
// rows are fitted by min Σ_n ‖A(x_n) u_n‖².
//
// Parameterisation (models/constraint_model.h): M(x) = Λ(x) C(x) with
// Λ(x) = Σ_j b_j(x) W_j (k×m), C = I (m = D) or the task Jacobian J(x),
// and A the orthonormalised rows of M. Then ‖A u‖² = ‖P_M u‖² with
// P_M = Mᵀ(MMᵀ)⁻¹M the projector onto M's row space, so the residual of
// sample n is the D-vector
//   r_n = P_M u_n = Mᵀ y,   y = G M u,  G = (MMᵀ)⁻¹,
// free of the rows' scale and rotation (no unit-norm or orthogonality
// constraint for the solver to keep). For one row (k = 1) the residual is
// the scalar r_n = m_nᵀu_n/‖m_n‖ (m_n = M's row, |r_n| = ‖P_M u_n‖: the
// same objective, a D× smaller Jacobian; ∂r/∂m = (u − r m/‖m‖)/‖m‖). Analytic
// Jacobian, from dP = (I − P) dMᵀ G M + Mᵀ G dM (I − P) and dM/dW_j,il = b_j
// e_i C_l (C_l the l-th row of C):
//   ∂r/∂W_j,il = b_j ( y_i (I − P) C_lᵀ + (C_l·z) Mᵀ G e_i ),  z = (I − P)u.
// A rank-deficient M (rows not determined) makes Evaluate return false,
// which Ceres treats as a rejected step.
#ifndef NULLSPACE_PROBLEMS_ROWS_CONSTRAINT_RESIDUAL_H_
#define NULLSPACE_PROBLEMS_ROWS_CONSTRAINT_RESIDUAL_H_

#include <ceres/cost_function.h>

#include <cstdint>

#include <nullspace/base/matrix.h>

namespace nullspace::internal {

// The samples a constraint cost reads (all S×…, outliving the cost).
struct ConstraintSamples {
  const RowMatrix* features = nullptr;  // S×K, b_j(x_n)
  const RowMatrix* motions = nullptr;   // S×D, u_n
  // S×(m·D) task Jacobians (row-major m×D per sample), or null for C = I.
  const RowMatrix* task_jacobian = nullptr;
  int rows = 1;       // k
  int task_rows = 0;  // m (D when task_jacobian is null)
};

class ConstraintCost : public ceres::CostFunction {
 public:
  // Samples [begin, end); requires 0 <= begin < end <= S (CHECKed).
  ConstraintCost(const ConstraintSamples& samples, int64_t begin, int64_t end);

  bool Evaluate(double const* const* parameters, double* residuals,
                double** jacobians) const override;

 private:
  ConstraintSamples samples_;
  int64_t begin_, end_;
};

// The prior of the state-dependent forms: r = s·(w − w₀) over the weights,
// Jacobian s·I. It pulls Λ(x) towards the state-independent solution w₀
// where the data say little (and fixes the scale M's row space ignores).
class ConstraintPriorCost : public ceres::CostFunction {
 public:
  ConstraintPriorCost(Eigen::VectorXd prior, double scale);
  bool Evaluate(double const* const* parameters, double* residuals,
                double** jacobians) const override;

 private:
  Eigen::VectorXd prior_;
  double scale_;
};

// Residuals per sample: 1 for k = 1, D otherwise.
int ConstraintResidualSize(const ConstraintSamples& samples);

// r = P_M u (k > 1) or mᵀu/‖m‖ (k = 1) for sample n with weights w
// (K×(k·m), row-major); false when M is rank deficient. `residual` has
// ConstraintResidualSize entries; `jacobian` (that many × K·k·m, row-major)
// may be null.
bool ConstraintResidual(const ConstraintSamples& samples, int64_t n,
                        const double* w, double* residual, double* jacobian);

}  // namespace nullspace::internal

#endif  // NULLSPACE_PROBLEMS_ROWS_CONSTRAINT_RESIDUAL_H_
