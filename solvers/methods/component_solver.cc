// method: component — null-space component learning from raw commands
// (solvers/methods/component_fit.h); the model file stores v̂(x) as an
// rbf_policy under method "component" (`predict` writes v1…vD).
#include <algorithm>
#include <cstdio>
#include <string>

#include "solvers/methods/component_fit.h"
#include "solvers/methods/fit_clock.h"
#include "solvers/methods/method_solvers.h"
#include <nullspace/base/error.h>
#include <nullspace/datasets/metrics.h>

namespace nullspace::internal {

std::string DescribeComponentMetrics(const Dataset& data, const RowMatrix& v,
                                     nlohmann::json* figures) {
  std::string report;
  char line[300];
  const double share = v.squaredNorm() / std::max(data.u.squaredNorm(), 1e-300);
  const double nnpe = Nnpe(data.u, v);
  (*figures)["nNPE"] = nnpe;
  (*figures)["component_share"] = share;
  std::snprintf(line, sizeof line, "  training nNPE %.4e, Σ‖v̂‖²/Σ‖u‖² %.4g\n",
                nnpe, share);
  report += line;
  if (share < kZeroComponentShare) {
    std::snprintf(line, sizeof line,
                  "  warning: the learnt null-space component is almost zero "
                  "(Σ‖v̂‖²/Σ‖u‖² = %.3g): the raw commands seem to have no "
                  "null-space part\n",
                  share);
    report += line;
  }
  if (data.has_v()) {
    try {
      const double nupe = Nupe(data.v, v);
      (*figures)["nUPE_v"] = nupe;
      std::snprintf(line, sizeof line,
                    "  training nUPE of v (true v columns) %.4e\n", nupe);
    } catch (const InputError& e) {
      std::snprintf(line, sizeof line, "  (nUPE of v not defined: %s)\n",
                    e.what());
    }
    report += line;
  }
  return report;
}

SolveResult SolveComponent(const ProblemSpec& spec, const Dataset& data) {
  const FitClock clock;
  const ComponentFit fit = FitComponent(spec, data);
  const std::string fit_line = clock.ReportLine();
  const RowMatrix v = fit.model->EvaluateRows(data.x);
  SolveResult result;
  result.model.method = Method::kComponent;
  result.model.projection = ProjectionMode::kUnknown;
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
  report += fit_line;  // bench/raw_learning_benchmark.py reads it
  report += DescribeComponentMetrics(data, v, &result.model.training);
  result.report = report;
  result.converged = fit.converged;
  return result;
}

}  // namespace nullspace::internal
