#include "datasets/simulation/policy_replay.h"

#include <glog/logging.h>

#include <Eigen/Cholesky>
#include <cmath>
#include <utility>

#include <nullspace/base/error.h>
#include <nullspace/datasets/simulation/null_space_projection.h>

namespace nullspace {

FunctionPolicy::FunctionPolicy(int dim, ActionFunction action,
                               PotentialFunction potential,
                               std::string description)
    : dim_(dim),
      action_(std::move(action)),
      potential_(std::move(potential)),
      description_(std::move(description)) {
  CHECK(action_);
}

Eigen::VectorXd FunctionPolicy::Action(const Eigen::VectorXd& x) const {
  CHECK_EQ(x.size(), dim_);
  Eigen::VectorXd a(dim_);
  action_(x.data(), a.data());
  return a;
}

double FunctionPolicy::Potential(const Eigen::VectorXd& x) const {
  CHECK(potential_);
  CHECK_EQ(x.size(), dim_);
  return potential_(x.data());
}

namespace {

// The hand's straight line with a minimum-jerk profile.
class LineTarget {
 public:
  LineTarget(Eigen::Vector2d start, Eigen::Vector2d displacement,
             double duration)
      : start_(std::move(start)),
        displacement_(std::move(displacement)),
        duration_(duration) {}

  // p*, ṗ*, p̈* at time t (held at the end after T).
  void At(double t, Eigen::Vector2d* p, Eigen::Vector2d* v,
          Eigen::Vector2d* acc) const {
    const double tau = std::min(std::max(t / duration_, 0.0), 1.0);
    const double s = tau * tau * tau * (10.0 - 15.0 * tau + 6.0 * tau * tau);
    const double ds = 30.0 * tau * tau * (1.0 - tau) * (1.0 - tau);
    const double dds = 60.0 * tau * (1.0 - 3.0 * tau + 2.0 * tau * tau);
    *p = start_ + s * displacement_;
    *v = (ds / duration_) * displacement_;
    *acc = (dds / (duration_ * duration_)) * displacement_;
  }

