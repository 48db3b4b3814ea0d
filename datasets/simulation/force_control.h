// Force-based control (seed eq. 4, Peters et al. 2005) of a planar arm:
//
//   τ = W^{-1/2}(A M⁻¹ W^{-1/2})⁺ (b − A M⁻¹ F) + N a,
//   N = W^{-1/2}(I − (A M⁻¹ W^{-1/2})⁺ A M⁻¹ W^{-1/2}) W^{1/2},
//
// for M q̈ = τ + F (F = −(h + g + D q̇), arm_dynamics.h) and task constraints
// A q̈ = b. The weight chooses the paradigm: resolved acceleration control
// (RAC, W = M⁻², N = M(I − A⁺A)M⁻¹) or the operational space formulation
// (W = M⁻¹, N = I − Aᵀ(AM⁻¹Aᵀ)⁻¹AM⁻¹). N is computed rank-revealingly
// (null_space_projection.h) with J = A M⁻¹, so A M⁻¹ N = 0: the null-space
// torque N a never disturbs the task. N is not symmetric. The task torque may
// use a damped inverse (λ = singularity_damping) so that it stays bounded at
// singularities; then A q̈ = b holds only approximately near them.
//
// `SimulateForceControl` integrates the closed loop with RK4 from random
// starts at rest, with the constraint schedule, tracking and noise options
// of RmrcOptions. The task of constraint c (rows p_c, selection S) is
// S(p̈_c − p̈*) = 0 with p̈* = K_p(p* − p_c) + K_d(ṗ* − ṗ_c), i.e.
// A = S J_c, b = S(p̈* − J̇_c q̇); p* is held (no tracking) or moves along a
// straight line. Samples record x = q, u = N a (+ noise), N, a and φ.
#ifndef NULLSPACE_DATASETS_SIMULATION_FORCE_CONTROL_H_
#define NULLSPACE_DATASETS_SIMULATION_FORCE_CONTROL_H_

#include <Eigen/Core>
#include <string>
#include <vector>

#include <nullspace/base/matrix.h>
#include <nullspace/datasets/dataset.h>
#include <nullspace/datasets/simulation/arm_dynamics.h>
#include <nullspace/datasets/simulation/policy.h>

namespace nullspace {

struct RmrcOptions;

enum class ForceWeighting { kRac, kOperationalSpace };
const char* ForceWeightingName(ForceWeighting weighting);     // "rac", "osf"
ForceWeighting ParseForceWeighting(const std::string& name);  // InputError

// The torque of seed eq. 4 at one state.
struct ForceCommand {
  Eigen::VectorXd task_torque;   // W^{-1/2}(AM⁻¹W^{-1/2})⁺(b − AM⁻¹F)
  Eigen::MatrixXd projection;    // N
  Eigen::MatrixXd mass_inverse;  // M⁻¹
  int rank = 0;                  // rank of A M⁻¹
};

// M symmetric positive definite (n×n), F (n), A (k×n), b (k).
ForceCommand ComputeForceCommand(const Eigen::MatrixXd& mass,
                                 const Eigen::VectorXd& forces,
                                 const Eigen::MatrixXd& constraint,
                                 const Eigen::VectorXd& target,
                                 ForceWeighting weighting,
                                 double rank_tolerance = 1e-10,
                                 double singularity_damping = 0);

struct ForceControlOptions {
  // RAC (W = M⁻²) or operational space (W = M⁻¹).
  ForceWeighting weighting = ForceWeighting::kRac;
  // Link masses, gravity and joint friction.
  ArmMassModel mass_model{{}, 0.0, 1.0};
  // Task-space stiffness K_p and damping K_d.
  double stiffness = 25.0;
  double task_damping = 10.0;
  // RK4 steps per sample interval dt.
  int substeps = 5;
};

// Per-sample diagnostics for tests.
struct ForceTrace {
  RowMatrix qdot;                // joint velocities
  VectorXd task_error;           // ‖S(p* − p_c)‖
  VectorXd constraint_residual;  // ‖A q̈ − b‖ at the sample
};

// `shared` gives trajectories, steps, dt, start box, schedule, tracking,
// target speed, noise, rank tolerance, singularity damping and seed (its
// weight, max_speed and tracking_gain are not used). Throws InputError for
// invalid options.
Dataset SimulateForceControl(const PlanarArm& arm, const Policy& policy,
                             const RmrcOptions& shared,
                             const ForceControlOptions& options,
                             ForceTrace* trace = nullptr);

}  // namespace nullspace

#endif  // NULLSPACE_DATASETS_SIMULATION_FORCE_CONTROL_H_
