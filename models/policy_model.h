// The interface every learnt model offers: the unconstrained policy a(x) and,
// for conservative models, the potential φ(x) with a = ∇φ.
//
// `Evaluate` and `Potential` must not allocate: they run inside controllers.
// Thread safety: a model is immutable after construction; every const member
// (Evaluate, Potential, dim, …) may be called from many threads at once on
// the same object without locking. Models are serialised to and from the
// "model" object of a model file by free functions of models/model_file.h
// (PolicyModelToJson, PolicyModelFromJson), not by the model itself.
#ifndef NULLSPACE_MODELS_POLICY_MODEL_H_
#define NULLSPACE_MODELS_POLICY_MODEL_H_

#include <Eigen/Core>
#include <string>

#include <nullspace/base/matrix.h>

namespace nullspace {

class PolicyModel {
 public:
  virtual ~PolicyModel() = default;

  virtual int dim() const = 0;
  // a[0…D) = a(x). Unchecked: x and a must each hold dim() doubles (the
  // controller's fast path; never allocates).
  virtual void Evaluate(const double* x, double* a) const = 0;
  // Checked: throws std::invalid_argument unless x.size() == a.size() ==
  // dim(). Does not allocate.
  void Evaluate(const Eigen::Ref<const Eigen::VectorXd>& x,
                Eigen::Ref<Eigen::VectorXd> a) const;
  // Checked as above; returns a(x) (allocates the result).
  Eigen::VectorXd Evaluate(const Eigen::Ref<const Eigen::VectorXd>& x) const;
  // Row n of the result is a(row n of `x`): the prediction over a data
  // set's states. Throws std::invalid_argument unless x has dim() columns.
  RowMatrix EvaluateRows(const ConstRowMatrixRef& x) const;
  // True when the model is a potential, a = ∇φ.
  virtual bool has_potential() const { return false; }
  // φ(x); only for models with has_potential().
  virtual double Potential(const double* /*x*/) const { return 0.0; }

  // The "type" stored in model files, e.g. "rbf_potential".
  virtual std::string type() const = 0;
};

}  // namespace nullspace

#endif  // NULLSPACE_MODELS_POLICY_MODEL_H_
