// The model file's `hyperparameters` of an RBF potential fit (potential
// in memory and streamed, integrate): the search's choice, where the
// centres came from, the penalty, the loss and the seed — written in one
// place so that the paths' model files agree.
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

}  // namespace nullspace::internal

#endif  // NULLSPACE_SOLVERS_METHODS_RBF_HYPERPARAMETERS_H_
