// TaskKinematics (task_kinematics.h) of the planar arm, or of a point (no
// arm: the constraints are then matrices), under a ConstraintSchedule; with
// `dynamics`, also for force control.
#ifndef NULLSPACE_DATASETS_SIMULATION_PLANAR_TASK_KINEMATICS_H_
#define NULLSPACE_DATASETS_SIMULATION_PLANAR_TASK_KINEMATICS_H_

#include "datasets/simulation/task_kinematics.h"
#include <nullspace/datasets/simulation/arm_dynamics.h>
#include <nullspace/datasets/simulation/constraint_schedule.h>
#include <nullspace/datasets/simulation/planar_arm.h>

namespace nullspace::internal {

class PlanarTaskKinematics : public TaskKinematics {
 public:
  // `arm` may be null (states of dimension `dim` without an arm);
  // `dynamics` may be null unless MassAndPassiveForces is called.
  PlanarTaskKinematics(const ConstraintScheduleOptions& schedule,
                       const PlanarArm* arm, int dim,
                       const ArmDynamics* dynamics = nullptr);

  void Start(Random* rng) override { schedule_.Start(rng); }
  bool Advance(double dt, Random* rng) override {
    return schedule_.Advance(dt, rng);
  }
  int index() const override { return schedule_.pool_index(); }
  int rows() const override { return schedule_.constraint().rows(); }

  void SetState(double t, const Eigen::VectorXd& q) override;
  void Position(Eigen::VectorXd* position) const override;
  void Jacobian(Eigen::MatrixXd* jacobian) const override;
  void Bias(const Eigen::VectorXd& qdot, Eigen::VectorXd* bias) const override;
  Eigen::MatrixXd SelectRows(const Eigen::MatrixXd& jacobian) const override {
    return selection_ * jacobian;
  }
  Eigen::VectorXd SelectTask(const Eigen::VectorXd& task) const override {
    return selection_ * task;
  }
  Eigen::VectorXd FeedbackPart(const Eigen::VectorXd& error) const override {
    return error;
  }
  Eigen::VectorXd TargetVelocity(double speed, Random* rng) const override {
    return speed * rng->UnitVector(rows());
  }
  void MassAndPassiveForces(const Eigen::VectorXd& qdot, Eigen::MatrixXd* mass,
                            Eigen::VectorXd* passive) const override;
  const char* state_name() const override { return "the state"; }

 private:
  const PlanarArm* arm_;
  const ArmDynamics* dynamics_;
  ConstraintSchedule schedule_;
  Eigen::VectorXd q_;
  ArmPose pose_;
  Eigen::MatrixXd selection_;
};

}  // namespace nullspace::internal

#endif  // NULLSPACE_DATASETS_SIMULATION_PLANAR_TASK_KINEMATICS_H_
