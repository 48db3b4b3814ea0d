#include "datasets/simulation/generate_spec.h"

#include <cmath>

#include <nullspace/base/error.h>
#include <nullspace/datasets/robot/robot_model.h>
#include <nullspace/datasets/robot/robot_simulation.h>
#include <nullspace/datasets/simulation/planar_arm.h>

namespace nullspace {

const char* PolicyKindName(PolicyKind kind) {
  switch (kind) {
    case PolicyKind::kQuadratic:
      return "quadratic";
    case PolicyKind::kSinusoidal:
      return "sinusoidal";
    case PolicyKind::kLinear:
      return "linear";
    case PolicyKind::kLimitCycle:
      return "limit_cycle";
    case PolicyKind::kRotational:
      return "rotational";
  }
  return "?";
}

PolicyKind ParsePolicyKind(const std::string& name) {
  for (PolicyKind k :
       {PolicyKind::kQuadratic, PolicyKind::kSinusoidal, PolicyKind::kLinear,
        PolicyKind::kLimitCycle, PolicyKind::kRotational}) {
    if (name == PolicyKindName(k)) return k;
  }
  throw InputError("unknown policy '" + name +
                   "' (expected quadratic, sinusoidal, linear, limit_cycle or "
                   "rotational)");
}

const char* ControlKindName(ControlKind kind) {
  return kind == ControlKind::kRmrc ? "rmrc" : "force";
}

ControlKind ParseControlKind(const std::string& name) {
  if (name == "rmrc") return ControlKind::kRmrc;
  if (name == "force") return ControlKind::kForce;
  throw InputError("unknown control '" + name + "' (expected rmrc or force)");
}

namespace {

Eigen::VectorXd SizedOr(const Eigen::VectorXd& v, int dim, double fill,
                        const char* what) {
  if (v.size() == 0) return Eigen::VectorXd::Constant(dim, fill);
  if (v.size() != dim) {
    throw InputError(std::string("policy ") + what + " has " +
                     std::to_string(v.size()) + " entries but the state has " +
                     std::to_string(dim) + " dimensions");
  }
  if (!v.allFinite()) {
    throw InputError(std::string("policy ") + what + " must be finite");
  }
  return v;
}

void CheckFiniteValue(double v, const char* what) {
  if (!std::isfinite(v)) {
    throw InputError(std::string("policy ") + what + " must be finite");
  }
}

}  // namespace

std::unique_ptr<Policy> MakePolicy(const PolicySpec& spec, int dim) {
  const Eigen::VectorXd centre = SizedOr(spec.centre, dim, 0.0, "centre");
  CheckFiniteValue(spec.amplitude, "amplitude");
  CheckFiniteValue(spec.frequency, "frequency");
  CheckFiniteValue(spec.angular_rate, "angular_rate");
  CheckFiniteValue(spec.contraction, "contraction");
  switch (spec.kind) {
    case PolicyKind::kQuadratic:
      return std::make_unique<QuadraticPotential>(
          centre, SizedOr(spec.weights, dim, 1.0, "weights"));
    case PolicyKind::kSinusoidal:
      return std::make_unique<SinusoidalPotential>(centre, spec.amplitude,
                                                   spec.frequency);
    case PolicyKind::kLinear: {
      Eigen::MatrixXd matrix = spec.matrix;
      if (matrix.size() == 0) matrix = -Eigen::MatrixXd::Identity(dim, dim);
      if (matrix.rows() != dim || matrix.cols() != dim || !matrix.allFinite()) {
        throw InputError("policy matrix must be a finite " +
                         std::to_string(dim) + "×" + std::to_string(dim) +
                         " matrix");
      }
      return std::make_unique<LinearField>(
          matrix, SizedOr(spec.offset, dim, 0.0, "offset"));
    }
    case PolicyKind::kLimitCycle:
      if (dim < 2) throw InputError("a limit cycle needs 2 or more dimensions");
      if (!(spec.radius > 0) || !std::isfinite(spec.radius)) {
        throw InputError("policy radius must be positive");
      }
      return std::make_unique<LimitCycle>(centre, spec.radius,
                                          spec.angular_rate, spec.contraction);
    case PolicyKind::kRotational:
      return std::make_unique<RotationalField>(centre, spec.angular_rate,
                                               spec.contraction);
  }
  throw InputError("unknown policy");
}

int SpecDimension(const GenerateSpec& spec) {
  if (!spec.robot.empty()) return RobotModel::FromSource(spec.robot).dof();
  return spec.link_lengths.empty() ? spec.dim
                                   : static_cast<int>(spec.link_lengths.size());
}

namespace {

Dataset GenerateOnRobot(const GenerateSpec& spec, RmrcTrace* trace) {
  if (trace != nullptr) {
    throw InputError("raw recording is not available on a robot model yet");
  }
  const RobotModel robot = RobotModel::FromSource(spec.robot);
  PolicySpec policy_spec = spec.policy;
  if (policy_spec.centre.size() == 0) {
    policy_spec.centre = robot.MidConfiguration();
  }
  const std::unique_ptr<Policy> policy = MakePolicy(policy_spec, robot.dof());
  RmrcOptions rmrc = spec.rmrc;
  // The planar arm's default pool (hand, wrist, elbow, none) names points a
  // robot does not have: a robot's default replaces it.
  if (rmrc.schedule.constraints == ConstraintScheduleOptions().constraints) {
    rmrc.schedule.constraints = DefaultRobotConstraints();
  }
  if (rmrc.start_low.size() == 0 && rmrc.start_high.size() == 0) {
    RobotStartBox(robot, policy_spec.centre, &rmrc.start_low, &rmrc.start_high);
  }
  if (spec.control == ControlKind::kForce) {
    return SimulateRobotForceControl(robot, *policy, rmrc, spec.force);
  }
  return SimulateRobotRmrc(robot, *policy, rmrc);
}

}  // namespace

Dataset GenerateFromSpec(const GenerateSpec& spec, RmrcTrace* trace) {
  if (!spec.robot.empty()) return GenerateOnRobot(spec, trace);
  const int dim = SpecDimension(spec);
  if (dim < 1 || dim > 1000) {
    throw InputError("the state dimension must be between 1 and 1000");
  }
  std::unique_ptr<PlanarArm> arm;
  if (!spec.link_lengths.empty()) {
    arm = std::make_unique<PlanarArm>(spec.link_lengths);
  }
  const std::unique_ptr<Policy> policy = MakePolicy(spec.policy, dim);
  RmrcOptions rmrc = spec.rmrc;
  if (rmrc.start_low.size() == 0 && rmrc.start_high.size() == 0) {
    const Eigen::VectorXd centre = spec.policy.centre.size() == dim
                                       ? spec.policy.centre
                                       : Eigen::VectorXd::Zero(dim);
    rmrc.start_low = centre.array() - 1.0;
    rmrc.start_high = centre.array() + 1.0;
  }
  if (spec.control == ControlKind::kForce) {
    if (!arm) throw InputError("force control needs an arm (link lengths)");
    if (trace != nullptr) {
      throw InputError("raw recording is for velocity (rmrc) control");
    }
    return SimulateForceControl(*arm, *policy, rmrc, spec.force);
  }
  return SimulateRmrc(arm.get(), dim, *policy, rmrc, trace);
}

}  // namespace nullspace
