#include "solvers/solve.h"

#include "base/error.h"
#include "datasets/robot/robot_projector.h"
#include "datasets/training_checks.h"
#include "solvers/method_solvers.h"

namespace nullspace {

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
}

SolveResult Solve(const ProblemSpec& spec, const Dataset& data) {
  if (spec.projection == ProjectionMode::kRobot) {
    // N of every sample from the robot, then the known-projection path.
    Dataset with_projection = data;
    RobotProjector(spec.robot, spec.constraints, spec.path)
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

}  // namespace nullspace
