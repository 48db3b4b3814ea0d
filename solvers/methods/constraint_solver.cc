// method: constraint — constraint learning from null-space motions
// (solvers/methods/constraint_fit.h); the model file stores the rows A(x) under
// method "constraint" (`predict` writes N1_1…ND_D and A1_1…Ak_D).
#include <cstdio>
#include <string>

#include "solvers/methods/constraint_fit.h"
#include "solvers/methods/fit_clock.h"
#include "solvers/methods/method_solvers.h"
#include <nullspace/base/error.h>
#include <nullspace/datasets/metrics.h>

namespace nullspace::internal {

RowMatrix PredictProjections(const ConstraintModel& model,
                             const Dataset& points) {
  const int dim = points.dim;
  if (model.needs_task_jacobian() &&
      (!points.has_task_jacobian() || points.task_rows != model.task_rows())) {
    ThrowInputError(points.path,
                    "the constraint model selects task rows: the data needs "
                    "the task Jacobian columns J1_1…J" +
                        std::to_string(model.task_rows()) + "_" +
                        std::to_string(dim));
  }
  RowMatrix projections(points.size(), int64_t{dim} * dim);
  RowMatrix n;
  for (int64_t i = 0; i < points.size(); ++i) {
    const double* j = model.needs_task_jacobian()
                          ? points.task_jacobian.row(i).data()
                          : nullptr;
    if (!model.Projection(points.x.row(i).data(), j, &n)) {
      ThrowInputError(points.path, points.LineOf(i), 0,
                      "the learnt constraint rows are rank deficient here");
    }
    projections.row(i) =
        Eigen::Map<const Eigen::RowVectorXd>(n.data(), n.size());
  }
  return projections;
}

std::string DescribeConstraintMetrics(const Dataset& data,
                                      const ConstRowMatrixRef& motions,
                                      const RowMatrix& projections,
                                      nlohmann::json* training) {
  std::string report;
  char line[160];
  try {
    const double npoe = Npoe(motions, projections);
    (*training)["nPOE"] = npoe;
    std::snprintf(line, sizeof line, "  training nPOE %.4e\n", npoe);
    report += line;
    if (data.has_a() && data.has_projection()) {
      const double nppe = Nppe(data.a, data.projection, projections);
      (*training)["nPPE"] = nppe;
      std::snprintf(line, sizeof line,
                    "  training nPPE (true a and N columns) %.4e\n", nppe);
      report += line;
    }
  } catch (const InputError& e) {
    report += std::string("  (metric not defined: ") + e.what() + ")\n";
  }
  return report;
}

SolveResult SolveConstraint(const ProblemSpec& spec, const Dataset& data) {
  const FitClock clock;
  const ConstraintFit fit = FitConstraint(spec, data, data.u);
  const std::string fit_line = clock.ReportLine();
  SolveResult result;
  result.model.method = Method::kConstraint;
  result.model.projection = ProjectionMode::kUnknown;
  result.model.constraint = fit.model;
  result.model.hyperparameters = fit.Hyperparameters();
  result.model.hyperparameters["form"] = ToString(spec.constraint.form);
  result.model.training = {{"samples", data.size()},
                           {"zero_motions_left_out", fit.zero_motions},
                           {"objective", fit.training_error},
                           {"converged", fit.converged}};
  std::string report = "method: constraint (residual ‖A u‖), " +
                       std::to_string(data.size()) + " samples in " +
                       data.path + "\n" + fit.report;
  report += fit_line;  // bench/raw_learning_benchmark.py reads it
  report += DescribeConstraintMetrics(data, data.u,
                                      PredictProjections(*fit.model, data),
                                      &result.model.training);
  result.report = report;
  result.converged = fit.converged;
  return result;
}

}  // namespace nullspace::internal
