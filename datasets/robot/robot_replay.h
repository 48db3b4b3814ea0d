// Replays a null-space policy on a URDF robot under a new task (the robot
// counterpart of policy_replay.h): the tip follows a straight line p*(t)
// with a minimum-jerk profile, in velocity control (RMRC)
//
//   q̇ = J⁺(ṗ*(t) + K (p*(t) − p(q))) + N(q) a(q),   hand constraint, W = I,
//
// or in force control (seed eq. 4 with the URDF's M, C, g; RAC or
// operational-space weighting, as `generate` with control: force)
//
//   b = p̈* + K_p(p* − p) + K_d(ṗ* − J q̇) − J̇q̇,  F = −(C q̇ + g + D q̇),
//   τ = W^{-1/2}(JM⁻¹W^{-1/2})⁺(b − JM⁻¹F) + N a(q),  M q̈ = τ + F,
//
// integrated with RK4. Used by `nullspace simulate --robot` to compare the
// true and the learnt policy and to draw the arm in 3-D.
//
//   RobotReplayOptions options;          // start: middle of the ranges
//   RobotReplay truth = ReplayOnRobot(robot, true_policy, options);
//   RobotReplay forced = ReplayForceOnRobot(robot, true_policy, options);
#ifndef NULLSPACE_DATASETS_ROBOT_ROBOT_REPLAY_H_
#define NULLSPACE_DATASETS_ROBOT_ROBOT_REPLAY_H_

#include <Eigen/Core>
#include <functional>
#include <string>
#include <vector>

#include <nullspace/base/matrix.h>
#include <nullspace/datasets/robot/robot_model.h>
#include <nullspace/datasets/simulation/force_control.h>

namespace nullspace {

using JointPolicy = std::function<Eigen::VectorXd(const Eigen::VectorXd& q)>;

struct RobotReplayOptions {
  // Start configuration (dof entries); empty: the middle of the ranges.
  Eigen::VectorXd start;
  // The tip's displacement over the motion (base frame, m).
  Eigen::Vector3d hand_move{-0.1, 0.1, -0.1};
  // Duration and RK4 step (also the sample interval).
  double duration = 2.0;
  double time_step = 0.01;
  // Feedback gain K on the tip error.
  double tracking_gain = 10.0;
  // Force control: the weighting, task-space stiffness K_p and damping K_d
  // on the tip, joint friction D and gravity (along −z of the base; 0 as in
  // `generate`'s default), and RK4 sub-steps per time step (raised to what
  // keeps the light distal links stable).
  ForceWeighting weighting = ForceWeighting::kRac;
  double stiffness = 100.0;
  double task_damping = 20.0;
  double friction = 1.0;
  double gravity = 0.0;
  int substeps = 1;
};

struct RobotReplay {
  VectorXd t;
  RowMatrix q;          // samples × dof
  RowMatrix points;     // samples × 3·links: every chain link's origin
  RowMatrix target;     // samples × 3: p*(t)
  VectorXd task_error;  // ‖p* − p‖
};

// Throws InputError for invalid options (start outside the limits, a
// non-positive step, …) or a policy that returns non-finite values.
RobotReplay ReplayOnRobot(const RobotModel& robot, const JointPolicy& policy,
                          const RobotReplayOptions& options);
// The same task in force control (starts at rest); the policy's action is a
// joint torque. Needs the URDF's inertias (InputError naming it otherwise).
RobotReplay ReplayForceOnRobot(const RobotModel& robot,
                               const JointPolicy& policy,
                               const RobotReplayOptions& options);

// Column names and rows for a CSV of replays: policy (the given id), t,
// q1…qn, px0,py0,pz0…(every link), target_x|y|z, task_error.
std::vector<std::string> RobotReplayColumns(const RobotModel& robot);
RowMatrix RobotReplayRows(const RobotReplay& replay, int policy_id);

}  // namespace nullspace

#endif  // NULLSPACE_DATASETS_ROBOT_ROBOT_REPLAY_H_
