#include "datasets/robot/robot_simulation.h"

#include <Eigen/Cholesky>
#include <Eigen/Eigenvalues>
#include <algorithm>
#include <cmath>

#include "base/progress.h"
#include "datasets/simulation/simulation_util.h"
#include <nullspace/base/error.h>
#include <nullspace/base/random.h>
#include <nullspace/datasets/robot/robot_constraint.h>
#include <nullspace/datasets/simulation/arm_dynamics.h>
#include <nullspace/datasets/simulation/null_space_projection.h>

namespace nullspace {

std::vector<std::string> DefaultRobotConstraints() {
  return {"hand", "hand_orientation", "none"};
}

void RobotStartBox(const RobotModel& robot, const Eigen::VectorXd& centre,
                   Eigen::VectorXd* low, Eigen::VectorXd* high) {
  *low = centre.array() - 1.0;
  *high = centre.array() + 1.0;
  for (int i = 0; i < robot.dof(); ++i) {
    const RobotJoint& j = robot.joints()[i];
    if (!std::isfinite(j.lower)) continue;
    const double margin = 0.05 * (j.upper - j.lower);
    (*low)[i] = std::max((*low)[i], j.lower + margin);
    (*high)[i] = std::min((*high)[i], j.upper - margin);
    if ((*low)[i] > (*high)[i])
      (*low)[i] = (*high)[i] = 0.5 * (j.lower + j.upper);
  }
}

namespace {

// Which pool entry is active, and when it changes (fixed or switching).
class RobotSchedule {
 public:
  RobotSchedule(const ConstraintScheduleOptions& options,
                const RobotModel& robot)
      : options_(options) {
    if (options_.kind == ScheduleKind::kContinuous) {
      throw InputError(
          "a robot's constraint schedule must be fixed or switching (the "
          "continuous one turns its task row, which a constraint index "
          "cannot record)");
    }
    if (!(options_.switch_rate >= 0) || !std::isfinite(options_.switch_rate)) {
      throw InputError("the switch rate must be finite and ≥ 0");
    }
    if (options_.constraints.empty()) {
      throw InputError("the constraint pool is empty");
    }
    pool_ = ParseRobotConstraints(options_.constraints, robot);
  }
  void Start(Random* rng) { Draw(rng); }
  bool Advance(double dt, Random* rng) {
    if (options_.kind != ScheduleKind::kSwitching) return false;
    if (rng->Uniform() >= 1.0 - std::exp(-options_.switch_rate * dt)) {
      return false;
    }
    Draw(rng);
    return true;
  }
  const RobotConstraint& constraint() const { return pool_[index_]; }
  int index() const { return index_; }

