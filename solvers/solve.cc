#include "solvers/solve.h"

#include <chrono>

#include "base/communicator.h"
#include "base/stopwatch.h"
#include "datasets/training_checks.h"
#include "problems/robot_weighting_file.h"
#include "solvers/linalg/blas.h"
#include "solvers/methods/method_solvers.h"
#include "solvers/methods/raw_pipeline.h"
#include <nullspace/base/error.h>
#include <nullspace/datasets/dataset.h>
#include <nullspace/datasets/io/shards.h>
#include <nullspace/datasets/robot/robot_projector.h>
#include <nullspace/solvers/methods/integrate_streaming.h>
#include <nullspace/solvers/methods/policy_streaming.h>
#include <nullspace/solvers/streaming_solve.h>

namespace nullspace {

using internal::BlasThreads;
using internal::CheckTrainingData;
using internal::Communicator;
using internal::RobotWeightingName;
using internal::SecondsSince;
using internal::SolveComponent;
using internal::SolveConstraint;
using internal::SolveEuclid;
using internal::SolveIntegrate;
using internal::SolvePolicy;
using internal::SolvePotential;
using internal::SolveWithLearntProjection;
using internal::TrainingChecks;
using internal::UsesLearntProjection;
using internal::World;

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
    case Method::kComponent:
      return SolveComponent(spec, data);
    case Method::kConstraint:
      return SolveConstraint(spec, data);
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
  required.projection =
      spec.projection == ProjectionMode::kKnown && !UsesLearntProjection(spec);
  required.constraint = spec.projection == ProjectionMode::kRobot;
  required.traj = spec.method == Method::kIntegrate;
  required.threads = spec.solver.threads;
  return required;
}

ProjectionMode ResolveProjection(const ProblemSpec& spec, const Dataset& data) {
  if (spec.projection != ProjectionMode::kAuto) return spec.projection;
  return data.has_projection() ? ProjectionMode::kKnown
                               : ProjectionMode::kUnknown;
}

void RecordRobotProjection(const ProblemSpec& spec, SolveResult* result) {
  result->model.projection = ProjectionMode::kRobot;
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
  const BlasThreads blas_threads(spec.solver.threads);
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
  if (UsesLearntProjection(spec)) return SolveWithLearntProjection(spec, data);
  data.Validate();
  if (!data.has_u()) {
    ThrowInputError(data.path, "no action columns u1…uD (needed for training)");
  }
  const ProjectionMode projection = ResolveProjection(spec, data);
  if (projection == ProjectionMode::kKnown && !data.has_projection()) {
    ThrowInputError(data.path, "'projection: known' needs the N columns");
  }
  TrainingChecks checks;
  checks.known_projection = projection == ProjectionMode::kKnown &&
                            spec.method != Method::kComponent &&
                            spec.method != Method::kConstraint;
  checks.trajectories = spec.method == Method::kIntegrate;
  CheckTrainingData(data, checks);
  const Clock::time_point start = Clock::now();
  SolveResult result = SolveMethod(spec, data, projection);
  Summarise(spec, projection, SecondsSince(start), &result);
  if (result.summary.samples < 0) result.summary.samples = data.size();
  return result;
}

SolveResult Solve(const ProblemSpec& spec) {
  const BlasThreads blas_threads(spec.solver.threads);
  const Clock::time_point start = Clock::now();
  // Under mpirun (base/communicator.h) the streamed fits (potential,
  // policy, integrate) are spread over the processes whatever the data's
  // size; other problems run on rank 0.
  Communicator& world = World();
  StreamingOptions any_size;
  any_size.min_bytes = 0;
  const bool streamed = !UsesLearntProjection(spec) &&
                        (ShouldStream(spec) ||
                         (world.size() > 1 && ShouldStream(spec, any_size)));
  // The streamed model's summary, as the in-memory Solve gives it.
  const auto summarise_streamed = [&](SolveResult* result) {
    const ProjectionMode projection =
        result->model.projection == ProjectionMode::kKnown
            ? ProjectionMode::kKnown
            : ProjectionMode::kUnknown;
    Summarise(spec, projection, SecondsSince(start), result);
    result->summary.streamed = true;
  };
  if (streamed) {
    SolveResult result =
        spec.method == Method::kPotential ? SolvePotentialStreaming(spec)
        : spec.method == Method::kPolicy  ? SolvePolicyStreaming(spec)
                                          : SolveIntegrateStreaming(spec);
    if (world.rank() == 0) summarise_streamed(&result);
    return result;
  }
  SolveResult result;
  world.Agree([&] {
    if (world.rank() != 0) return;
    const Dataset data =
        ReadShards(DataFiles(spec), RequirementsFor(spec), spec.columns);
    const double read_seconds = SecondsSince(start);
    result = Solve(spec, data);
    result.summary.read_seconds = read_seconds;
  });
  if (world.size() > 1 && world.rank() == 0) {
    result.summary.solver_report =
        "processes: " + std::to_string(world.size()) +
        " started, but this problem runs on one process (rank 0): only "
        "methods potential, policy and integrate with an rbf model and no "
        "robust loss, on CSV data without u: derivative, are spread over "
        "processes\n" +
        result.summary.solver_report;
  }
  return result;
}

}  // namespace nullspace
