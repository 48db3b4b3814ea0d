// The options of the RBF potential fits (solvers/methods/potential_solver.h
// FitPotential, solvers/methods/integrate_solver.h FitIntegrate): one struct,
// so the two methods cannot drift apart.
#ifndef NULLSPACE_SOLVERS_METHODS_RBF_FIT_OPTIONS_H_
#define NULLSPACE_SOLVERS_METHODS_RBF_FIT_OPTIONS_H_

#include "solvers/selection/hyperparameter_search.h"
#include "solvers/selection/rbf_centres.h"

namespace nullspace::internal {

struct RbfFitOptions {
  // Centre placement (fixed centres, k-means settings).
  RbfCentresOptions centres;
  // Width / ridge grid and split; seed and threads are taken from the
  // problem.
  HyperparameterSearchOptions search;
  // Start Ceres from zero instead of the normal-equations solution (slower;
  // makes the two paths independent, for tests).
  bool ceres_from_zero = false;
};

}  // namespace nullspace::internal

#endif  // NULLSPACE_SOLVERS_METHODS_RBF_FIT_OPTIONS_H_
