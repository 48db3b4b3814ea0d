// Simulated demonstrations on a URDF robot: the planar arm's controllers
// (rmrc_simulation.h, force_control.h) with the robot's kinematics and
// dynamics and the robot's task constraints (robot_constraint.h).
//
//   RMRC:  q̇ = J⁺ṙ* + N a(q),  N = I − J⁺J (W = I or options.weight),
//          Euler steps; ṙ* = 0 (the task is held) or, with tracking, the
//          task's position rows follow a straight line at target_speed
//          (orientation rows are held).
//   force: M q̈ = τ − C q̇ − g − D q̇, τ = task torque + N a (seed eq. 4, RAC
//          or operational-space weighting), RK4 sub-steps.
//
// The constraint pool (options.schedule.constraints) holds robot constraint
// names; schedules `fixed` and `switching` (a robot's `continuous` task
// would need its rotating direction to recompute N, so it is refused).
// Starts are uniform in options.start_low…start_high, which must lie inside
// the joint limits. Every sample records q, u = N a (+ noise), N, a, φ, traj,
// t and `constraint`, the pool index of the active constraint — so that
// `projection: robot` with the same URDF and pool recomputes N (RMRC with
// W = I).
#ifndef NULLSPACE_DATASETS_ROBOT_ROBOT_SIMULATION_H_
#define NULLSPACE_DATASETS_ROBOT_ROBOT_SIMULATION_H_

#include <nullspace/datasets/dataset.h>
#include <nullspace/datasets/robot/robot_model.h>
#include <nullspace/datasets/simulation/force_control.h>
#include <nullspace/datasets/simulation/policy.h>
#include <nullspace/datasets/simulation/rmrc_simulation.h>

namespace nullspace {

// The constraint pool of a robot when none is given.
std::vector<std::string> DefaultRobotConstraints();

// A start box inside the joint limits: centre ± 1 rad (or m) clipped to the
// limits less 5 % of each joint's range.
void RobotStartBox(const RobotModel& robot, const Eigen::VectorXd& centre,
                   Eigen::VectorXd* low, Eigen::VectorXd* high);

// Throws InputError for invalid options (a start box outside the limits, an
// unknown constraint name, the continuous schedule, …).
Dataset SimulateRobotRmrc(const RobotModel& robot, const Policy& policy,
                          const RmrcOptions& options);

// options.mass_model's damping is the joint friction D (its masses and
// gravity are the planar arm's and are not used: the URDF's inertias and
// gravity (0, 0, −9.81) in the base frame are). Needs inertias.
Dataset SimulateRobotForceControl(const RobotModel& robot, const Policy& policy,
                                  const RmrcOptions& shared,
                                  const ForceControlOptions& options);

// RK4 sub-steps per interval dt of force control on the robot: at least
// `substeps`, and enough for |λ| h ≤ 1 on the fastest mode at q. RK4 is
// stable for |λ| h ≲ 2.8; the light distal links of a real arm (inertia
// ~10⁻³ kg m²) make friction D and the policy's stiffness fast modes,
// λ ≈ D/m and √(1/m) for the smallest eigenvalue m of M(q). InputError
// naming the URDF when M(q) is not positive definite.
int StableForceSubsteps(const RobotModel& robot, const Eigen::VectorXd& q,
                        double dt, double friction, double stiffness,
                        double task_damping, int substeps);

}  // namespace nullspace

#endif  // NULLSPACE_DATASETS_ROBOT_ROBOT_SIMULATION_H_
