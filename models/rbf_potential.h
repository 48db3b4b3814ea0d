// A Gaussian RBF potential φ(x) = Σ_k w_k ψ_k(x) (models/gaussian_rbf.h) and
// its policy a(x) = ∇φ(x) (the policy climbs the potential).
//
// Linear in the weights w: ∇φ(x) = G(x)ᵀ w with G(x) the K×D matrix of basis
// gradients, which is what the projected-gradient residuals use.
#ifndef NULLSPACE_MODELS_RBF_POTENTIAL_H_
#define NULLSPACE_MODELS_RBF_POTENTIAL_H_

#include <nlohmann/json.hpp>
#include <string>

#include <nullspace/models/gaussian_rbf.h>
#include <nullspace/models/policy_model.h>

namespace nullspace {

class RbfPotential : public PolicyModel {
 public:
  // Requires finite weights, weights.size() == basis.size()
  // (std::invalid_argument otherwise).
  RbfPotential(GaussianRbf basis, VectorXd weights);

  using PolicyModel::Evaluate;  // the checked Eigen overloads
  int dim() const override { return basis_.dim(); }
  void Evaluate(const double* x, double* a) const override;  // a = ∇φ
  bool has_potential() const override { return true; }
  double Potential(const double* x) const override;
  // D×D Hessian of φ at x, row-major into `hessian`.
  void Hessian(const double* x, double* hessian) const;

  std::string type() const override { return "rbf_potential"; }
  // Parameters as JSON (including "type"); models/model_file.h
  // PolicyModelToJson calls this.
  nlohmann::json ToJson() const;
  static RbfPotential FromJson(const nlohmann::json& json,
                               const std::string& path);

  const GaussianRbf& basis() const { return basis_; }
  const VectorXd& weights() const { return weights_; }

 private:
  GaussianRbf basis_;
  VectorXd weights_;
};

}  // namespace nullspace

#endif  // NULLSPACE_MODELS_RBF_POTENTIAL_H_
