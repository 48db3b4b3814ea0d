#include "datasets/simulation/rmrc_simulation.h"

#include <cmath>

#include "base/progress.h"
#include "datasets/simulation/planar_task_kinematics.h"
#include "datasets/simulation/simulation_util.h"
#include "datasets/simulation/task_kinematics.h"
#include <nullspace/base/error.h>
#include <nullspace/base/random.h>
#include <nullspace/datasets/simulation/null_space_projection.h>

namespace nullspace {

using internal::Progress;
using internal::RunRmrc;
using internal::TaskKinematics;

Dataset SimulateRmrc(const PlanarArm* arm, int dim, const Policy& policy,
                     const RmrcOptions& options, RmrcTrace* trace) {
  internal::CheckSimulationOptions("rmrc", dim, policy, options.trajectories,
                                   options.steps, options.dt, options.start_low,
                                   options.start_high, options.noise);
  if (arm != nullptr && arm->links() != dim) {
    throw InputError("rmrc: the arm has " + std::to_string(arm->links()) +
                     " joints but the state has " + std::to_string(dim) +
                     " dimensions");
  }
  internal::CheckRmrcWeight(options.weight, dim);
  if (!(options.max_speed >= 0) || !(options.tracking_gain >= 0) ||
      !std::isfinite(options.target_speed)) {
    throw InputError(
        "rmrc: max_speed, tracking_gain must be ≥ 0 and "
        "target_speed finite");
  }
  internal::PlanarTaskKinematics kinematics(options.schedule, arm, dim);
  const int64_t total =
      static_cast<int64_t>(options.trajectories) * options.steps;
  return internal::RunRmrc(
      &kinematics, policy, options,
      internal::AllocateDataset(dim, total, policy.has_potential()), trace);
}

namespace internal {

Dataset RunRmrc(TaskKinematics* kinematics, const Policy& policy,
                const RmrcOptions& options, Dataset data, RmrcTrace* trace) {
  const int dim = data.dim;
  const bool weighted = options.weight.size() > 0;
  Random rng(options.seed);
  Random noise_rng(NoiseSeed(options.seed));
  const int64_t total =
      static_cast<int64_t>(options.trajectories) * options.steps;
  if (trace != nullptr) {
    trace->constraint.assign(static_cast<size_t>(total), 0);
    trace->rank.assign(static_cast<size_t>(total), 0);
    trace->task_error.setZero(total);
    trace->u_task.setZero(total, dim);
  }

  NullSpaceProjection projector;
  Eigen::MatrixXd base_jacobian, jacobian;
  Eigen::VectorXd position, target, velocity, command, u_task(dim), u;
  int64_t n = 0;
  Progress progress(options.progress_label, total, "samples");
  for (int traj = 0; traj < options.trajectories; ++traj) {
    progress.Set(n);
    Eigen::VectorXd x =
        rng.UniformVector(options.start_low, options.start_high);
    kinematics->Start(&rng);
    bool restart_target = true;
    for (int step = 0; step < options.steps; ++step, ++n) {
      const double t = step * options.dt;
      kinematics->SetState(t, x);
      kinematics->Jacobian(&base_jacobian);
      jacobian = kinematics->SelectRows(base_jacobian);
      if (weighted) {
        projector.ComputeWeighted(jacobian, options.weight,
                                  options.rank_tolerance);
      } else {
        projector.Compute(jacobian, options.rank_tolerance);
      }
      const Eigen::VectorXd a = policy.Action(x);
      internal::CheckFinite(a, "the policy's action", traj, step);
      const Eigen::VectorXd u_null = projector.projection() * a;
      u_task.setZero();
      double task_error = 0;
      if (options.tracking && kinematics->rows() > 0) {
        kinematics->Position(&position);
        if (restart_target) {
          target = position;
          velocity = kinematics->TargetVelocity(options.target_speed, &rng);
          restart_target = false;
        }
        command = kinematics->SelectTask(
            velocity + options.tracking_gain *
                           kinematics->FeedbackPart(target - position));
        u_task.noalias() =
            projector.DampedPseudoInverse(options.singularity_damping) *
            command;
        if (trace != nullptr) {
          task_error = kinematics->SelectTask(target - position).norm();
        }
      }
      u = u_null;
      if (options.noise > 0) {
        for (int i = 0; i < dim; ++i)
          u[i] += options.noise * noise_rng.Normal();
      }
      internal::StoreSample(n, traj, t, x, u, projector.projection(), a, policy,
                            &data);
      if (data.has_constraint()) {
        data.constraint[static_cast<size_t>(n)] = kinematics->index();
      }
      if (trace != nullptr) {
        trace->constraint[static_cast<size_t>(n)] = kinematics->index();
        trace->rank[static_cast<size_t>(n)] = projector.rank();
        trace->task_error[n] = task_error;
        trace->u_task.row(n) = u_task.transpose();
      }
      Eigen::VectorXd xdot = u_task + u_null;
      if (options.max_speed > 0 && xdot.norm() > options.max_speed) {
        xdot *= options.max_speed / xdot.norm();
      }
      x += options.dt * xdot;
      internal::CheckFinite(x, kinematics->state_name(), traj, step);
      if (options.tracking && !restart_target) target += options.dt * velocity;
      if (kinematics->Advance(options.dt, &rng)) restart_target = true;
    }
  }
  progress.Set(n);
  return data;
}

}  // namespace internal

}  // namespace nullspace
