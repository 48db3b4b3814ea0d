// The model file's `hyperparameters` of RBF fits, written in one place so
// that the paths' model files agree: a potential fit's (potential in memory
// and streamed, integrate: the search's choice, where the centres came from,
// the penalty, the loss and the seed) and the settings every policy-like fit
// (policy, component) records.
#ifndef NULLSPACE_SOLVERS_METHODS_RBF_HYPERPARAMETERS_H_
#define NULLSPACE_SOLVERS_METHODS_RBF_HYPERPARAMETERS_H_

#include <nlohmann/json.hpp>

#include "solvers/selection/hyperparameter_search.h"
#include "solvers/selection/rbf_centres.h"
#include <nullspace/problems/problem_file.h>

namespace nullspace::internal {

// `centres_auto`: the count was chosen, not given; `rkhs`: the RKHS
// penalty (solvers/selection/rkhs_penalty.h) rather than the plain ridge.
nlohmann::json RbfHyperparameters(const ProblemSpec& spec,
                                  const HyperparameterChoice& choice,
                                  const RbfCentres& centres, bool centres_auto,
                                  bool rkhs);

// The RBF settings a policy or component fit chose or was given (the fits'
// result structs derive from it).
struct RbfSettings {
  int centres = 0;
  double width = 0.0;
  double regularization = 0.0;  // λ
  double length_scale = 0.0;    // mean nearest-centre distance
  bool centres_auto = false, width_auto = false, regularization_auto = false;

  // {"centres", "width", "regularization", "length_scale", "centres_auto",
  //  "width_auto", "regularization_auto"}
  nlohmann::json SettingsJson() const;
};

}  // namespace nullspace::internal

#endif  // NULLSPACE_SOLVERS_METHODS_RBF_HYPERPARAMETERS_H_
