// Fitting a general policy model to linear residual blocks
// (solvers/methods/policy_residuals.h): the vector-valued RBF policy
// a(x) = Wᵀψ(x) (models/rbf_policy.h) or the locally weighted linear policy
// (models/local_linear_policy.h, the CCL library's `lwpi`).
//
// Both are linear in their parameters θ (the row-major entries of W):
// sample n's block R_n a(x_n) − y_n has the rows kron(f_n, r_j)ᵀθ − y_j
// with f_n the features at x_n. The fits are built on the toolkit's shared
// linear least-squares layer (problems/rows/linear_rows.h as `PolicyRows`,
// solvers/linalg/linear_least_squares.h, solvers/linalg/ceres_linear_fit.h), so
// the objective and the meaning of `regularization` are the potential's:
//   (1/R) Σ_n ρ(‖R_n a(x_n) − y_n‖²) + λ‖θ‖²      (R: residual rows).
//
// RBF policy: centres by k-means++ (solvers/selection/kmeans.h, `centres: auto`
// is AutoCentreCount), width and ridge by the shared held-out search
// (solvers/selection/hyperparameter_search.h) over a wider width grid than the
// potential's (policies such as the toy's linear field want σ up to ~30
// centre spacings), final fit by FitLinearRowsFinal (Ceres, robust losses,
// or the normal equations).
//
// Local linear policy: one weighted fit per receptive field k (sample n
// weighted by w_k(x_n)), blended at prediction. Width and ridge are chosen
// by the same held-out split and relative error, but scored on the blended
// prediction — which the shared search, fitting one system, cannot do — so
// that loop lives here, on the shared normal equations and ridge solve.
// With a robust loss each local fit goes through FitLinearRowsWithCeres
// (the weight scales the residual, ρ(w‖r‖²), rather than the loss).
//
// Usage:
//   PolicyFit fit = FitPolicy(InconsistencyResiduals(data),
//                             PolicyFitOptionsFromSpec(spec));
//   fit.model->Evaluate(x, a);  std::cout << fit.report;
#ifndef NULLSPACE_SOLVERS_METHODS_POLICY_FIT_H_
#define NULLSPACE_SOLVERS_METHODS_POLICY_FIT_H_

#include <memory>
#include <nlohmann/json.hpp>
#include <optional>
#include <string>

#include "problems/rows/kronecker_rows.h"
#include "solvers/methods/policy_residuals.h"
#include "solvers/methods/rbf_hyperparameters.h"
#include "solvers/selection/hyperparameter_search.h"
#include <nullspace/models/policy_model.h>
#include <nullspace/problems/problem_file.h>

namespace nullspace::internal {

struct PolicyFitOptions {
  ModelType type = ModelType::kRbf;      // rbf_policy or local_linear_policy
  std::optional<int> centres;            // basis functions / local models
  std::optional<double> width;           // Gaussian σ (empty: validated)
  std::optional<double> regularization;  // ridge λ (empty: validated)
  bool normalised = true;                // RBF features ψ_k / Σ_j ψ_j
  SolverSpec solver;                     // loss, iterations, threads, path
  unsigned seed = 1;                     // k-means++ and the held-out split
  double validation_fraction = 0.2;      // samples held out for validation
};

// Reads model/solver/seed from a problem file.
PolicyFitOptions PolicyFitOptionsFromSpec(const ProblemSpec& spec);

// RbfSettings: the centre count, width and λ (of the objective above).
struct PolicyFit : RbfSettings {
  std::shared_ptr<const PolicyModel> model;
  ModelType type = ModelType::kRbf;
  bool normalised = true;
  LossKind loss = LossKind::kNone;
  bool validated = false;         // a held-out search ran
  double validation_error = 0.0;  // held-out Σ‖r‖² / Σ‖y‖² of the choice
  double training_rms = 0.0;  // RMS residual over the training rows
  int64_t samples = 0, rows = 0, left_out = 0;
  bool converged = true;  // false: a Ceres fit stopped early
  std::string report;     // multi-line, for `solve`
  nlohmann::json training = nlohmann::json::object();  // for the model file

  // {"type", "centres", "width", "regularization", "normalised", "loss", …}
  nlohmann::json Hyperparameters() const;
};

// Fits the model. Throws InputError (naming residuals.path) when there are
// no residuals to fit (e.g. every u is zero).
PolicyFit FitPolicy(const PolicyResiduals& residuals,
                    const PolicyFitOptions& options);

// The number of centres FitPolicy asks k-means for with model rbf: the
// given count, or `centres: auto` for `equations` residual rows.
int PolicyCentreCount(const PolicyFitOptions& options, int64_t equations,
                      int dim);

// The first half of FitPolicy for model rbf: k-means++ centres on
// residuals.x (PolicyCentreCount for `equations`, the residual rows of the
// whole data, which may be more than `residuals` has) and the held-out
// width/ridge search on a bounded subsample of `residuals`. The streamed
// policy fit (solvers/methods/policy_streaming.h) runs it on its reservoir.
struct RbfPolicyChoice {
  RowMatrix centres;
  int asked = 0;              // centres asked for (fewer distinct states: less)
  double length_scale = 0.0;  // mean nearest-centre distance
  HyperparameterChoice choice;
  double centres_seconds = 0.0, search_seconds = 0.0;
};
RbfPolicyChoice ChooseRbfPolicy(const PolicyResiduals& residuals,
                                const PolicyFitOptions& options,
                                int64_t equations);

// The RBF policy's residual rows (θ = W row-major, K×D) over `centres` at
// `width`, as the fit uses them; `residuals` must outlive them.
std::unique_ptr<KroneckerRows> RbfPolicyRows(const PolicyResiduals& residuals,
                                             const RowMatrix& centres,
                                             double width, bool normalised);

// RMS of R_n a(x_n) − y_n over all rows.
double ResidualRms(const PolicyModel& model, const PolicyResiduals& residuals);

}  // namespace nullspace::internal

#endif  // NULLSPACE_SOLVERS_METHODS_POLICY_FIT_H_
