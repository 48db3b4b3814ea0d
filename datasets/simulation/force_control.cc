#include "datasets/simulation/force_control.h"

#include <glog/logging.h>

#include <Eigen/Cholesky>
#include <cmath>

#include "base/argument_check.h"
#include "base/progress.h"
#include "datasets/simulation/planar_task_kinematics.h"
#include "datasets/simulation/simulation_util.h"
#include "datasets/simulation/task_kinematics.h"
#include <nullspace/base/error.h>
#include <nullspace/base/random.h>
#include <nullspace/datasets/simulation/constraint_schedule.h>
#include <nullspace/datasets/simulation/null_space_projection.h>
#include <nullspace/datasets/simulation/rmrc_simulation.h>

namespace nullspace {

using internal::Progress;
using internal::RequireArgument;
using internal::RunForceControl;
using internal::TaskKinematics;

const char* ForceWeightingName(ForceWeighting weighting) {
  return weighting == ForceWeighting::kRac ? "rac" : "osf";
}

ForceWeighting ParseForceWeighting(const std::string& name) {
  if (name == "rac") return ForceWeighting::kRac;
  if (name == "osf") return ForceWeighting::kOperationalSpace;
  throw InputError("unknown force-control weighting '" + name +
                   "' (expected rac or osf)");
}

ForceCommand ComputeForceCommand(const Eigen::MatrixXd& mass,
                                 const Eigen::VectorXd& forces,
                                 const Eigen::MatrixXd& constraint,
                                 const Eigen::VectorXd& target,
                                 ForceWeighting weighting,
                                 double rank_tolerance,
                                 double singularity_damping) {
  const int n = static_cast<int>(mass.rows());
  RequireArgument(mass.cols() == n && forces.size() == n &&
                      constraint.cols() == n &&
                      constraint.rows() == target.size(),
                  "ComputeForceCommand: M must be n×n, F n, A k×n and the "
                  "target k");
  const Eigen::LLT<Eigen::MatrixXd> llt(mass);
  RequireArgument(llt.info() == Eigen::Success,
                  "ComputeForceCommand: M is not positive definite");
  const Eigen::MatrixXd identity = Eigen::MatrixXd::Identity(n, n);
  const Eigen::MatrixXd mass_inverse = llt.solve(identity);
  const Eigen::MatrixXd jacobian = constraint * mass_inverse;  // A M⁻¹
  NullSpaceProjection projector;
  if (weighting == ForceWeighting::kRac) {
    // W = M⁻², W⁻¹ = M·M: G = M.
    projector.ComputeWithFactor(jacobian, mass, mass_inverse, rank_tolerance);
  } else {
    // W = M⁻¹, W⁻¹ = M = L Lᵀ: G = L.
    const Eigen::MatrixXd lower = llt.matrixL();
    const Eigen::MatrixXd lower_inverse = llt.matrixL().solve(identity);
    projector.ComputeWithFactor(jacobian, lower, lower_inverse, rank_tolerance);
  }
  ForceCommand command;
  command.task_torque = projector.DampedPseudoInverse(singularity_damping) *
                        (target - jacobian * forces);
  command.projection = projector.projection();
  command.mass_inverse = mass_inverse;
  command.rank = projector.rank();
  return command;
}

Dataset SimulateForceControl(const PlanarArm& arm, const Policy& policy,
                             const RmrcOptions& shared,
                             const ForceControlOptions& options,
                             ForceTrace* trace) {
  const int dim = arm.links();
  internal::CheckSimulationOptions(
      "force control", dim, policy, shared.trajectories, shared.steps,
      shared.dt, shared.start_low, shared.start_high, shared.noise);
  if (options.substeps < 1) {
    throw InputError("force control: need at least one substep per sample");
  }
  if (!(options.stiffness >= 0) || !(options.task_damping >= 0) ||
      !std::isfinite(options.stiffness) ||
      !std::isfinite(options.task_damping)) {
    throw InputError("force control: stiffness and damping must be ≥ 0");
  }
  const ArmDynamics dynamics(arm, options.mass_model);
  internal::PlanarTaskKinematics kinematics(shared.schedule, &dynamics.arm(),
                                            dim, &dynamics);
  const int64_t total =
      static_cast<int64_t>(shared.trajectories) * shared.steps;
  return internal::RunForceControl(
      &kinematics, policy, shared, options, options.substeps,
      internal::AllocateDataset(dim, total, policy.has_potential()), trace);
}

namespace internal {
namespace {

// The closed loop of one trajectory segment.
class ForceLoop {
 public:
  ForceLoop(TaskKinematics* kinematics, const Policy& policy,
            const ForceControlOptions& options, double rank_tolerance,
            double singularity_damping, bool diagnostics)
      : kinematics_(kinematics),
        policy_(policy),
        options_(options),
        rank_tolerance_(rank_tolerance),
        singularity_damping_(singularity_damping),
        diagnostics_(diagnostics) {}

  // Starts a target at the current task position, moving with `velocity`.
  void StartTarget(double t, const Eigen::VectorXd& q,
                   const Eigen::VectorXd& velocity) {
    kinematics_->SetState(t, q);
    kinematics_->Position(&origin_);
    velocity_ = velocity;
    start_ = t;
  }

