// A locally weighted linear policy (the CCL library's `lwpi`): K local
// linear models blended by Gaussian receptive fields,
//   a(x) = Σ_k w_k(x) a_k(x) / Σ_k w_k(x),
//   a_k(x) = W_kᵀ [x − c_k; 1],   w_k(x) = exp(−‖x − c_k‖² / (2σ²)),
// with W_k a (D+1)×D matrix. Writing the local model about its centre is
// the same function class as CCL's W_k[x; 1] and keeps the fits well
// conditioned far from the origin. The blend is computed relative to the
// nearest centre, so it never underflows: far from every centre the
// prediction is the nearest local model.
//
// Invariants: centres is K×D with K >= 1; weights has K·(D+1) rows and D
// columns (model k is rows [k(D+1), (k+1)(D+1))); width > 0.
// `Evaluate` does not allocate.
#ifndef NULLSPACE_MODELS_LOCAL_LINEAR_POLICY_H_
#define NULLSPACE_MODELS_LOCAL_LINEAR_POLICY_H_

#include <nlohmann/json.hpp>
#include <string>

#include <nullspace/base/matrix.h>
#include <nullspace/models/policy_model.h>

namespace nullspace {

class LocalLinearPolicy : public PolicyModel {
 public:
  // Throws std::invalid_argument when the invariants above do not hold.
  LocalLinearPolicy(RowMatrix centres, double width, RowMatrix weights);

  using PolicyModel::Evaluate;  // the checked Eigen overloads
  int dim() const override { return static_cast<int>(centres_.cols()); }
  int size() const { return static_cast<int>(centres_.rows()); }
  void Evaluate(const double* x, double* a) const override;

  std::string type() const override { return "local_linear_policy"; }
  // Parameters as JSON (including "type"); models/model_file.h
  // PolicyModelToJson calls this.
  nlohmann::json ToJson() const;
  static LocalLinearPolicy FromJson(const nlohmann::json& json,
                                    const std::string& path);

  // Receptive-field activations w_k(x) / max_j w_j(x) (the largest is 1), K
  // values.
  void Activations(const double* x, double* activations) const;

  const RowMatrix& centres() const { return centres_; }
  double width() const { return width_; }
  const RowMatrix& weights() const { return weights_; }

 private:
  RowMatrix centres_;
  double width_;
  RowMatrix weights_;
};

}  // namespace nullspace

#endif  // NULLSPACE_MODELS_LOCAL_LINEAR_POLICY_H_
