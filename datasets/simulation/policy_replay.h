// Replaying a null-space policy on the arm under a new task: what a learnt
// policy is worth on the robot (seed Fig. 3 right, `nullspace simulate`).
//
// The hand of a planar arm tracks a straight task-space line p*(t) from its
// start position p₀ to p₀ + Δ, with a minimum-jerk time profile
// s(τ) = 10τ³ − 15τ⁴ + 6τ⁵ (τ = t/T, so it starts and ends at rest), while
// the null-space policy a(q) moves the redundant joints:
//
//   velocity control (RMRC, seed eq. 3):
//     q̇ = J⁺(ṗ* + K(p* − p(q))) + N a(q),  J⁺ = W⁻¹Jᵀ(JW⁻¹Jᵀ)⁻¹, N = I − J⁺J
//   force control (seed eq. 4, datasets/simulation/force_control.h):
//     A = J, b = p̈* + K_p(p* − p) + K_d(ṗ* − J q̇) − J̇q̇,
//     τ = W^{-1/2}(AM⁻¹W^{-1/2})⁺(b − AM⁻¹F) + N a(q)   (RAC or OSF)
//
// Both closed loops are integrated with the classical Runge-Kutta rule
// (RK4), so the hand stays on the line up to the integration error (below
// 1e-8 with the defaults) whatever the null-space policy does: the task is
// met by construction, and the joint trajectories show what the policy
// chose. Running the same task with the true and a learnt policy and
// comparing the joint trajectories (`CompareReplays`) measures the learnt
// policy by its behaviour.
//
//   PlanarArm arm({1, 1, 1});
//   ReplayOptions options;           // line, duration, gains
//   options.start = Eigen::Vector3d(0.2, 0.8, 0.8);  // q(0)
//   ReplayTrajectory truth = ReplayRmrcTracking(arm, true_policy, options);
//   ReplayTrajectory learnt = ReplayRmrcTracking(arm, learnt_policy, options);
//   ReplayComparison c = CompareReplays(truth, learnt);
//
// The learnt model enters as any `Policy` (datasets/simulation/policy.h):
// `PolicyFromModel(model_file.model)` wraps a PolicyModel's Evaluate and
// Potential (a template, so that datasets/ does not depend on models/).
#ifndef NULLSPACE_DATASETS_SIMULATION_POLICY_REPLAY_H_
#define NULLSPACE_DATASETS_SIMULATION_POLICY_REPLAY_H_

#include <Eigen/Core>
#include <functional>
#include <memory>
#include <string>
#include <utility>
#include <vector>

#include <nullspace/base/matrix.h>
#include <nullspace/datasets/simulation/arm_dynamics.h>
#include <nullspace/datasets/simulation/force_control.h>
#include <nullspace/datasets/simulation/planar_arm.h>
#include <nullspace/datasets/simulation/policy.h>

namespace nullspace {

// A policy given by functions of raw arrays, e.g. a learnt model's
// Evaluate and Potential.
class FunctionPolicy : public Policy {
 public:
  using ActionFunction = std::function<void(const double* x, double* a)>;
  using PotentialFunction = std::function<double(const double* x)>;
  // `potential` may be empty (then has_potential() is false).
  FunctionPolicy(int dim, ActionFunction action, PotentialFunction potential,
                 std::string description);

  int dim() const override { return dim_; }
  Eigen::VectorXd Action(const Eigen::VectorXd& x) const override;
  bool has_potential() const override { return bool(potential_); }
  double Potential(const Eigen::VectorXd& x) const override;
  std::string Describe() const override { return description_; }

