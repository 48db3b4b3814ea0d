// A full description of a simulated data set: the system (planar arm or a
// free point x ∈ R^D), the ground-truth policy, the controller and its
// constraints. `nullspace generate` fills one from its flags or from a YAML
// file (generate_spec_file.h); `GenerateFromSpec` runs it.
//
//   GenerateSpec spec;
//   spec.link_lengths = {1, 1, 1, 1, 1, 1, 1};
//   spec.policy.kind = PolicyKind::kSinusoidal;
//   spec.rmrc.schedule.kind = ScheduleKind::kSwitching;
//   Dataset data = GenerateFromSpec(spec);
#ifndef NULLSPACE_DATASETS_SIMULATION_GENERATE_SPEC_H_
#define NULLSPACE_DATASETS_SIMULATION_GENERATE_SPEC_H_

#include <Eigen/Core>
#include <memory>
#include <string>
#include <vector>

#include <nullspace/datasets/dataset.h>
#include <nullspace/datasets/robot/robot_source.h>
#include <nullspace/datasets/simulation/force_control.h>
#include <nullspace/datasets/simulation/policy.h>
#include <nullspace/datasets/simulation/rmrc_simulation.h>

namespace nullspace {

enum class PolicyKind {
  kQuadratic,
  kSinusoidal,
  kLinear,
  kLimitCycle,
  kRotational
};
const char* PolicyKindName(PolicyKind kind);  // "quadratic", "limit_cycle", …
PolicyKind ParsePolicyKind(const std::string& name);  // InputError

struct PolicySpec {
  // Which field (policy.h).
  PolicyKind kind = PolicyKind::kQuadratic;
  // Centre c (D entries); empty: the origin.
  Eigen::VectorXd centre;
  // Quadratic weights w (D entries); empty: ones.
  Eigen::VectorXd weights;
  // Sinusoidal amplitude A and frequency ω.
  double amplitude = 0.5;
  double frequency = 2.0;
  // Limit cycle radius r.
  double radius = 1.0;
  // Limit cycle and rotational field angular rate ω and contraction γ.
  double angular_rate = 1.0;
  double contraction = 1.0;
  // Linear field a = Bx + b: B (D×D; empty: −I) and b (empty: 0).
  Eigen::MatrixXd matrix;
  Eigen::VectorXd offset;
};

// Throws InputError when sizes do not match `dim` or values are invalid.
std::unique_ptr<Policy> MakePolicy(const PolicySpec& spec, int dim);

enum class ControlKind { kRmrc, kForce };
const char* ControlKindName(ControlKind kind);  // "rmrc", "force"
ControlKind ParseControlKind(const std::string& name);

struct GenerateSpec {
  // Link lengths of the planar arm (x = q ∈ R^links); empty: a free point.
  std::vector<double> link_lengths = {1.0, 1.0, 1.0};
  // A URDF robot instead of the planar arm (x = q ∈ R^dof; link_lengths
  // ignored; constraints are robot constraint names; the policy centre
  // defaults to the middle of the joint ranges and the start box to centre
  // ± 1 inside the limits). See datasets/robot/robot_simulation.h.
  RobotSource robot;
  // Dimension of the free point (link_lengths empty; constraints random:K
  // and none only).
  int dim = 2;
  // The ground-truth policy.
  PolicySpec policy;
  // Velocity (RMRC) or force control.
  ControlKind control = ControlKind::kRmrc;
  // RMRC options; also the trajectory counts, start box, schedule, tracking
  // and noise of force control. An empty start box means centre ± 1.
  RmrcOptions rmrc;
  // Force-control options beyond those shared with rmrc.
  ForceControlOptions force;
};

int SpecDimension(const GenerateSpec& spec);

// Throws InputError for an inconsistent spec. `trace` (RMRC control only;
// InputError for force control) receives the per-sample extras, e.g. the
// task commands for raw recording.
Dataset GenerateFromSpec(const GenerateSpec& spec, RmrcTrace* trace = nullptr);

}  // namespace nullspace

#endif  // NULLSPACE_DATASETS_SIMULATION_GENERATE_SPEC_H_
