#include "datasets/robot/robot_replay.h"

#include <algorithm>
#include <cmath>

#include <nullspace/base/error.h>
#include <nullspace/datasets/robot/robot_simulation.h>
#include <nullspace/datasets/simulation/arm_dynamics.h>
#include <nullspace/datasets/simulation/null_space_projection.h>

namespace nullspace {

namespace {

// The checked start configuration.
Eigen::VectorXd ReplayStart(const RobotModel& robot,
                            const RobotReplayOptions& options) {
  const int dof = robot.dof();
  Eigen::VectorXd q =
      options.start.size() == 0 ? robot.MidConfiguration() : options.start;
  if (q.size() != dof || !q.allFinite()) {
    throw InputError("the start configuration needs " + std::to_string(dof) +
                     " finite joint positions");
  }
  for (int i = 0; i < dof; ++i) {
    if (q[i] < robot.joints()[i].lower || q[i] > robot.joints()[i].upper) {
      throw InputError("the start of joint '" + robot.joints()[i].name +
                       "' is outside its limits");
    }
  }
  return q;
}

// The number of time steps, after checking the shared options.
int ReplaySteps(const RobotReplayOptions& options) {
  if (!(options.time_step > 0) || !(options.duration > 0) ||
      !std::isfinite(options.duration) || !options.hand_move.allFinite() ||
      !(options.tracking_gain >= 0)) {
    throw InputError(
        "the replay needs a positive step and duration, a finite hand move "
        "and a gain ≥ 0");
  }
  const int steps =
      static_cast<int>(std::llround(options.duration / options.time_step));
  if (steps < 1 || steps > 10000000) {
    throw InputError("the replay needs between 1 and 10⁷ steps");
  }
  return steps;
}

// p*(t) = p₀ + s(t/T) Δ with the minimum-jerk s(τ) = 10τ³ − 15τ⁴ + 6τ⁵,
// and its first two time derivatives.
struct MinimumJerkLine {
  Eigen::Vector3d start, move;
  double duration;
  void At(double t, Eigen::Vector3d* p, Eigen::Vector3d* v,
          Eigen::Vector3d* acceleration = nullptr) const {
    const double T = duration;
    const double tau = std::clamp(t / T, 0.0, 1.0);
    const double s = tau * tau * tau * (10 - 15 * tau + 6 * tau * tau);
    const double ds = 30 * tau * tau * (1 - tau) * (1 - tau) / T;
    *p = start + s * move;
    *v = ds * move;
    if (acceleration != nullptr) {
      *acceleration = 60 * tau * (1 - tau) * (1 - 2 * tau) / (T * T) * move;
    }
  }
};

RobotReplay AllocateReplay(const RobotModel& robot, int steps) {
  RobotReplay replay;
  replay.t.resize(steps + 1);
  replay.q.resize(steps + 1, robot.dof());
  replay.points.resize(steps + 1, 3 * static_cast<int>(robot.links().size()));
  replay.target.resize(steps + 1, 3);
  replay.task_error.resize(steps + 1);
  return replay;
}

// Row k: t, q, every link's origin, p*(t) and the tip's distance from it.
void RecordStep(const RobotModel& robot, const MinimumJerkLine& line, int k,
                double t, const Eigen::VectorXd& q, RobotReplay* replay) {
  const int tip = robot.tip_index();
  replay->t[k] = t;
  replay->q.row(k) = q.transpose();
  Eigen::Matrix3d rotation;
  for (int l = 0; l < static_cast<int>(robot.links().size()); ++l) {
    Eigen::Vector3d p;
    robot.LinkPose(q, l, &p, &rotation);
    replay->points.block<1, 3>(k, 3 * l) = p.transpose();
  }
  Eigen::Vector3d p, v;
  line.At(t, &p, &v);
  replay->target.row(k) = p.transpose();
  replay->task_error[k] =
      (p - replay->points.block<1, 3>(k, 3 * tip).transpose()).norm();
}

Eigen::VectorXd CheckedAction(const JointPolicy& policy,
                              const Eigen::VectorXd& q) {
  Eigen::VectorXd a = policy(q);
  if (a.size() != q.size() || !a.allFinite()) {
    throw InputError("the policy's action is not finite during the replay");
  }
  return a;
}

MinimumJerkLine LineFrom(const RobotModel& robot, const Eigen::VectorXd& q,
                         const RobotReplayOptions& options) {
  MinimumJerkLine line{Eigen::Vector3d::Zero(), options.hand_move,
                       options.duration};
  Eigen::Matrix3d rotation;
  robot.LinkPose(q, robot.tip_index(), &line.start, &rotation);
  return line;
}

}  // namespace

RobotReplay ReplayOnRobot(const RobotModel& robot, const JointPolicy& policy,
                          const RobotReplayOptions& options) {
  Eigen::VectorXd q = ReplayStart(robot, options);
  const int steps = ReplaySteps(options);
  const int tip = robot.tip_index();
  const MinimumJerkLine line = LineFrom(robot, q, options);
  NullSpaceProjection projector;
  Eigen::Matrix3d rotation;
  const auto rate = [&](double t, const Eigen::VectorXd& x) {
    Eigen::MatrixXd j;
    robot.Jacobian(x, tip, &j);
    const Eigen::MatrixXd jv = j.topRows(3);
    projector.Compute(jv);
    Eigen::Vector3d p, v, here;
    line.At(t, &p, &v);
    robot.LinkPose(x, tip, &here, &rotation);
    const Eigen::VectorXd a = CheckedAction(policy, x);
    return Eigen::VectorXd(projector.pseudo_inverse() *
                               (v + options.tracking_gain * (p - here)) +
                           projector.projection() * a);
  };
  RobotReplay replay = AllocateReplay(robot, steps);
  const double h = options.time_step;
  for (int k = 0; k <= steps; ++k) {
    const double t = k * h;
    RecordStep(robot, line, k, t, q, &replay);
    if (k == steps) break;
    const Eigen::VectorXd k1 = rate(t, q);
    const Eigen::VectorXd k2 = rate(t + h / 2, q + h / 2 * k1);
    const Eigen::VectorXd k3 = rate(t + h / 2, q + h / 2 * k2);
    const Eigen::VectorXd k4 = rate(t + h, q + h * k3);
    q += h / 6 * (k1 + 2 * k2 + 2 * k3 + k4);
    if (!q.allFinite()) {
      throw InputError("the replay diverged (reduce --time_step)");
    }
  }
  return replay;
}

RobotReplay ReplayForceOnRobot(const RobotModel& robot_in,
                               const JointPolicy& policy,
                               const RobotReplayOptions& options) {
  if (!robot_in.has_inertia()) {
    ThrowInputError(robot_in.source(),
                    "force control needs the links' inertias (<inertial>)");
  }
  Eigen::VectorXd q = ReplayStart(robot_in, options);
  const int steps = ReplaySteps(options);
  if (!(options.stiffness >= 0) || !(options.task_damping >= 0) ||
      !(options.friction >= 0) || !std::isfinite(options.stiffness) ||
      !std::isfinite(options.task_damping) ||
      !std::isfinite(options.friction) || !std::isfinite(options.gravity) ||
      options.substeps < 1) {
    throw InputError(
        "the force replay needs stiffness, damping and friction ≥ 0, a finite "
        "gravity and at least one sub-step");
  }
  RobotModel robot = robot_in;
  robot.SetGravity(Eigen::Vector3d(0, 0, -options.gravity));
  const int tip = robot.tip_index();
  const MinimumJerkLine line = LineFrom(robot, q, options);
  Eigen::Matrix3d rotation;
  const ArmDynamics::AccelerationFunction closed_loop =
      [&](double t, const Eigen::VectorXd& x, const Eigen::VectorXd& xdot) {
        Eigen::MatrixXd j;
        robot.Jacobian(x, tip, &j);
        const Eigen::MatrixXd jv = j.topRows(3);
        Eigen::Vector3d p, v, acceleration, here;
        line.At(t, &p, &v, &acceleration);
        robot.LinkPose(x, tip, &here, &rotation);
        const Eigen::Vector3d bias =
            robot.JacobianDotTimesVelocity(x, xdot, tip).head<3>();
        const Eigen::VectorXd target =
            acceleration + options.stiffness * (p - here) +
            options.task_damping * (v - jv * xdot) - bias;
        const Eigen::VectorXd forces =
            -(robot.CoriolisForces(x, xdot) + robot.GravityForces(x) +
              options.friction * xdot);
        const ForceCommand command = ComputeForceCommand(
            robot.MassMatrix(x), forces, jv, target, options.weighting);
        const Eigen::VectorXd tau =
            command.task_torque + command.projection * CheckedAction(policy, x);
        return Eigen::VectorXd(command.mass_inverse * (tau + forces));
      };
  const int substeps = StableForceSubsteps(
      robot, q, options.time_step, options.friction, options.stiffness,
      options.task_damping, options.substeps);
  const double h = options.time_step / substeps;
  Eigen::VectorXd qdot = Eigen::VectorXd::Zero(robot.dof());
  RobotReplay replay = AllocateReplay(robot, steps);
  for (int k = 0; k <= steps; ++k) {
    const double t = k * options.time_step;
    RecordStep(robot, line, k, t, q, &replay);
    if (k == steps) break;
    for (int s = 0; s < substeps; ++s) {
      ArmDynamics::Rk4Step(closed_loop, t + s * h, h, &q, &qdot);
    }
    if (!q.allFinite() || !qdot.allFinite()) {
      throw InputError("the force replay diverged (reduce --time_step)");
    }
  }
  return replay;
}

std::vector<std::string> RobotReplayColumns(const RobotModel& robot) {
  std::vector<std::string> columns = {"policy", "t"};
  for (int i = 1; i <= robot.dof(); ++i) {
    columns.push_back("q" + std::to_string(i));
  }
  for (size_t l = 0; l < robot.links().size(); ++l) {
    for (const char* axis : {"px", "py", "pz"}) {
      columns.push_back(axis + std::to_string(l));
    }
  }
  for (const char* c : {"target_x", "target_y", "target_z", "task_error"}) {
    columns.push_back(c);
  }
  return columns;
}

RowMatrix RobotReplayRows(const RobotReplay& replay, int policy_id) {
  const Eigen::Index n = replay.t.size();
  const Eigen::Index width =
      2 + replay.q.cols() + replay.points.cols() + replay.target.cols() + 1;
  RowMatrix rows(n, width);
  rows.col(0).setConstant(policy_id);
  rows.col(1) = replay.t;
  Eigen::Index c = 2;
  rows.middleCols(c, replay.q.cols()) = replay.q;
  c += replay.q.cols();
  rows.middleCols(c, replay.points.cols()) = replay.points;
  c += replay.points.cols();
  rows.middleCols(c, 3) = replay.target;
  c += 3;
  rows.col(c) = replay.task_error;
  return rows;
}

}  // namespace nullspace
