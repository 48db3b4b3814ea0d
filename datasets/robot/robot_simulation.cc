#include "datasets/robot/robot_simulation.h"

#include <Eigen/Cholesky>
#include <Eigen/Eigenvalues>
#include <algorithm>
#include <cmath>

#include "base/progress.h"
#include "datasets/simulation/simulation_util.h"
#include "datasets/simulation/task_kinematics.h"
#include <nullspace/base/error.h>
#include <nullspace/base/random.h>
#include <nullspace/datasets/robot/robot_constraint.h>
#include <nullspace/datasets/simulation/arm_dynamics.h>
#include <nullspace/datasets/simulation/null_space_projection.h>

namespace nullspace {

std::vector<std::string> DefaultRobotConstraints() {
  return {"hand", "hand_orientation", "none"};
}

void RobotStartBox(const RobotModel& robot, const Eigen::VectorXd& centre,
                   Eigen::VectorXd* low, Eigen::VectorXd* high) {
  *low = centre.array() - 1.0;
  *high = centre.array() + 1.0;
  for (int i = 0; i < robot.dof(); ++i) {
    const RobotJoint& j = robot.joints()[i];
    if (!std::isfinite(j.lower)) continue;
    const double margin = 0.05 * (j.upper - j.lower);
    (*low)[i] = std::max((*low)[i], j.lower + margin);
    (*high)[i] = std::min((*high)[i], j.upper - margin);
    if ((*low)[i] > (*high)[i])
      (*low)[i] = (*high)[i] = 0.5 * (j.lower + j.upper);
  }
}

namespace {

// Which pool entry is active, and when it changes (fixed or switching).
class RobotSchedule {
 public:
  RobotSchedule(const ConstraintScheduleOptions& options,
                const RobotModel& robot)
      : options_(options) {
    if (options_.kind == ScheduleKind::kContinuous) {
      throw InputError(
          "a robot's constraint schedule must be fixed or switching (the "
          "continuous one turns its task row, which a constraint index "
          "cannot record)");
    }
    if (!(options_.switch_rate >= 0) || !std::isfinite(options_.switch_rate)) {
      throw InputError("the switch rate must be finite and ≥ 0");
    }
    if (options_.constraints.empty()) {
      throw InputError("the constraint pool is empty");
    }
    pool_ = ParseRobotConstraints(options_.constraints, robot);
  }
  void Start(Random* rng) { Draw(rng); }
  bool Advance(double dt, Random* rng) {
    if (options_.kind != ScheduleKind::kSwitching) return false;
    if (rng->Uniform() >= 1.0 - std::exp(-options_.switch_rate * dt)) {
      return false;
    }
    Draw(rng);
    return true;
  }
  const RobotConstraint& constraint() const { return pool_[index_]; }
  int index() const { return index_; }

 private:
  void Draw(Random* rng) {
    index_ =
        static_cast<int>(rng->UniformInt(static_cast<int64_t>(pool_.size())));
  }
  ConstraintScheduleOptions options_;
  std::vector<RobotConstraint> pool_;
  int index_ = 0;
};

// 1 for the rows of c that are positions, 0 for orientation rows.
Eigen::VectorXd PositionMask(const RobotConstraint& c) {
  Eigen::VectorXd mask(c.rows());
  int row = 0;
  for (const RobotConstraint::Part& part : c.parts()) {
    for (const int r : part.rows) mask[row++] = r < 3 ? 1.0 : 0.0;
  }
  return mask;
}

// A random direction of the position rows at `speed`.
Eigen::VectorXd RandomTaskVelocity(const RobotConstraint& c, double speed,
                                   Random* rng) {
  const Eigen::VectorXd mask = PositionMask(c);
  Eigen::VectorXd v = rng->NormalVector(c.rows()).cwiseProduct(mask);
  if (v.norm() == 0) return v;
  return speed * v / v.norm();
}

// TaskKinematics (task_kinematics.h) of a URDF robot under a RobotSchedule:
// every task row is constrained, the feedback acts on the position rows.
class RobotTaskKinematics : public internal::TaskKinematics {
 public:
  RobotTaskKinematics(const ConstraintScheduleOptions& schedule,
                      const RobotModel& robot, double friction = 0)
      : robot_(robot), schedule_(schedule, robot), friction_(friction) {}

  void Start(Random* rng) override { schedule_.Start(rng); }
  bool Advance(double dt, Random* rng) override {
    return schedule_.Advance(dt, rng);
  }
  int index() const override { return schedule_.index(); }
  int rows() const override { return schedule_.constraint().rows(); }

