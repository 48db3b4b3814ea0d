// method: component — null-space component learning from raw commands
// (solvers/methods/component_fit.h); the model file stores v̂(x) as an
// rbf_policy under method "component" (`predict` writes v1…vD).
#include <cstdio>
#include <string>

#include "solvers/methods/component_fit.h"
#include "solvers/methods/method_solvers.h"
#include <nullspace/datasets/metrics.h>

namespace nullspace {

RowMatrix PredictComponent(const PolicyModel& model, const RowMatrix& x) {
  RowMatrix v(x.rows(), x.cols());
  for (int64_t n = 0; n < x.rows(); ++n) {
    model.Evaluate(x.row(n).data(), v.row(n).data());
  }
  return v;
}

SolveResult SolveComponent(const ProblemSpec& spec, const Dataset& data) {
  const ComponentFit fit = FitComponent(spec, data);
  const RowMatrix v = PredictComponent(*fit.model, data.x);
  SolveResult result;
  result.model.method = "component";
  result.model.projection = "unknown";
  result.model.model = fit.model;
  result.model.hyperparameters = fit.Hyperparameters();
  result.model.hyperparameters["loss"] = ToString(spec.solver.loss);
  result.model.training = {{"samples", data.size()},
                           {"objective_start", fit.initial_error},
                           {"objective", fit.training_error},
                           {"iterations", fit.iterations},
                           {"converged", fit.converged}};
  std::string report =
      "method: component (raw commands, residual "
      "‖P_v u − v‖), " +
      std::to_string(data.size()) + " samples in " + data.path + "\n" +
      fit.report;
  char line[160];
  const double nnpe = Nnpe(data.u, v);
  result.model.training["nNPE"] = nnpe;
  std::snprintf(line, sizeof line, "  training nNPE %.4e\n", nnpe);
  report += line;
  if (data.has_v()) {
    const double nupe = Nupe(data.v, v);
    result.model.training["nUPE_v"] = nupe;
    std::snprintf(line, sizeof line,
                  "  training nUPE of v (true v columns) %.4e\n", nupe);
    report += line;
  }
  result.report = report;
  result.converged = fit.converged;
  return result;
}

}  // namespace nullspace
