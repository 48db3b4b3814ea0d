// Velocity-based control (resolved motion rate control, seed eq. 3):
//
//   ẋ = J⁺ ṙ* + N a(x),   J⁺ = W⁻¹Jᵀ(JW⁻¹Jᵀ)⁻¹,   N = I − J⁺J,
//
// integrated with Euler steps x_{t+1} = x_t + dt·ẋ_t from random starts.
// The task J is the active constraint of a `ConstraintSchedule`. Without
// tracking ṙ* = 0 (the task is held and x_{t+1} = x_t + dt·N a(x_t), seed
// eq. 8); with tracking the constraint's task point follows a straight line
// p*(t) = p₀ + v t at speed `target_speed` in a random direction, restarted
// at every switch, with ṙ* = S(v + K(p* − p)); the task command uses a damped
// inverse (λ = singularity_damping) so that it stays bounded at singularities.
//
// Every sample records x_t, the null-space part u_t = N_t a(x_t) (plus
// Gaussian noise of std `noise` when asked), N_t, a(x_t) and φ(x_t) when the
// policy has one; the task part J⁺ṙ* moves the state but is not part of u.
// The state is a planar arm's joint angles (`arm` given, dim = links) or any
// x ∈ R^dim with matrix constraints ("random:K", "none").
#ifndef NULLSPACE_DATASETS_SIMULATION_RMRC_SIMULATION_H_
#define NULLSPACE_DATASETS_SIMULATION_RMRC_SIMULATION_H_

#include <Eigen/Core>
#include <cstdint>
#include <string>
#include <vector>

#include <nullspace/base/matrix.h>
#include <nullspace/datasets/dataset.h>
#include <nullspace/datasets/simulation/constraint_schedule.h>
#include <nullspace/datasets/simulation/planar_arm.h>
#include <nullspace/datasets/simulation/policy.h>

namespace nullspace {

struct RmrcOptions {
  // Number of trajectories and samples per trajectory.
  int trajectories = 40;
  int steps = 40;
  // Time step of the Euler integration (and of the samples).
  double dt = 0.05;
  // Start states are uniform in the box [start_low, start_high] (dim entries).
  Eigen::VectorXd start_low, start_high;
  // Which constraints, and how they change.
  ConstraintScheduleOptions schedule;
  // Track a moving task-space target instead of holding the task.
  bool tracking = false;
  // Speed of the linear task-space target (tracking only).
  double target_speed = 0.2;
  // Feedback gain K on the task error (tracking only).
  double tracking_gain = 5.0;
  // Weight W of the pseudo-inverse (symmetric positive definite); empty: I.
  Eigen::MatrixXd weight;
  // When > 0, the motion's speed ‖ẋ‖ is clipped to this (the recorded u is
  // still N a); 0: no clipping.
  double max_speed = 0;
  // Standard deviation of Gaussian noise added to the recorded u.
  double noise = 0;
  // Relative singular-value threshold of the pseudo-inverse.
  double rank_tolerance = 1e-10;
  // Damping λ of the task command's inverse near singularities
  // (NullSpaceProjection::DampedPseudoInverse); N is always exact.
  double singularity_damping = 0.1;
  // Seed of the random numbers (starts, constraints, noise).
  uint64_t seed = 1;
  // Label of a progress line on standard error while simulating (drawn on
  // a terminal only, base/progress.h); empty: none.
  std::string progress_label;
};

// Extra per-sample quantities for tests and diagnostics.
struct RmrcTrace {
  std::vector<int> constraint;  // pool index of the active constraint
  std::vector<int> rank;        // rank of the task Jacobian
  VectorXd task_error;          // ‖S(p* − p)‖ (tracking; else 0)
  RowMatrix u_task;             // J⁺ṙ*
};

// Throws InputError for invalid options (sizes, non-positive dt, …).
Dataset SimulateRmrc(const PlanarArm* arm, int dim, const Policy& policy,
                     const RmrcOptions& options, RmrcTrace* trace = nullptr);

}  // namespace nullspace

#endif  // NULLSPACE_DATASETS_SIMULATION_RMRC_SIMULATION_H_
