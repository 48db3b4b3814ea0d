#include "datasets/simulation/raw_presets.h"

#include <cmath>
#include <memory>

#include "datasets/simulation/simulation_util.h"
#include <nullspace/base/error.h>
#include <nullspace/base/random.h>
#include <nullspace/datasets/simulation/null_space_projection.h>
#include <nullspace/datasets/simulation/planar_arm.h>
#include <nullspace/datasets/simulation/presets.h>
#include <nullspace/datasets/simulation/rmrc_simulation.h>

namespace nullspace {
namespace {

void CheckCounts(int a, int b, double noise, const char* what) {
  if (a < 1 || b < 1) {
    throw InputError(std::string(what) + ": counts must be at least 1");
  }
  if (!(noise >= 0) || !std::isfinite(noise)) {
    throw InputError(std::string(what) + ": noise must be ≥ 0");
  }
}

void PutProjection(const Eigen::MatrixXd& p, Dataset* data, int64_t n) {
  data->Projection(n) = p;
}

// v = N a for every sample.
void SetComponent(Dataset* data) {
  data->v.resize(data->size(), data->dim);
  for (int64_t n = 0; n < data->size(); ++n) {
    data->v.row(n) =
        (data->Projection(n) * data->a.row(n).transpose()).transpose();
  }
}

}  // namespace

Dataset GenerateComponentToy(const ComponentToyOptions& options) {
  CheckCounts(options.samples, 1, options.noise, "component toy");
  const std::unique_ptr<Policy> policy = MakeToyPolicy(options.policy);
  Random rng(options.seed);
  Random noise_rng(NoiseSeed(options.seed));
  Dataset data = internal::AllocateDataset(2, options.samples, false);
  data.traj.clear();
  data.t.resize(0);
  Eigen::MatrixXd constraint(1, 2);
  Random constraint_rng(options.constraint_seed);
  constraint << constraint_rng.Uniform(), constraint_rng.Uniform();
  NullSpaceProjection projector;
  projector.Compute(constraint);
  for (int n = 0; n < options.samples; ++n) {
    const Eigen::Vector2d x(rng.Uniform(-1.0, 1.0), rng.Uniform(-1.0, 1.0));
    const Eigen::VectorXd a = policy->Action(x);
    const Eigen::VectorXd b = Eigen::VectorXd::Constant(1, rng.Uniform(-1, 1));
    Eigen::VectorXd u =
        projector.pseudo_inverse() * b + projector.projection() * a;
    for (int i = 0; i < 2; ++i) u[i] += options.noise * noise_rng.Normal();
    data.x.row(n) = x.transpose();
    data.u.row(n) = u.transpose();
    data.a.row(n) = a.transpose();
    PutProjection(projector.projection(), &data, n);
  }
  SetComponent(&data);
  return data;
}

namespace {

// The parabola's and the two-link task's trajectories into `data`: from
// x = start(rng), every step a = step(x, n, &projector) (which also sets
// N of the sample's constraint), u = N a recorded with noise, x += dt·N a.
template <typename Start, typename Step>
void NullSpaceTrajectories(const TrajectoryPresetOptions& options, Start start,
                           Step step_sample, Dataset* data) {
  Random rng(options.seed);
  Random noise_rng(NoiseSeed(options.seed));
  NullSpaceProjection projector;
  int64_t n = 0;
  for (int tr = 0; tr < options.trajectories; ++tr) {
    auto x = start(&rng);
    for (int step = 0; step < options.steps; ++step, ++n) {
      const Eigen::Vector2d a = step_sample(x, n, &projector);
      Eigen::Vector2d u = projector.projection() * a;
      const Eigen::Vector2d move = u;
      for (int i = 0; i < 2; ++i) u[i] += options.noise * noise_rng.Normal();
      data->traj[static_cast<size_t>(n)] = tr;
      data->t[n] = step * options.dt;
      data->x.row(n) = x.transpose();
      data->u.row(n) = u.transpose();
      data->a.row(n) = a.transpose();
      PutProjection(projector.projection(), data, n);
      x += options.dt * move;
    }
  }
}

}  // namespace

Dataset GenerateParabola(const ParabolaOptions& options) {
  CheckCounts(options.trajectories, options.steps, options.noise, "parabola");
  const int64_t total = int64_t{options.trajectories} * options.steps;
  Dataset data = internal::AllocateDataset(2, total, false);
  Eigen::MatrixXd constraint(1, 2);
  NullSpaceTrajectories(
      options,
      [](Random* rng) {
        const double x1 = rng->Uniform(-1.0, 1.0);
        return Eigen::Vector2d(x1, 2.0 * x1 * x1);
      },
      [&](const Eigen::Vector2d& x, int64_t, NullSpaceProjection* projector) {
        constraint << 4.0 * x[0], -1.0;
        projector->Compute(constraint);
        return Eigen::Vector2d(-x);
      },
      &data);
  SetComponent(&data);
  return data;
}

Dataset GenerateTwoLinkTask(const TwoLinkTaskOptions& options) {
  CheckCounts(options.trajectories, options.steps, options.noise,
              "two-link task");
  if (options.task_row != 0 && options.task_row != 1) {
    throw InputError("two-link task: the task row must be 0 (x) or 1 (y)");
  }
  const PlanarArm arm({1.0, 1.0});
  const int64_t total = int64_t{options.trajectories} * options.steps;
  Dataset data = internal::AllocateDataset(2, total, false);
  data.task_rows = 2;
  data.task_jacobian.resize(total, 4);
  const Eigen::Vector2d centre(0.5, 1.0);
  Eigen::MatrixXd jacobian(2, 2);
  NullSpaceTrajectories(
      options,
      [&](Random* rng) {
        Eigen::VectorXd q(2);
        q << centre[0] + rng->Uniform(-1.0, 1.0),
            centre[1] + rng->Uniform(-1.0, 1.0);
        return q;
      },
      [&](const Eigen::VectorXd& q, int64_t n, NullSpaceProjection* projector) {
        const ArmPose pose = arm.Compute(q);
        arm.PositionJacobian(pose, arm.Hand(), &jacobian);
        projector->Compute(jacobian.row(options.task_row));
        data.task_jacobian.row(n) << jacobian(0, 0), jacobian(0, 1),
            jacobian(1, 0), jacobian(1, 1);
        return Eigen::Vector2d(-(q - centre));
      },
      &data);
  SetComponent(&data);
  return data;
}

void RecordRawCommands(const RowMatrix& u_task, Dataset* data) {
  if (!data->has_projection() || !data->has_a() || !data->has_u()) {
    throw InputError("raw recording needs the simulation's u, N and a");
  }
  if (u_task.rows() != data->size() || u_task.cols() != data->dim) {
    throw InputError("raw recording: the task commands do not match the data");
  }
  SetComponent(data);
  data->u += u_task;
}

bool IsRawPreset(const std::string& preset) {
  return preset == "component_toy" || preset == "parabola" ||
         preset == "two_link_task";
}

namespace {

void ApplyTrajectoryFlags(const GenerateFlags& flags, uint64_t seed,
                          TrajectoryPresetOptions* options) {
  if (flags.trajectories) options->trajectories = *flags.trajectories;
  if (flags.steps) options->steps = *flags.steps;
  if (flags.dt) options->dt = *flags.dt;
  if (flags.noise) options->noise = *flags.noise;
  options->seed = seed;
}

}  // namespace

Dataset GenerateRawPreset(const std::string& preset, const GenerateFlags& flags,
                          std::string* summary) {
  const bool toy = preset == "component_toy";
  for (const std::string& flag : flags.Given()) {
    const bool common = flag == "noise" || flag == "seed";
    const bool allowed =
        common || (toy && (flag == "policy" || flag == "samples")) ||
        (!toy && (flag == "trajectories" || flag == "steps" || flag == "dt")) ||
        (preset == "two_link_task" && flag == "task_row");
    if (!allowed) {
      throw InputError(
          "--" + flag + " does not apply to the " + preset + " preset (" +
          (toy ? "its flags are --policy, --samples, --noise, "
                 "--seed"
               : "its flags are --trajectories, --steps, --dt, "
                 "--noise, --seed" +
                     std::string(preset == "two_link_task" ? ", --task_row"
                                                           : "")) +
          "; it records raw commands already)");
    }
  }
  const uint64_t seed = flags.seed.value_or(1);
  Dataset data;
  if (toy) {
    ComponentToyOptions options;
    if (flags.policy) options.policy = ParseToyPolicy(*flags.policy);
    if (flags.samples) options.samples = *flags.samples;
    if (flags.noise) options.noise = *flags.noise;
    options.seed = seed;
    data = GenerateComponentToy(options);
  } else if (preset == "parabola") {
    ParabolaOptions options;
    ApplyTrajectoryFlags(flags, seed, &options);
    data = GenerateParabola(options);
  } else if (preset == "two_link_task") {
    TwoLinkTaskOptions options;
    ApplyTrajectoryFlags(flags, seed, &options);
    if (flags.task_row) options.task_row = *flags.task_row;
    data = GenerateTwoLinkTask(options);
  } else {
    throw InputError("unknown raw preset '" + preset + "'");
  }
  if (summary != nullptr) {
    *summary = "of " + preset + " (D = " + std::to_string(data.dim) + ")";
  }
  return data;
}

Dataset GenerateRecording(const GenerateSpec& spec,
                          const std::optional<std::string>& record) {
  if (!record) return GenerateFromSpec(spec);
  if (*record != "raw") {
    throw InputError("--record must be 'raw', not '" + *record + "'");
  }
  RmrcTrace trace;
  Dataset data = GenerateFromSpec(spec, &trace);
  RecordRawCommands(trace.u_task, &data);
  return data;
}

}  // namespace nullspace
