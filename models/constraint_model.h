// A learnt constraint (method: constraint): k unit, mutually orthogonal
// constraint rows A(x) (k×D) and the null-space projection they leave,
// N(x) = I − A(x)ᵀA(x).
//
// The rows are the orthonormalised rows of M(x) = Λ(x) C(x), where
//   Λ(x) = Σ_j b_j(x) W_j       (k×m; W_j the j-th block of `weights`),
//   b_j(x)                       normalised Gaussian RBF features ψ_j/Σψ
//                                (one constant feature b = 1 without a basis),
//   C(x) = I (m = D)             forms `constant` and `state`,
//   C(x) = J(x) (m task rows)    form `task`: a selection of task rows.
// Orthonormalisation: A = L⁻¹M with LLᵀ = MMᵀ (Cholesky), so the rows span
// M's row space and AAᵀ = I. Invariant: weights is K×(k·m) (K = basis size,
// or 1 without a basis), row j holding W_j row-major.
#ifndef NULLSPACE_MODELS_CONSTRAINT_MODEL_H_
#define NULLSPACE_MODELS_CONSTRAINT_MODEL_H_

#include <nlohmann/json.hpp>
#include <optional>
#include <string>

#include <nullspace/base/matrix.h>
#include <nullspace/models/gaussian_rbf.h>

namespace nullspace {

class ConstraintModel {
 public:
  // `form`: "constant", "state" or "task". `basis` empty: one constant
  // feature. Requires weights.rows() == K and weights.cols() == rows·m with
  // m = dim for constant/state (CHECKed).
  ConstraintModel(std::string form, int dim, int rows, int task_rows,
                  std::optional<GaussianRbf> basis, RowMatrix weights);

  int dim() const { return dim_; }
  int rows() const { return rows_; }
  int task_rows() const { return task_rows_; }  // m
  const std::string& form() const { return form_; }
  bool needs_task_jacobian() const { return form_ == "task"; }
  const std::optional<GaussianRbf>& basis() const { return basis_; }
  const RowMatrix& weights() const { return weights_; }
  int num_features() const { return basis_ ? basis_->size() : 1; }

  // The features b(x), num_features() values (normalised).
  void Features(const double* x, double* features) const;
  // M(x) = Λ(x) C(x), k×D; `task_jacobian` (m×D, row-major) for form task,
  // else ignored.
  RowMatrix RowSpace(const double* x, const double* task_jacobian) const;
  // A(x), k×D with orthonormal rows. Returns false when M(x) is rank
  // deficient (rows not determined at x).
  bool Rows(const double* x, const double* task_jacobian, RowMatrix* a) const;
  // N(x) = I − AᵀA, D×D. Same return as Rows.
  bool Projection(const double* x, const double* task_jacobian,
                  RowMatrix* projection) const;

  nlohmann::json ToJson() const;  // {"type": "rbf_constraint", …}
  static ConstraintModel FromJson(const nlohmann::json& json,
                                  const std::string& path);

 private:
  std::string form_;
  int dim_, rows_, task_rows_;
  std::optional<GaussianRbf> basis_;
  RowMatrix weights_;
};

// Orthonormal rows spanning the rows of M (k×D): L⁻¹M with LLᵀ = MMᵀ.
// Returns false when MMᵀ is not positive definite.
bool OrthonormalRows(const RowMatrix& m, RowMatrix* a);

}  // namespace nullspace

#endif  // NULLSPACE_MODELS_CONSTRAINT_MODEL_H_