  void SetState(double, const Eigen::VectorXd& q) override { q_ = q; }
  void Position(Eigen::VectorXd* position) const override {
    schedule_.constraint().Position(robot_, q_, position);
  }
  void Jacobian(Eigen::MatrixXd* jacobian) const override {
    schedule_.constraint().Jacobian(robot_, q_, jacobian);
  }
  void Bias(const Eigen::VectorXd& qdot, Eigen::VectorXd* bias) const override {
    schedule_.constraint().Bias(robot_, q_, qdot, bias);
  }
  Eigen::MatrixXd SelectRows(const Eigen::MatrixXd& jacobian) const override {
    return jacobian;
  }
  Eigen::VectorXd SelectTask(const Eigen::VectorXd& task) const override {
    return task;
  }
  Eigen::VectorXd FeedbackPart(const Eigen::VectorXd& error) const override {
    return error.cwiseProduct(PositionMask(schedule_.constraint()));
  }
  Eigen::VectorXd TargetVelocity(double speed, Random* rng) const override {
    return RandomTaskVelocity(schedule_.constraint(), speed, rng);
  }
  // M(q) and h + g + D q̇ (D = friction·I).
  void MassAndPassiveForces(const Eigen::VectorXd& qdot, Eigen::MatrixXd* mass,
                            Eigen::VectorXd* passive) const override {
    *mass = robot_.MassMatrix(q_);
    *passive = robot_.CoriolisForces(q_, qdot) + robot_.GravityForces(q_) +
               friction_ * qdot;
  }
  const char* state_name() const override { return "the joint positions"; }

 private:
  const RobotModel& robot_;
  RobotSchedule schedule_;
  double friction_;
  Eigen::VectorXd q_;
};

void CheckRobotOptions(const RobotModel& robot, const Policy& policy,
                       const RmrcOptions& options, const char* what) {
  const int dim = robot.dof();
  internal::CheckSimulationOptions(what, dim, policy, options.trajectories,
                                   options.steps, options.dt, options.start_low,
                                   options.start_high, options.noise);
  for (int i = 0; i < dim; ++i) {
    const RobotJoint& j = robot.joints()[i];
    if (options.start_low[i] < j.lower || options.start_high[i] > j.upper) {
      throw InputError(std::string(what) + ": the start box of joint '" +
                       j.name + "' leaves its limits [" +
                       std::to_string(j.lower) + ", " +
                       std::to_string(j.upper) + "]");
    }
  }
}

Dataset Allocate(const RobotModel& robot, const Policy& policy,
                 const RmrcOptions& options) {
  const int64_t total =
      static_cast<int64_t>(options.trajectories) * options.steps;
  Dataset data =
      internal::AllocateDataset(robot.dof(), total, policy.has_potential());
  data.constraint.assign(static_cast<size_t>(total), 0);
  return data;
}

}  // namespace

Dataset SimulateRobotRmrc(const RobotModel& robot, const Policy& policy,
                          const RmrcOptions& options) {
  const int dim = robot.dof();
  CheckRobotOptions(robot, policy, options, "rmrc");
  internal::CheckRmrcWeight(options.weight, dim);
  RobotTaskKinematics kinematics(options.schedule, robot);
  return internal::RunRmrc(&kinematics, policy, options,
                           Allocate(robot, policy, options), nullptr);
}

int StableForceSubsteps(const RobotModel& robot, const Eigen::VectorXd& q,
                        double dt, double friction, double stiffness,
                        double task_damping, int substeps) {
  const double lightest =
      Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd>(robot.MassMatrix(q))
          .eigenvalues()
          .minCoeff();
  if (!(lightest > 0)) {
    ThrowInputError(robot.source(), "the mass matrix is not positive definite");
  }
  const double fastest = friction / lightest + std::sqrt(1.0 / lightest) +
                         task_damping + std::sqrt(stiffness);
  substeps = std::max(substeps, static_cast<int>(std::ceil(dt * fastest)));
  return std::min(substeps, 100000);
}

Dataset SimulateRobotForceControl(const RobotModel& robot_in,
                                  const Policy& policy,
                                  const RmrcOptions& shared,
                                  const ForceControlOptions& options) {
  CheckRobotOptions(robot_in, policy, shared, "force control");
  if (!robot_in.has_inertia()) {
    ThrowInputError(robot_in.source(),
                    "force control needs the links' inertias (<inertial>)");
  }
  if (options.substeps < 1) {
    throw InputError("force control: need at least one substep per sample");
  }
  if (!(options.stiffness >= 0) || !(options.task_damping >= 0) ||
      !std::isfinite(options.stiffness) ||
      !std::isfinite(options.task_damping) ||
      !(options.mass_model.damping >= 0) ||
      !std::isfinite(options.mass_model.gravity)) {
    throw InputError(
        "force control: stiffness, damping and friction must be ≥ 0 and "
        "gravity finite");
  }
  RobotModel robot = robot_in;
  robot.SetGravity(Eigen::Vector3d(0, 0, -options.mass_model.gravity));
  RobotTaskKinematics kinematics(shared.schedule, robot,
                                 options.mass_model.damping);
  const int substeps = StableForceSubsteps(
      robot, 0.5 * (shared.start_low + shared.start_high), shared.dt,
      options.mass_model.damping, options.stiffness, options.task_damping,
      options.substeps);
  return internal::RunForceControl(&kinematics, policy, shared, options,
                                   substeps, Allocate(robot, policy, shared),
                                   nullptr);
}

}  // namespace nullspace