 private:
  Eigen::Vector2d start_, displacement_;
  double duration_;
};

void CheckReplayOptions(const PlanarArm& arm, const Policy& policy,
                        const ReplayOptions& options, const char* what) {
  const int n = arm.links();
  const std::string where = std::string("simulate (") + what + ")";
  if (policy.dim() != n) {
    throw InputError(where + ": the policy has dimension " +
                     std::to_string(policy.dim()) + " but the arm has " +
                     std::to_string(n) + " joints");
  }
  if (options.start.size() != n || !options.start.allFinite()) {
    throw InputError(where + ": the start needs " + std::to_string(n) +
                     " finite joint angles, got " +
                     std::to_string(options.start.size()));
  }
  if (!options.hand_displacement.allFinite()) {
    throw InputError(where + ": the hand displacement must be finite");
  }
  if (!(options.duration > 0.0 && options.duration <= 1e4) ||
      !(options.time_step > 0.0) ||
      !(options.duration / options.time_step <= 1e7)) {
    throw InputError(where +
                     ": need 0 < duration <= 1e4 s and 0 < time step, with "
                     "at most 1e7 steps");
  }
  if (options.weight.size() > 0 &&
      (options.weight.rows() != n || options.weight.cols() != n)) {
    throw InputError(where + ": the weight W must be " + std::to_string(n) +
                     "×" + std::to_string(n));
  }
}

// The straight line must stay inside the arm's reach (at most 99.9% of the
// summed link lengths from the base), or no joint motion can track it.
void CheckReach(const PlanarArm& arm, const Eigen::Vector2d& start,
                const Eigen::Vector2d& displacement, const char* what) {
  double reach = 0;
  for (double length : arm.lengths()) reach += length;
  for (int i = 0; i <= 100; ++i) {
    const Eigen::Vector2d p = start + (i / 100.0) * displacement;
    if (p.norm() > 0.999 * reach) {
      throw InputError(std::string("simulate (") + what +
                       "): the hand's line leaves the arm's reach (|p| = " +
                       std::to_string(p.norm()) + " of " +
                       std::to_string(reach) +
                       "); choose another start or displacement");
    }
  }
}

}  // namespace

int ReplaySteps(const ReplayOptions& options) {
  return std::max(
      1, static_cast<int>(std::lround(options.duration / options.time_step)));
}

namespace {

ReplayTrajectory Allocate(const std::string& task, int links, int steps) {
  ReplayTrajectory r;
  r.task = task;
  r.t.resize(steps + 1);
  r.q.resize(steps + 1, links);
  r.qdot.resize(steps + 1, links);
  r.points.resize(steps + 1, 2 * (links + 1));
  r.target.resize(steps + 1, 2);
  r.task_error.resize(steps + 1);
  r.null_action.resize(steps + 1, links);
  return r;
}

void Record(const PlanarArm& arm, int k, double t, const Eigen::VectorXd& q,
            const Eigen::VectorXd& qdot, const Eigen::Vector2d& target,
            const Eigen::VectorXd& null_action, const char* what,
            ReplayTrajectory* r) {
  if (!q.allFinite() || !qdot.allFinite() || !null_action.allFinite()) {
    throw InputError(std::string("simulate (") + what +
                     "): the motion is no longer finite at t = " +
                     std::to_string(t) + " s (is the policy bounded?)");
  }
  const ArmPose pose = arm.Compute(q);
  r->t(k) = t;
  r->q.row(k) = q.transpose();
  r->qdot.row(k) = qdot.transpose();
  for (int j = 0; j <= arm.links(); ++j) {
    r->points(k, 2 * j) = pose.points(j, 0);
    r->points(k, 2 * j + 1) = pose.points(j, 1);
  }
  r->target.row(k) = target.transpose();
  r->task_error(k) = (arm.Position(pose, arm.Hand()) - target).norm();
  r->null_action.row(k) = null_action.transpose();
}

[[noreturn]] void ThrowSingular(const char* what, double t) {
  throw InputError(
      std::string("simulate (") + what +
      "): the hand Jacobian is singular at t = " + std::to_string(t) +
      " s (the line leaves the arm's dexterous reach; choose "
      "another start or displacement)");
}

}  // namespace

ReplayTrajectory ReplayRmrcTracking(const PlanarArm& arm, const Policy& policy,
                                    const ReplayOptions& options) {
  const char* what = "rmrc";
  CheckReplayOptions(arm, policy, options, what);
  const int n = arm.links();
  const int steps = ReplaySteps(options);
  const double h = options.duration / steps;
  const Eigen::Vector2d start =
      arm.Position(arm.Compute(options.start), arm.Hand());
  CheckReach(arm, start, options.hand_displacement, what);
  const LineTarget line(start, options.hand_displacement, options.duration);

  Eigen::MatrixXd jacobian(2, n);
  NullSpaceProjection projector;
  // q̇ = J⁺(ṗ* + K(p* − p)) + N a; also returns N a.
  auto velocity = [&](double t, const Eigen::VectorXd& q,
                      Eigen::VectorXd* null_action) {
    const ArmPose pose = arm.Compute(q);
    arm.PositionJacobian(pose, arm.Hand(), &jacobian);
    if (options.weight.size() > 0) {
      projector.ComputeWeighted(jacobian, options.weight,
                                options.rank_tolerance);
    } else {
      projector.Compute(jacobian, options.rank_tolerance);
    }
    if (projector.rank() < 2) ThrowSingular(what, t);
    Eigen::Vector2d p, v, acc;
    line.At(t, &p, &v, &acc);
    const Eigen::Vector2d error = p - arm.Position(pose, arm.Hand());
    *null_action = projector.projection() * policy.Action(q);
    return Eigen::VectorXd(projector.pseudo_inverse() *
                               (v + options.tracking_gain * error) +
                           *null_action);
  };

  ReplayTrajectory replay = Allocate("rmrc", n, steps);
  Eigen::VectorXd q = options.start, null_action(n), unused(n);
  for (int k = 0;; ++k) {
    const double t = k * h;
    const Eigen::VectorXd k1 = velocity(t, q, &null_action);
    Eigen::Vector2d p, v, acc;
    line.At(t, &p, &v, &acc);
    Record(arm, k, t, q, k1, p, null_action, what, &replay);
    if (k == steps) break;
    const Eigen::VectorXd k2 = velocity(t + 0.5 * h, q + 0.5 * h * k1, &unused);
    const Eigen::VectorXd k3 = velocity(t + 0.5 * h, q + 0.5 * h * k2, &unused);
    const Eigen::VectorXd k4 = velocity(t + h, q + h * k3, &unused);
    q += (h / 6.0) * (k1 + 2.0 * k2 + 2.0 * k3 + k4);
    if (options.on_step) options.on_step();
  }
  return replay;
}

ReplayTrajectory ReplayForceTracking(const PlanarArm& arm, const Policy& policy,
                                     const ReplayOptions& options) {
  const char* what = "force";
  CheckReplayOptions(arm, policy, options, what);
  const int n = arm.links();
  const int steps = ReplaySteps(options);
  const double h = options.duration / steps;
  const ArmDynamics dynamics(arm, options.force.mass_model);
  const Eigen::Vector2d start =
      arm.Position(arm.Compute(options.start), arm.Hand());
  CheckReach(arm, start, options.hand_displacement, what);
  const LineTarget line(start, options.hand_displacement, options.duration);

  Eigen::MatrixXd jacobian(2, n);
  // q̈ of the closed loop of seed eq. 4; also returns the torque N a.
  auto acceleration = [&](double t, const Eigen::VectorXd& q,
                          const Eigen::VectorXd& qdot,
                          Eigen::VectorXd* null_torque) {
    const ArmPose pose = arm.Compute(q);
    arm.PositionJacobian(pose, arm.Hand(), &jacobian);
    Eigen::Vector2d p, v, acc;
    line.At(t, &p, &v, &acc);
    const Eigen::Vector2d error = p - arm.Position(pose, arm.Hand());
    const Eigen::Vector2d rate_error = v - jacobian * qdot;
    const Eigen::Vector2d bias = arm.PositionBias(pose, arm.Hand(), qdot);
    const Eigen::VectorXd target = acc + options.force.stiffness * error +
                                   options.force.task_damping * rate_error -
                                   bias;
    const Eigen::MatrixXd mass = dynamics.MassMatrix(pose);
    const Eigen::VectorXd forces = -dynamics.PassiveForces(pose, qdot);
    const ForceCommand command =
        ComputeForceCommand(mass, forces, jacobian, target,
                            options.force.weighting, options.rank_tolerance);
    if (command.rank < 2) ThrowSingular(what, t);
    *null_torque = command.projection * policy.Action(q);
    return Eigen::VectorXd(
        mass.llt().solve(command.task_torque + *null_torque + forces));
  };

  ReplayTrajectory replay = Allocate("force", n, steps);
  Eigen::VectorXd q = options.start, qdot = Eigen::VectorXd::Zero(n);
  Eigen::VectorXd null_torque(n), unused(n);
  for (int k = 0;; ++k) {
    const double t = k * h;
    const Eigen::VectorXd a1 = acceleration(t, q, qdot, &null_torque);
    Eigen::Vector2d p, v, acc;
    line.At(t, &p, &v, &acc);
    Record(arm, k, t, q, qdot, p, null_torque, what, &replay);
    if (k == steps) break;
    const Eigen::VectorXd v1 = qdot;
    const Eigen::VectorXd v2 = qdot + 0.5 * h * a1;
    const Eigen::VectorXd a2 =
        acceleration(t + 0.5 * h, q + 0.5 * h * v1, v2, &unused);
    const Eigen::VectorXd v3 = qdot + 0.5 * h * a2;
    const Eigen::VectorXd a3 =
        acceleration(t + 0.5 * h, q + 0.5 * h * v2, v3, &unused);
    const Eigen::VectorXd v4 = qdot + h * a3;
    const Eigen::VectorXd a4 = acceleration(t + h, q + h * v3, v4, &unused);
    q += (h / 6.0) * (v1 + 2.0 * v2 + 2.0 * v3 + v4);
    qdot += (h / 6.0) * (a1 + 2.0 * a2 + 2.0 * a3 + a4);
    if (options.on_step) options.on_step();
  }
  return replay;
}

ReplayComparison CompareReplays(const ReplayTrajectory& truth,
                                const ReplayTrajectory& learnt) {
  CHECK_EQ(truth.task, learnt.task);
  CHECK_EQ(truth.t.size(), learnt.t.size());
  CHECK_EQ(truth.q.cols(), learnt.q.cols());
  ReplayComparison c;
  c.joint_difference = (truth.q - learnt.q).rowwise().norm();
  const Eigen::Index samples = c.joint_difference.size();
  c.rms_joint_difference = std::sqrt(c.joint_difference.squaredNorm() /
                                     static_cast<double>(samples));
  c.max_joint_difference = c.joint_difference.maxCoeff();
  c.final_joint_difference = c.joint_difference(samples - 1);
  c.max_task_error_truth = truth.task_error.maxCoeff();
  c.max_task_error_learnt = learnt.task_error.maxCoeff();
  return c;
}

std::vector<std::string> ReplayColumns(int links) {
  std::vector<std::string> columns = {"policy", "t"};
  for (int j = 1; j <= links; ++j) columns.push_back("q" + std::to_string(j));
  for (int j = 1; j <= links; ++j) {
    columns.push_back("qdot" + std::to_string(j));
  }
  for (int j = 0; j <= links; ++j) {
    columns.push_back("px" + std::to_string(j));
    columns.push_back("py" + std::to_string(j));
  }
  columns.insert(columns.end(), {"target_x", "target_y", "task_error"});
  for (int j = 1; j <= links; ++j) columns.push_back("na" + std::to_string(j));
  return columns;
}

RowMatrix ReplayRows(const ReplayTrajectory& r, int policy_id) {
  const int links = static_cast<int>(r.q.cols());
  const Eigen::Index rows = r.t.size();
  RowMatrix out(rows, static_cast<Eigen::Index>(ReplayColumns(links).size()));
  out.col(0).setConstant(policy_id);
  out.col(1) = r.t;
  Eigen::Index c = 2;
  out.middleCols(c, links) = r.q;
  c += links;
  out.middleCols(c, links) = r.qdot;
  c += links;
  out.middleCols(c, 2 * (links + 1)) = r.points;
  c += 2 * (links + 1);
  out.middleCols(c, 2) = r.target;
  c += 2;
  out.col(c++) = r.task_error;
  out.middleCols(c, links) = r.null_action;
  return out;
}

}  // namespace nullspace
