// method: euclid — Theorem 3.1 at every point (solvers/
// euclid_reconstruction.h), the reconstruction returned for the
// `reconstructed:` file, then a policy model fitted to the reconstructed
// points, each weighted by its precision (solvers/methods/policy_residuals.h).
#include <string>

#include "solvers/methods/euclid_reconstruction.h"
#include "solvers/methods/method_solvers.h"
#include "solvers/methods/policy_fit.h"
#include "solvers/methods/policy_residuals.h"
#include "solvers/selection/rbf_centres.h"
#include <nullspace/base/error.h>

namespace nullspace::internal {

SolveResult SolveEuclid(const ProblemSpec& spec, const Dataset& data) {
  EuclidOptions options;
  options.tolerance = spec.tolerance;
  options.threads = spec.solver.threads;
  const EuclidReconstruction reconstruction =
      ReconstructPolicy(data.x, data.u, options);
  if (reconstruction.full_rank + reconstruction.rank_deficient == 0) {
    ThrowInputError(data.path,
                    "every observation u is zero: nothing to reconstruct");
  }
  const PolicyResiduals residuals =
      ReconstructionResiduals(reconstruction, data.path);
  const PolicyFit fit = FitPolicy(residuals, PolicyFitOptionsFromSpec(spec));

  SolveResult result;
  result.model.method = Method::kEuclid;
  result.model.projection = ProjectionMode::kUnknown;
  result.model.model = fit.model;
  result.model.hyperparameters = fit.Hyperparameters();
  result.model.hyperparameters["tolerance"] = spec.tolerance;
  result.model.training = {
      {"samples", data.size()},
      {"points", reconstruction.points.size()},
      {"full_rank_points", reconstruction.full_rank},
      {"rank_deficient_points", reconstruction.rank_deficient},
      {"no_information_points", reconstruction.no_information},
      {"single_observation_points", reconstruction.single_observation},
      {"ill_conditioned_points", reconstruction.ill_conditioned},
      {"zero_actions", reconstruction.zero_actions},
      {"duplicate_observations", reconstruction.duplicates},
      {"max_condition", reconstruction.max_condition},
      {"median_residual", reconstruction.median_residual},
      {"training_rms", fit.training_rms},
      {"converged", fit.converged}};
  result.model.training.update(fit.training);
  result.reconstruction_columns = reconstruction.Columns();
  result.reconstruction = reconstruction.Table();
  result.report = "method: euclid, " + std::to_string(data.size()) +
                  " samples in " + data.path + "\n" +
                  OrthogonalProjectionNote(data) + reconstruction.Report() +
                  fit.report;
  result.converged = fit.converged;
  return result;
}

}  // namespace nullspace::internal
