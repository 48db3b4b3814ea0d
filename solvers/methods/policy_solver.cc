// method: policy — a general policy a(x) fitted with the known-projection
// residual N_n a(x_n) − u_n or, with unknown projections, the inconsistency
// residual û_nᵀa(x_n) − ‖u_n‖ (solvers/methods/policy_residuals.h,
// solvers/methods/policy_fit.h).
#include <string>

#include "solvers/methods/euclid_reconstruction.h"
#include "solvers/methods/method_solvers.h"
#include "solvers/methods/policy_fit.h"
#include "solvers/methods/policy_residuals.h"
#include "solvers/methods/state_index.h"
#include "solvers/selection/rbf_centres.h"
#include <nullspace/base/error.h>
#include <nullspace/solvers/selection/model_size_check.h>

namespace nullspace::internal {
namespace {

// Rows that repeat another row exactly (same x and u).
int64_t CountDuplicateSamples(const Dataset& data) {
  const StateIndex index(data.x);
  int64_t duplicates = 0;
  for (const StateGroup& g : GroupStates(index, 0.0)) {
    if (g.rows.size() < 2) continue;
    std::vector<Eigen::Index> rows(g.rows.begin(), g.rows.end());
    duplicates += CountRepeatedRows(data.u, rows);
  }
  return duplicates;
}

}  // namespace

SolveResult SolvePolicy(const ProblemSpec& spec, const Dataset& data,
                        ProjectionMode projection) {
  const bool known = projection == ProjectionMode::kKnown;
  const PolicyResiduals residuals =
      known ? KnownProjectionResiduals(data) : InconsistencyResiduals(data);
  if (residuals.size() == 0) {
    ThrowInputError(data.path,
                    "every observation u is zero: the data cannot determine "
                    "a policy");
  }
  const PolicyFitOptions options = PolicyFitOptionsFromSpec(spec);
  if (options.type == ModelType::kRbf) {
    CheckNormalEquationsFit(
        spec, PolicyCentreCount(options, residuals.rows.rows(), data.dim),
        residuals.size(), data.dim);
  }
  const PolicyFit fit = FitPolicy(residuals, options);
  const int64_t duplicates = CountDuplicateSamples(data);

  SolveResult result;
  result.model.method = Method::kPolicy;
  result.model.projection =
      known ? ProjectionMode::kKnown : ProjectionMode::kUnknown;
  result.model.model = fit.model;
  result.model.hyperparameters = fit.Hyperparameters();
  result.model.training = {{"samples", data.size()},
                           {"fitted_samples", fit.samples},
                           {"zero_actions_left_out", residuals.left_out},
                           {"duplicate_samples", duplicates},
                           {"training_rms", fit.training_rms},
                           {"converged", fit.converged}};
  result.model.training.update(fit.training);
  std::string report =
      std::string("method: policy, projection ") +
      (known ? "known (residual N a − u)" : "unknown (residual ûᵀa − ‖u‖)") +
      ", " + std::to_string(data.size()) + " samples in " + data.path + "\n";
  if (!known) report += OrthogonalProjectionNote(data);
  if (residuals.left_out > 0) {
    report += "  warning: " + std::to_string(residuals.left_out) +
              " samples have u = 0 (no direction) and were left out\n";
  }
  if (duplicates > 0) {
    report += "  warning: " + std::to_string(duplicates) +
              " samples repeat an earlier sample exactly\n";
  }
  result.report = report + fit.report;
  result.converged = fit.converged;
  return result;
}

}  // namespace nullspace::internal
