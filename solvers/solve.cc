#include "solvers/solve.h"

#include <chrono>

#include "base/error.h"
#include "base/stopwatch.h"
#include "datasets/dataset.h"
#include "datasets/recording.h"
#include "datasets/robot/robot_projector.h"
#include "datasets/training_checks.h"
#include "problems/robot_weighting_file.h"
#include "solvers/method_solvers.h"
#include "solvers/streaming_solve.h"

namespace nullspace {
namespace {

using Clock = std::chrono::steady_clock;

SolveResult SolveMethod(const ProblemSpec& spec, const Dataset& data,
                        ProjectionMode projection) {
  switch (spec.method) {
    case Method::kPotential:
      return SolvePotential(spec, data, projection);
    case Method::kIntegrate:
      return SolveIntegrate(spec, data);
    case Method::kPolicy:
      return SolvePolicy(spec, data, projection);
    case Method::kEuclid:
      return SolveEuclid(spec, data);
  }
  ThrowInputError(spec.path, "unknown method");
}

void Summarise(const ProblemSpec& spec, ProjectionMode projection,
               double solve_seconds, SolveResult* result) {
  result->summary = SummariseSolve(spec, projection, result->model,
                                   result->report, result->converged);
  result->summary.solve_seconds = solve_seconds;
}

}  // namespace

DatasetRequirements RequirementsFor(const ProblemSpec& spec) {
  DatasetRequirements required;
  required.u = true;
  required.projection = spec.projection == ProjectionMode::kKnown;
  required.constraint = spec.projection == ProjectionMode::kRobot;
  required.traj = spec.method == Method::kIntegrate;
  return required;
}

ProjectionMode ResolveProjection(const ProblemSpec& spec, const Dataset& data) {
  if (spec.projection != ProjectionMode::kAuto) return spec.projection;
  return data.has_projection() ? ProjectionMode::kKnown
                               : ProjectionMode::kUnknown;
}

void RecordRobotProjection(const ProblemSpec& spec, SolveResult* result) {
  result->model.projection = "robot";
  result->model.training["robot"] = {{"urdf", spec.robot.urdf},
                                     {"base", spec.robot.base},
                                     {"tip", spec.robot.tip},
                                     {"constraints", spec.constraints}};
  if (!spec.robot_weight.orthogonal()) {
    auto& weight = result->model.training["robot"]["weight"];
    if (spec.robot_weight.kind == RobotWeighting::kDiagonal) {
      weight = spec.robot_weight.diagonal;
    } else {
      weight = RobotWeightingName(spec.robot_weight);
    }
  }
}

SolveResult Solve(const ProblemSpec& spec, const Dataset& data) {
  if (spec.projection == ProjectionMode::kRobot) {
    // N of every sample from the robot, then the known-projection path.
    Dataset with_projection = data;
    RobotProjector(spec.robot, spec.constraints, spec.path, spec.robot_weight)
        .Fill(&with_projection, spec.solver.threads);
    ProblemSpec known = spec;
    known.projection = ProjectionMode::kKnown;
    SolveResult result = Solve(known, with_projection);
    RecordRobotProjection(spec, &result);
    return result;
  }
  data.Validate();
  if (!data.has_u()) {
    ThrowInputError(data.path, "no action columns u1…uD (needed for training)");
  }
  const ProjectionMode projection = ResolveProjection(spec, data);
  if (projection == ProjectionMode::kKnown && !data.has_projection()) {
    ThrowInputError(data.path, "'projection: known' needs the N columns");
  }
  TrainingChecks checks;
  checks.known_projection = projection == ProjectionMode::kKnown;
  checks.trajectories = spec.method == Method::kIntegrate;
  CheckTrainingData(data, checks);
  const Clock::time_point start = Clock::now();
  SolveResult result = SolveMethod(spec, data, projection);
  Summarise(spec, projection, SecondsSince(start), &result);
  if (result.summary.samples < 0) result.summary.samples = data.size();
  return result;
}

SolveResult Solve(const ProblemSpec& spec) {
  const Clock::time_point start = Clock::now();
  if (ShouldStream(spec)) {
    SolveResult result = SolvePotentialStreaming(spec);
    const ProjectionMode projection = result.model.projection == "known"
                                          ? ProjectionMode::kKnown
                                          : ProjectionMode::kUnknown;
    Summarise(spec, projection, SecondsSince(start), &result);
    result.summary.streamed = true;
    return result;
  }
  const Dataset data =
      ReadRecording(spec.data, RequirementsFor(spec), spec.columns);
  const double read_seconds = SecondsSince(start);
  SolveResult result = Solve(spec, data);
  result.summary.read_seconds = read_seconds;
  return result;
}

}  // namespace nullspace