 private:
  void Draw(Random* rng) {
    index_ =
        static_cast<int>(rng->UniformInt(static_cast<int64_t>(pool_.size())));
  }
  ConstraintScheduleOptions options_;
  std::vector<RobotConstraint> pool_;
  int index_ = 0;
};

// 1 for the rows of c that are positions, 0 for orientation rows.
Eigen::VectorXd PositionMask(const RobotConstraint& c) {
  Eigen::VectorXd mask(c.rows());
  int row = 0;
  for (const RobotConstraint::Part& part : c.parts()) {
    for (const int r : part.rows) mask[row++] = r < 3 ? 1.0 : 0.0;
  }
  return mask;
}

// A random direction of the position rows at `speed`.
Eigen::VectorXd TargetVelocity(const RobotConstraint& c, double speed,
                               Random* rng) {
  const Eigen::VectorXd mask = PositionMask(c);
  Eigen::VectorXd v = rng->NormalVector(c.rows()).cwiseProduct(mask);
  if (v.norm() == 0) return v;
  return speed * v / v.norm();
}

void CheckRobotOptions(const RobotModel& robot, const Policy& policy,
                       const RmrcOptions& options, const char* what) {
  const int dim = robot.dof();
  internal::CheckSimulationOptions(what, dim, policy, options.trajectories,
                                   options.steps, options.dt, options.start_low,
                                   options.start_high, options.noise);
  for (int i = 0; i < dim; ++i) {
    const RobotJoint& j = robot.joints()[i];
    if (options.start_low[i] < j.lower || options.start_high[i] > j.upper) {
      throw InputError(std::string(what) + ": the start box of joint '" +
                       j.name + "' leaves its limits [" +
                       std::to_string(j.lower) + ", " +
                       std::to_string(j.upper) + "]");
    }
  }
}

Dataset Allocate(const RobotModel& robot, const Policy& policy,
                 const RmrcOptions& options) {
  const int64_t total =
      static_cast<int64_t>(options.trajectories) * options.steps;
  Dataset data =
      internal::AllocateDataset(robot.dof(), total, policy.has_potential());
  data.constraint.assign(static_cast<size_t>(total), 0);
  return data;
}

}  // namespace

Dataset SimulateRobotRmrc(const RobotModel& robot, const Policy& policy,
                          const RmrcOptions& options) {
  const int dim = robot.dof();
  CheckRobotOptions(robot, policy, options, "rmrc");
  const bool weighted = options.weight.size() > 0;
  if (weighted &&
      (options.weight.rows() != dim || options.weight.cols() != dim ||
       !options.weight.isApprox(options.weight.transpose(), 0) ||
       Eigen::LLT<Eigen::MatrixXd>(options.weight).info() != Eigen::Success)) {
    throw InputError(
        "rmrc: the weight W must be a symmetric positive definite " +
        std::to_string(dim) + "×" + std::to_string(dim) + " matrix");
  }
  RobotSchedule schedule(options.schedule, robot);
  Random rng(options.seed);
  Random noise_rng(NoiseSeed(options.seed));
  Dataset data = Allocate(robot, policy, options);
  NullSpaceProjection projector;
  Eigen::MatrixXd jacobian;
  Eigen::VectorXd position, target, velocity;
  int64_t n = 0;
  Progress progress(options.progress_label,
                    static_cast<int64_t>(options.trajectories) * options.steps,
                    "samples");
  for (int traj = 0; traj < options.trajectories; ++traj) {
    progress.Set(n);
    Eigen::VectorXd q =
        rng.UniformVector(options.start_low, options.start_high);
    schedule.Start(&rng);
    bool restart_target = true;
    for (int step = 0; step < options.steps; ++step, ++n) {
      const double t = step * options.dt;
      const RobotConstraint& c = schedule.constraint();
      c.Jacobian(robot, q, &jacobian);
      if (weighted) {
        projector.ComputeWeighted(jacobian, options.weight,
                                  options.rank_tolerance);
      } else {
        projector.Compute(jacobian, options.rank_tolerance);
      }
      const Eigen::VectorXd a = policy.Action(q);
      internal::CheckFinite(a, "the policy's action", traj, step);
      const Eigen::VectorXd u_null = projector.projection() * a;
      Eigen::VectorXd u_task = Eigen::VectorXd::Zero(dim);
      if (options.tracking && c.rows() > 0) {
        c.Position(robot, q, &position);
        if (restart_target) {
          target = position;
          velocity = TargetVelocity(c, options.target_speed, &rng);
          restart_target = false;
        }
        const Eigen::VectorXd command =
            velocity + options.tracking_gain *
                           (target - position).cwiseProduct(PositionMask(c));
        u_task = projector.DampedPseudoInverse(options.singularity_damping) *
                 command;
      }
      Eigen::VectorXd u = u_null;
      if (options.noise > 0) {
        for (int i = 0; i < dim; ++i)
          u[i] += options.noise * noise_rng.Normal();
      }
      internal::StoreSample(n, traj, t, q, u, projector.projection(), a, policy,
                            &data);
      data.constraint[static_cast<size_t>(n)] = schedule.index();
      Eigen::VectorXd qdot = u_task + u_null;
      if (options.max_speed > 0 && qdot.norm() > options.max_speed) {
        qdot *= options.max_speed / qdot.norm();
      }
      q += options.dt * qdot;
      internal::CheckFinite(q, "the joint positions", traj, step);
      if (options.tracking && !restart_target) target += options.dt * velocity;
      if (schedule.Advance(options.dt, &rng)) restart_target = true;
    }
  }
  progress.Set(n);
  return data;
}

int StableForceSubsteps(const RobotModel& robot, const Eigen::VectorXd& q,
                        double dt, double friction, double stiffness,
                        double task_damping, int substeps) {
  const double lightest =
      Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd>(robot.MassMatrix(q))
          .eigenvalues()
          .minCoeff();
  if (!(lightest > 0)) {
    ThrowInputError(robot.source(), "the mass matrix is not positive definite");
  }
  const double fastest = friction / lightest + std::sqrt(1.0 / lightest) +
                         task_damping + std::sqrt(stiffness);
  substeps = std::max(substeps, static_cast<int>(std::ceil(dt * fastest)));
  return std::min(substeps, 100000);
}

Dataset SimulateRobotForceControl(const RobotModel& robot_in,
                                  const Policy& policy,
                                  const RmrcOptions& shared,
                                  const ForceControlOptions& options) {
  const int dim = robot_in.dof();
  CheckRobotOptions(robot_in, policy, shared, "force control");
  if (!robot_in.has_inertia()) {
    ThrowInputError(robot_in.source(),
                    "force control needs the links' inertias (<inertial>)");
  }
  if (options.substeps < 1) {
    throw InputError("force control: need at least one substep per sample");
  }
  if (!(options.stiffness >= 0) || !(options.task_damping >= 0) ||
      !std::isfinite(options.stiffness) ||
      !std::isfinite(options.task_damping) ||
      !(options.mass_model.damping >= 0) ||
      !std::isfinite(options.mass_model.gravity)) {
    throw InputError(
        "force control: stiffness, damping and friction must be ≥ 0 and "
        "gravity finite");
  }
  RobotModel robot = robot_in;
  robot.SetGravity(Eigen::Vector3d(0, 0, -options.mass_model.gravity));
  RobotSchedule schedule(shared.schedule, robot);
  Random rng(shared.seed);
  Random noise_rng(NoiseSeed(shared.seed));
  Dataset data = Allocate(robot, policy, shared);
  Eigen::VectorXd origin, velocity;
  double start = 0;

  struct State {
    ForceCommand command;
    Eigen::VectorXd action, acceleration;
  };
  const auto evaluate = [&](double t, const Eigen::VectorXd& q,
                            const Eigen::VectorXd& qdot) {
    const RobotConstraint& c = schedule.constraint();
    Eigen::MatrixXd jacobian;
    c.Jacobian(robot, q, &jacobian);
    Eigen::VectorXd target = Eigen::VectorXd::Zero(c.rows());
    if (c.rows() > 0) {
      Eigen::VectorXd position, bias;
      c.Position(robot, q, &position);
      c.Bias(robot, q, qdot, &bias);
      const Eigen::VectorXd goal = origin + (t - start) * velocity;
      const Eigen::VectorXd error =
          (goal - position).cwiseProduct(PositionMask(c));
      const Eigen::VectorXd rate_error = velocity - jacobian * qdot;
      target =
          options.stiffness * error + options.task_damping * rate_error - bias;
    }
    const Eigen::MatrixXd mass = robot.MassMatrix(q);
    const Eigen::VectorXd forces =
        -(robot.CoriolisForces(q, qdot) + robot.GravityForces(q) +
          options.mass_model.damping * qdot);
    State state;
    state.command =
        ComputeForceCommand(mass, forces, jacobian, target, options.weighting,
                            shared.rank_tolerance, shared.singularity_damping);
    state.action = policy.Action(q);
    const Eigen::VectorXd tau =
        state.command.task_torque + state.command.projection * state.action;
    state.acceleration = state.command.mass_inverse * (tau + forces);
    return state;
  };
  const ArmDynamics::AccelerationFunction closed_loop =
      [&](double t, const Eigen::VectorXd& q, const Eigen::VectorXd& qd) {
        return evaluate(t, q, qd).acceleration;
      };
  const int substeps = StableForceSubsteps(
      robot, 0.5 * (shared.start_low + shared.start_high), shared.dt,
      options.mass_model.damping, options.stiffness, options.task_damping,
      options.substeps);
  const double h = shared.dt / substeps;
  int64_t n = 0;
  Progress progress(shared.progress_label,
                    static_cast<int64_t>(shared.trajectories) * shared.steps,
                    "samples");
  for (int traj = 0; traj < shared.trajectories; ++traj) {
    progress.Set(n);
    Eigen::VectorXd q = rng.UniformVector(shared.start_low, shared.start_high);
    Eigen::VectorXd qdot = Eigen::VectorXd::Zero(dim);
    schedule.Start(&rng);
    const auto start_target = [&](double t) {
      const RobotConstraint& c = schedule.constraint();
      c.Position(robot, q, &origin);
      velocity = Eigen::VectorXd::Zero(c.rows());
      if (shared.tracking && c.rows() > 0) {
        velocity = TargetVelocity(c, shared.target_speed, &rng);
      }
      start = t;
    };
    start_target(0.0);
    for (int step = 0; step < shared.steps; ++step, ++n) {
      const double t = step * shared.dt;
      const State state = evaluate(t, q, qdot);
      internal::CheckFinite(state.action, "the policy's action", traj, step);
      const Eigen::VectorXd u = internal::ObservedAction(
          state.command.projection, state.action, shared.noise, &noise_rng);
      internal::StoreSample(n, traj, t, q, u, state.command.projection,
                            state.action, policy, &data);
      data.constraint[static_cast<size_t>(n)] = schedule.index();
      internal::Rk4Substeps(closed_loop, t, h, substeps, traj, step, &q, &qdot);
      if (schedule.Advance(shared.dt, &rng)) start_target(t + shared.dt);
    }
  }
  progress.Set(n);
  return data;
}

}  // namespace nullspace
