#include "solvers/methods/raw_pipeline.h"

#include <chrono>
#include <cstdio>

#include "base/stopwatch.h"
#include "datasets/training_checks.h"
#include "solvers/methods/component_fit.h"
#include "solvers/methods/constraint_fit.h"
#include "solvers/methods/method_solvers.h"
#include <nullspace/base/error.h>
#include <nullspace/datasets/metrics.h>
#include <nullspace/models/model_file.h>

namespace nullspace::internal {
namespace {

// N̂_n u_n.
RowMatrix Project(const RowMatrix& projections, const ConstRowMatrixRef& u) {
  const int dim = static_cast<int>(u.cols());
  RowMatrix out(u.rows(), dim);
  for (int64_t n = 0; n < u.rows(); ++n) {
    out.row(n) =
        (Eigen::Map<const RowMatrix>(projections.row(n).data(), dim, dim) *
         u.row(n).transpose())
            .transpose();
  }
  return out;
}

}  // namespace

bool UsesLearntProjection(const ProblemSpec& spec) {
  return spec.observations == Observations::kRaw ||
         !spec.projection_model.empty();
}

SolveResult SolveWithLearntProjection(const ProblemSpec& spec,
                                      const Dataset& data) {
  const bool raw = spec.observations == Observations::kRaw;
  if (spec.method != Method::kPolicy && spec.method != Method::kPotential) {
    ThrowInputError(
        spec.path,
        std::string(raw ? "'observations: raw'" : "'projection: FILE.json'") +
            " is for methods policy and potential, not " +
            ToString(spec.method));
  }
  if (raw && !spec.projection_model.empty()) {
    ThrowInputError(spec.path,
                    "'observations: raw' learns the projection: it cannot "
                    "be combined with 'projection: FILE.json'");
  }
  data.Validate();
  if (!data.has_u()) {
    ThrowInputError(data.path, "no action columns u1…uD (needed for training)");
  }
  CheckTrainingData(data, TrainingChecks{});
  const auto start = std::chrono::steady_clock::now();
  const PreparedData prepared = raw ? LearnProjectionFromRaw(spec, data)
                                    : ApplyConstraintModel(spec, data);
  ProblemSpec inner = spec;
  inner.observations = Observations::kNullSpace;
  inner.projection_model.clear();
  inner.projection = ProjectionMode::kKnown;
  SolveResult result = Solve(inner, prepared.data);
  result.report = prepared.report + result.report;
  result.summary.solver_report = prepared.report + result.summary.solver_report;
  result.model.training["stages"] = prepared.stages;
  result.model.projection = ProjectionMode::kKnown;
  result.model.projection_source =
      raw ? "learnt from raw commands" : spec.projection_model;
  result.summary.solve_seconds = SecondsSince(start);  // all stages
  return result;
}

PreparedData LearnProjectionFromRaw(const ProblemSpec& spec,
                                    const Dataset& data) {
  ProblemSpec stage = spec;
  stage.model = ModelSpec{};  // the stages choose their own
  PreparedData prepared;
  const ComponentFit component = FitComponent(stage, data);
  const RowMatrix v = component.model->EvaluateRows(data.x);
  nlohmann::json component_json = component.Hyperparameters();
  const std::string figures =
      DescribeComponentMetrics(data, v, &component_json);
  const double share = component_json["component_share"].get<double>();
  if (!(share >= kZeroComponentShare)) {
    char what[64];
    std::snprintf(what, sizeof what, "%.3g", share);
    ThrowInputError(data.path,
                    std::string("the learnt null-space component is almost "
                                "zero (Σ‖v̂‖²/Σ‖u‖² = ") +
                        what +
                        "): the raw commands have no null-space part to "
                        "learn a policy from");
  }
  prepared.report = "stage 1 of 3, null-space component from raw commands:\n" +
                    component.report + figures;
  prepared.stages["component"] = component_json;

  const ConstraintFit constraint = FitConstraint(stage, data, v);
  const RowMatrix projections = PredictProjections(*constraint.model, data);
  prepared.report +=
      "stage 2 of 3, constraint from the component:\n" + constraint.report;
  nlohmann::json constraint_json = constraint.Hyperparameters();
  prepared.report +=
      DescribeConstraintMetrics(data, v, projections, &constraint_json);
  prepared.stages["constraint"] = constraint_json;

  prepared.data = data;
  prepared.data.u = Project(projections, data.u);
  prepared.data.projection = projections;
  prepared.report += "stage 3 of 3, the policy with the learnt N̂ (u → N̂u):\n";
  return prepared;
}

PreparedData ApplyConstraintModel(const ProblemSpec& spec,
                                  const Dataset& data) {
  const ModelFile file = ReadModelFile(spec.projection_model);
  if (file.method != Method::kConstraint || !file.constraint) {
    ThrowInputError(
        spec.projection_model,
        std::string("'projection:' names a model file of method '") +
            ToString(file.method) + "'; it must be a constraint model");
  }
  if (file.dim() != data.dim) {
    ThrowInputError(spec.projection_model,
                    "the constraint model has dimension " +
                        std::to_string(file.dim()) + " but the data " +
                        data.path + " has " + std::to_string(data.dim));
  }
  PreparedData prepared;
  prepared.data = data;
  prepared.data.projection = PredictProjections(*file.constraint, data);
  prepared.report = "projection: N̂(x) of the constraint model " +
                    spec.projection_model +
                    " (k = " + std::to_string(file.constraint->rows()) +
                    ", form " + file.constraint->form() + ")\n";
  prepared.stages["projection_model"] = spec.projection_model;
  return prepared;
}

}  // namespace nullspace::internal
