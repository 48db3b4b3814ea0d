// Fitting a general policy model to linear residual blocks
// (solvers/policy_residuals.h): the vector-valued RBF policy
// a(x) = Wᵀψ(x) (models/rbf_policy.h) or the locally weighted linear policy
// (models/local_linear_policy.h, the CCL library's `lwpi`).
//
// Both are linear in their parameters, so with `loss: none` the fit solves
// the ridge-regularised normal equations
//   (Σ_n (f_n f_nᵀ) ⊗ (R_nᵀR_n) + λI) θ = Σ_n f_n ⊗ (R_nᵀ y_n)
// (f_n the features at x_n, θ the row-major entries of W). The local linear
// model solves one such system per receptive field k, each sample weighted
// by w_k(x_n), and blends the local models at prediction. With a robust loss
// (huber, cauchy) the linear solution starts a Ceres fit of
// Σ_n ρ(‖R_n a(x_n) − y_n‖²) + λ‖θ‖² (one residual block per sample, so a
// sample is down-weighted as a whole).
//
// `auto` hyper-parameters: centres by k-means++ on the states (count from
// the number of samples), widths relative to the data's scale (the mean
// distance between neighbouring centres times 0.25…32), and the ridge weight
// relative to the mean diagonal of the normal matrix (1e-10…1e-1); width and
// ridge are chosen together by k-fold held-out validation with the same
// residual (and loss) as training, then the model is refitted on all data.
// The chosen values are returned and stored in the model file.
//
// Usage:
//   PolicyFit fit = FitPolicy(InconsistencyResiduals(data),
//                             PolicyFitOptionsFromSpec(spec));
//   fit.model->Evaluate(x, a);  std::cout << fit.report;
#ifndef NULLSPACE_SOLVERS_POLICY_FIT_H_
#define NULLSPACE_SOLVERS_POLICY_FIT_H_

#include <memory>
#include <nlohmann/json.hpp>
#include <optional>
#include <string>

#include "models/policy_model.h"
#include "problems/problem_file.h"
#include "solvers/policy_residuals.h"

namespace nullspace {

struct PolicyFitOptions {
  ModelType type = ModelType::kRbf;      // rbf_policy or local_linear_policy
  std::optional<int> centres;            // basis functions / local models
  std::optional<double> width;           // Gaussian σ (empty: validated)
  std::optional<double> regularization;  // ridge λ (empty: validated)
  bool normalised = true;                // RBF features ψ_k / Σ_j ψ_j
  LossKind loss = LossKind::kNone;       // none: linear solve; else Ceres
  double loss_scale = 1.0;               // robust loss scale (residual units)
  int max_iterations = 100;              // Ceres iterations (robust fits)
  int threads = 0;                       // Ceres threads, 0: all cores
  unsigned seed = 1;                     // k-means++ and the fold split
  int folds = 5;                         // held-out validation folds
  int max_centres = 200;                 // cap for `centres: auto`
};

// Reads model/solver/seed from a problem file.
PolicyFitOptions PolicyFitOptionsFromSpec(const ProblemSpec& spec);

struct PolicyFit {
  std::shared_ptr<const PolicyModel> model;
  int centres = 0;
  double width = 0.0;
  double regularization = 0.0;
  bool centres_auto = false, width_auto = false, regularization_auto = false;
  bool validated = false;       // a held-out search ran
  double validation_rms = 0.0;  // held-out RMS residual of the choice
  double training_rms = 0.0;    // RMS residual over the training rows
  int64_t samples = 0, rows = 0, left_out = 0;
  bool converged = true;  // false: the robust fit stopped early
  std::string report;     // multi-line, for `solve`

  // {"type", "centres", "width", "regularization", "normalised", "loss", …}
  nlohmann::json Hyperparameters() const;
  ModelType type = ModelType::kRbf;
  bool normalised = true;
  LossKind loss = LossKind::kNone;
};

// Fits the model. Throws InputError (naming residuals.path) when there are
// no residuals to fit (e.g. every u is zero).
PolicyFit FitPolicy(const PolicyResiduals& residuals,
                    const PolicyFitOptions& options);

// RMS of R_n a(x_n) − y_n over all rows.
double ResidualRms(const PolicyModel& model, const PolicyResiduals& residuals);

}  // namespace nullspace

#endif  // NULLSPACE_SOLVERS_POLICY_FIT_H_
