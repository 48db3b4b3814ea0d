// The features of an RBF policy (models/rbf_policy.h) as the policy fit
// computes them for every sample of every width: RbfPolicy::Features's
// values, with the K squared distances and exponentials vectorised across
// the centres (an exp within 2 ulps of std::exp, whose scalar
// calls were a tenth of a policy solve at N = 10⁵, issue 21). The model's
// own evaluation is unchanged.
//
//   const PolicyFeatures features(centres, width, /*normalised=*/true);
//   features(x, f);  // f: K values
#ifndef NULLSPACE_SOLVERS_METHODS_POLICY_FEATURES_H_
#define NULLSPACE_SOLVERS_METHODS_POLICY_FEATURES_H_

#include <nullspace/base/matrix.h>

namespace nullspace::internal {

class PolicyFeatures {
 public:
  // centres: K × D; width σ > 0.
  PolicyFeatures(const RowMatrix& centres, double width, bool normalised);

  int size() const { return static_cast<int>(centres_.cols()); }
  // features[k] = exp(−‖x − c_k‖²/(2σ²)), divided by their sum when
  // normalised (uniform 1/K when every value underflows).
  void operator()(const double* x, double* features) const;

 private:
  RowMatrix centres_;  // D × K: row d holds coordinate d of every centre
  double scale_;       // −½/σ², as GaussianRbf forms it
  bool normalised_;
};

}  // namespace nullspace::internal

#endif  // NULLSPACE_SOLVERS_METHODS_POLICY_FEATURES_H_