 private:
  int dim_;
  ActionFunction action_;
  PotentialFunction potential_;
  std::string description_;
};

// A learnt model as a Policy: anything with dim(), Evaluate(const double*,
// double*), has_potential(), Potential(const double*) and type(), such as
// models/policy_model.h's PolicyModel. The policy shares the model.
template <typename Model>
FunctionPolicy PolicyFromModel(std::shared_ptr<const Model> model) {
  FunctionPolicy::PotentialFunction potential;
  if (model->has_potential()) {
    potential = [model](const double* x) { return model->Potential(x); };
  }
  return FunctionPolicy(
      model->dim(),
      [model](const double* x, double* a) { model->Evaluate(x, a); },
      std::move(potential), "learnt " + model->type());
}

struct ReplayOptions {
  // Start joint angles q(0) (one per link); the arm starts at rest.
  Eigen::VectorXd start;
  // The hand moves along the straight line from p(q(0)) to p(q(0)) + this.
  Eigen::Vector2d hand_displacement{-0.6, -0.5};
  // Duration T of the motion (s) and the RK4 step, which is also the
  // sample interval of the trajectory.
  double duration = 2.0;
  double time_step = 0.01;
  // RMRC: feedback gain K on the hand error (1/s).
  double tracking_gain = 10.0;
  // RMRC: weight W of the pseudo-inverse (symmetric positive definite);
  // empty: W = I.
  Eigen::MatrixXd weight;
  // Force control: paradigm, masses, friction, K_p and K_d
  // (ForceControlOptions::substeps is not used: the step is time_step).
  ForceControlOptions force;
  // Relative singular-value threshold of the pseudo-inverses.
  double rank_tolerance = 1e-10;
  // Called after every integration step (e.g. to advance a progress line);
  // may be empty.
  std::function<void()> on_step;
};

// One replay, sampled every time_step from t = 0 to T (steps + 1 rows).
struct ReplayTrajectory {
  std::string task;       // "rmrc" or "force"
  VectorXd t;             // times
  RowMatrix q;            // joint angles, one row per time
  RowMatrix qdot;         // joint velocities
  RowMatrix points;       // joint points (x0, y0, …, xn, yn): base … hand
  RowMatrix target;       // hand target p*(t) (x, y)
  VectorXd task_error;    // ‖p(q(t)) − p*(t)‖
  RowMatrix null_action;  // N a(q): the null-space part of q̇ (RMRC) or τ
};

// The number of integration steps of a replay: round(duration / time_step).
int ReplaySteps(const ReplayOptions& options);

// Both throw InputError for invalid options (start of the wrong size,
// non-positive duration or step, a policy of another dimension) and when
// the motion leaves the finite numbers or meets a singular task Jacobian
// (the line leaves the arm's reach).
ReplayTrajectory ReplayRmrcTracking(const PlanarArm& arm, const Policy& policy,
                                    const ReplayOptions& options);
ReplayTrajectory ReplayForceTracking(const PlanarArm& arm, const Policy& policy,
                                     const ReplayOptions& options);

struct ReplayComparison {
  // ‖q_truth(t) − q_learnt(t)‖ at every sample.
  VectorXd joint_difference;
  // Root mean square and maximum of joint_difference over time.
  double rms_joint_difference = 0;
  double max_joint_difference = 0;
  // Joint difference at the end of the motion.
  double final_joint_difference = 0;
  // Largest hand error of each replay.
  double max_task_error_truth = 0;
  double max_task_error_learnt = 0;
};

// The two replays must be of the same task and times (CHECKed).
ReplayComparison CompareReplays(const ReplayTrajectory& truth,
                                const ReplayTrajectory& learnt);

// The CSV columns of replay rows: a leading `policy` column holding the
// caller's id (simulate: 0 true, 1 learnt, 2 no null-space policy), then
// t, q1…qn, qdot1…qdotn, px0, py0 … pxn, pyn, target_x, target_y,
// task_error, na1…nan.
std::vector<std::string> ReplayColumns(int links);
RowMatrix ReplayRows(const ReplayTrajectory& replay, int policy_id);

}  // namespace nullspace

#endif  // NULLSPACE_DATASETS_SIMULATION_POLICY_REPLAY_H_
