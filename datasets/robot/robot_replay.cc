#include "datasets/robot/robot_replay.h"

#include <algorithm>
#include <cmath>

#include "base/error.h"
#include "datasets/null_space_projection.h"

namespace nullspace {

RobotReplay ReplayOnRobot(const RobotModel& robot, const JointPolicy& policy,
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
  const int tip = robot.tip_index();
  const int links = static_cast<int>(robot.links().size());
  Eigen::Vector3d start_tip;
  Eigen::Matrix3d rotation;
  robot.LinkPose(q, tip, &start_tip, &rotation);
  const double T = options.duration;
  // Minimum-jerk s(τ) = 10τ³ − 15τ⁴ + 6τ⁵ and its rate.
  const auto target = [&](double t, Eigen::Vector3d* p, Eigen::Vector3d* v) {
    const double tau = std::clamp(t / T, 0.0, 1.0);
    const double s = tau * tau * tau * (10 - 15 * tau + 6 * tau * tau);
    const double ds = 30 * tau * tau * (1 - tau) * (1 - tau) / T;
    *p = start_tip + s * options.hand_move;
    *v = ds * options.hand_move;
  };
  NullSpaceProjection projector;
  const auto rate = [&](double t, const Eigen::VectorXd& x) {
    Eigen::MatrixXd j;
    robot.Jacobian(x, tip, &j);
    const Eigen::MatrixXd jv = j.topRows(3);
    projector.Compute(jv);
    Eigen::Vector3d p, v, here;
    target(t, &p, &v);
    robot.LinkPose(x, tip, &here, &rotation);
    const Eigen::VectorXd a = policy(x);
    if (a.size() != dof || !a.allFinite()) {
      throw InputError("the policy's action is not finite during the replay");
    }
    return Eigen::VectorXd(projector.pseudo_inverse() *
                               (v + options.tracking_gain * (p - here)) +
                           projector.projection() * a);
  };
  RobotReplay replay;
  replay.t.resize(steps + 1);
  replay.q.resize(steps + 1, dof);
  replay.points.resize(steps + 1, 3 * links);
  replay.target.resize(steps + 1, 3);
  replay.task_error.resize(steps + 1);
  const double h = options.time_step;
  for (int k = 0; k <= steps; ++k) {
    const double t = k * h;
    replay.t[k] = t;
    replay.q.row(k) = q.transpose();
    for (int l = 0; l < links; ++l) {
      Eigen::Vector3d p;
      robot.LinkPose(q, l, &p, &rotation);
      replay.points.block<1, 3>(k, 3 * l) = p.transpose();
    }
    Eigen::Vector3d p, v;
    target(t, &p, &v);
    replay.target.row(k) = p.transpose();
    replay.task_error[k] =
        (p - replay.points.block<1, 3>(k, 3 * tip).transpose()).norm();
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