  struct State {
    ForceCommand command;
    Eigen::VectorXd action, acceleration;
    double task_error = 0, residual = 0;  // with diagnostics only
  };

  State Evaluate(double t, const Eigen::VectorXd& q,
                 const Eigen::VectorXd& qdot) {
    kinematics_->SetState(t, q);
    Eigen::MatrixXd base_jacobian;
    kinematics_->Jacobian(&base_jacobian);
    const Eigen::MatrixXd constraint = kinematics_->SelectRows(base_jacobian);
    Eigen::VectorXd target = Eigen::VectorXd::Zero(constraint.rows());
    State state;
    if (kinematics_->rows() > 0) {
      Eigen::VectorXd position, bias;
      kinematics_->Position(&position);
      kinematics_->Bias(qdot, &bias);
      const Eigen::VectorXd goal = origin_ + (t - start_) * velocity_;
      const Eigen::VectorXd error = kinematics_->FeedbackPart(goal - position);
      const Eigen::VectorXd rate_error = velocity_ - base_jacobian * qdot;
      const Eigen::VectorXd wanted =
          options_.stiffness * error + options_.task_damping * rate_error;
      target = kinematics_->SelectTask(wanted - bias);
      if (diagnostics_)
        state.task_error = kinematics_->SelectTask(error).norm();
    }
    Eigen::MatrixXd mass;
    Eigen::VectorXd forces;
    kinematics_->MassAndPassiveForces(qdot, &mass, &forces);
    forces = -forces;
    state.command = ComputeForceCommand(mass, forces, constraint, target,
                                        options_.weighting, rank_tolerance_,
                                        singularity_damping_);
    state.action = policy_.Action(q);
    const Eigen::VectorXd tau =
        state.command.task_torque + state.command.projection * state.action;
    state.acceleration = state.command.mass_inverse * (tau + forces);
    if (diagnostics_ && constraint.rows() > 0) {
      state.residual = (constraint * state.acceleration - target).norm();
    }
    return state;
  }

 private:
  TaskKinematics* kinematics_;
  const Policy& policy_;
  const ForceControlOptions& options_;
  double rank_tolerance_;
  double singularity_damping_;
  bool diagnostics_;
  Eigen::VectorXd origin_, velocity_;
  double start_ = 0;
};

}  // namespace

Dataset RunForceControl(TaskKinematics* kinematics, const Policy& policy,
                        const RmrcOptions& shared,
                        const ForceControlOptions& options, int substeps,
                        Dataset data, ForceTrace* trace) {
  const int dim = data.dim;
  Random rng(shared.seed);
  Random noise_rng(NoiseSeed(shared.seed));
  const int64_t total =
      static_cast<int64_t>(shared.trajectories) * shared.steps;
  if (trace != nullptr) {
    trace->qdot.setZero(total, dim);
    trace->task_error.setZero(total);
    trace->constraint_residual.setZero(total);
  }
  ForceLoop loop(kinematics, policy, options, shared.rank_tolerance,
                 shared.singularity_damping, trace != nullptr);
  const ArmDynamics::AccelerationFunction closed_loop =
      [&loop](double t, const Eigen::VectorXd& q, const Eigen::VectorXd& qd) {
        return loop.Evaluate(t, q, qd).acceleration;
      };
  const double h = shared.dt / substeps;
  int64_t n = 0;
  Progress progress(shared.progress_label, total, "samples");
  for (int traj = 0; traj < shared.trajectories; ++traj) {
    progress.Set(n);
    Eigen::VectorXd q = rng.UniformVector(shared.start_low, shared.start_high);
    Eigen::VectorXd qdot = Eigen::VectorXd::Zero(dim);
    kinematics->Start(&rng);
    auto start_target = [&](double t) {
      const int k = kinematics->rows();
      Eigen::VectorXd velocity = Eigen::VectorXd::Zero(k);
      if (shared.tracking && k > 0) {
        velocity = kinematics->TargetVelocity(shared.target_speed, &rng);
      }
      loop.StartTarget(t, q, velocity);
    };
    start_target(0.0);
    for (int step = 0; step < shared.steps; ++step, ++n) {
      const double t = step * shared.dt;
      const ForceLoop::State state = loop.Evaluate(t, q, qdot);
      internal::CheckFinite(state.action, "the policy's action", traj, step);
      const Eigen::VectorXd u = internal::ObservedAction(
          state.command.projection, state.action, shared.noise, &noise_rng);
      internal::StoreSample(n, traj, t, q, u, state.command.projection,
                            state.action, policy, &data);
      if (data.has_constraint()) {
        data.constraint[static_cast<size_t>(n)] = kinematics->index();
      }
      if (trace != nullptr) {
        trace->qdot.row(n) = qdot.transpose();
        trace->task_error[n] = state.task_error;
        trace->constraint_residual[n] = state.residual;
      }
      internal::Rk4Substeps(closed_loop, t, h, substeps, traj, step, &q, &qdot);
      if (kinematics->Advance(shared.dt, &rng)) start_target(t + shared.dt);
    }
  }
  progress.Set(n);
  return data;
}

}  // namespace internal
}  // namespace nullspace
