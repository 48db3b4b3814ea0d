// The interface every learnt model offers: the unconstrained policy a(x) and,
// for conservative models, the potential φ(x) with a = ∇φ.
//
// `Evaluate` and `Potential` must not allocate: they run inside controllers.
// Models are serialised to and from the "model" object of a model file
// (models/model_file.h).
#ifndef NULLSPACE_MODELS_POLICY_MODEL_H_
#define NULLSPACE_MODELS_POLICY_MODEL_H_

#include <memory>
#include <string>

#include <nlohmann/json.hpp>

namespace nullspace {

class PolicyModel {
 public:
  virtual ~PolicyModel() = default;

  virtual int dim() const = 0;
  // a[0…D) = a(x).
  virtual void Evaluate(const double* x, double* a) const = 0;
  // True when the model is a potential, a = ∇φ.
  virtual bool has_potential() const { return false; }
  // φ(x); only for models with has_potential().
  virtual double Potential(const double* /*x*/) const { return 0.0; }

  // The "type" stored in model files, e.g. "rbf_potential".
  virtual std::string type() const = 0;
  // Parameters as JSON (including "type").
  virtual nlohmann::json ToJson() const = 0;
};

// Reads a model's JSON object written by ToJson(). Throws InputError naming
// `path` on any missing, mistyped or inconsistent field.
std::unique_ptr<PolicyModel> PolicyModelFromJson(const nlohmann::json& json,
                                                 const std::string& path);

}  // namespace nullspace

#endif  // NULLSPACE_MODELS_POLICY_MODEL_H_
