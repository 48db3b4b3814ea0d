// Null-space component learning (method: component): from raw commands
// u_n = u_task + N a learn v(x) = N(x) a(x) as an RBF model
// v̂(x) = Wᵀb(x) (models/rbf_policy.h, normalised features) by
//   min (1/S) Σ_n ρ(r_n²) + λ‖W‖²,  r_n = (u_nᵀv̂_n − ‖v̂_n‖²)/‖v̂_n‖
// (problems/rows/component_residual.h; r_n² = ‖P_v̂ u_n − v̂_n‖²).
//
// Centres: k-means++ (solvers/selection/rbf_centres.h, auto count from at
// most 2000 samples). Width and λ: candidates of a grid (widths × the mean
// nearest-centre distance, ridges × tr(FᵀF)/(S·K)), each fitted on the
// search samples by Levenberg–Marquardt with the analytic Jacobian (our
// own; Ceres' with a robust loss), at most 10 iterations, from two starts (the
// previous candidate of its width, and the ridge regression of P_v̂ u for the
// best v̂ so far; a width's first also from the ridge regression of u, as CCL),
// scored by an approximate 10-fold cross-validation of the same objective
// Σr²/Σ‖u‖² (no ground truth needed; one Gauss–Newton step per fold from the
// fit). The search fits and scores a smoothed residual (‖v̂‖ → √(‖v̂‖² + ε²), ε =
// 1 % of the rms command: |r| has a kink where v̂ crosses zero, and v does cross
// zero), the final fit the exact one from the chosen weights. The search runs
// along continuation paths (widths from the widest down until
// width_patience do not improve; λ from the largest down). The best is
// polished on every sample (robust losses from `solver.loss`).
//
//   ComponentFit fit = FitComponent(spec, data);   // data: x and raw u
//   fit.model->Evaluate(x, v);
#ifndef NULLSPACE_SOLVERS_METHODS_COMPONENT_FIT_H_
#define NULLSPACE_SOLVERS_METHODS_COMPONENT_FIT_H_

#include <memory>
#include <nlohmann/json.hpp>
#include <optional>
#include <string>
#include <vector>

#include "solvers/methods/rbf_hyperparameters.h"
#include <nullspace/datasets/dataset.h>
#include <nullspace/models/rbf_policy.h>
#include <nullspace/problems/problem_file.h>

namespace nullspace::internal {

struct ComponentFitOptions {
  std::vector<double> width_factors = {1.0, 2.0, 4.0, 8.0, 16.0};
  std::vector<double> ridge_factors = {1e-3, 1e-5, 1e-7, 1e-9};
  // The search stops after this many widths in a row (from the widest
  // down) that did not improve the best held-out error.
  int width_patience = 1;
  // The search's smoothing of ‖v̂‖ in the residual, as a fraction of the
  // rms command (component_fit.cc: FitComponent).
  double search_smoothing = 0.01;
  // Fixed centres (C++ API, e.g. to recover a known generating model).
  std::optional<RowMatrix> centres;
};

struct ComponentFit : RbfSettings {
  std::shared_ptr<const RbfPolicy> model;
  double validation_error = 0.0;  // cross-validated Σr²/Σ‖u‖² of the choice
  double training_error = 0.0;  // Σr²/Σ‖u‖² over every sample
  double initial_error = 0.0;   // the same for the ridge-regression start
  int iterations = 0;
  bool converged = true;
  std::string report;
  nlohmann::json Hyperparameters() const;
};

// Throws InputError naming data.path when every u is zero or there are
// fewer than 2 samples.
ComponentFit FitComponent(const ProblemSpec& spec, const Dataset& data,
                          const ComponentFitOptions& options = {});

// The normalised feature matrix S×K of `basis` at the rows of x.
RowMatrix NormalisedFeatureMatrix(const GaussianRbf& basis,
                                  const ConstRowMatrixRef& x);

}  // namespace nullspace::internal

#endif  // NULLSPACE_SOLVERS_METHODS_COMPONENT_FIT_H_
