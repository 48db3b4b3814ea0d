// A vector-valued Gaussian RBF policy a(x) = Wᵀψ(x) for policies that need
// not be conservative (limit cycles, rotations). W is K×D. With
// `normalised` the features are ψ_k / Σ_j ψ_j (as in the CCL library), which
// extrapolates to the nearest centres' values instead of decaying to zero.
#ifndef NULLSPACE_MODELS_RBF_POLICY_H_
#define NULLSPACE_MODELS_RBF_POLICY_H_

#include <nlohmann/json.hpp>
#include <string>

#include <nullspace/models/gaussian_rbf.h>
#include <nullspace/models/policy_model.h>

namespace nullspace {

class RbfPolicy : public PolicyModel {
 public:
  // Requires finite weights of basis.size() × basis.dim()
  // (std::invalid_argument otherwise).
  RbfPolicy(GaussianRbf basis, RowMatrix weights, bool normalised);

  using PolicyModel::Evaluate;  // the checked Eigen overloads
  int dim() const override { return basis_.dim(); }
  void Evaluate(const double* x, double* a) const override;

  std::string type() const override { return "rbf_policy"; }
  // Parameters as JSON (including "type"); models/model_file.h
  // PolicyModelToJson calls this.
  nlohmann::json ToJson() const;
  static RbfPolicy FromJson(const nlohmann::json& json,
                            const std::string& path);

  // The features at x (normalised when the model is), K values.
  void Features(const double* x, double* features) const;

  const GaussianRbf& basis() const { return basis_; }
  const RowMatrix& weights() const { return weights_; }
  bool normalised() const { return normalised_; }

 private:
  GaussianRbf basis_;
  RowMatrix weights_;
  bool normalised_;
};

}  // namespace nullspace

#endif  // NULLSPACE_MODELS_RBF_POLICY_H_
