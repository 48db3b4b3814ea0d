#include "datasets/simulation/planar_task_kinematics.h"

#include "base/argument_check.h"

namespace nullspace::internal {

PlanarTaskKinematics::PlanarTaskKinematics(
    const ConstraintScheduleOptions& schedule, const PlanarArm* arm, int dim,
    const ArmDynamics* dynamics)
    : arm_(arm), dynamics_(dynamics), schedule_(schedule, arm, dim) {}

void PlanarTaskKinematics::SetState(double t, const Eigen::VectorXd& q) {
  q_ = q;
  if (arm_ != nullptr) arm_->Compute(q, &pose_);
  schedule_.Selection(t, &selection_);
}

void PlanarTaskKinematics::Position(Eigen::VectorXd* position) const {
  schedule_.constraint().Position(arm_, &pose_, q_, position);
}

void PlanarTaskKinematics::Jacobian(Eigen::MatrixXd* jacobian) const {
  schedule_.constraint().Jacobian(arm_, &pose_, jacobian);
}

void PlanarTaskKinematics::Bias(const Eigen::VectorXd& qdot,
                                Eigen::VectorXd* bias) const {
  schedule_.constraint().Bias(arm_, &pose_, qdot, bias);
}

void PlanarTaskKinematics::MassAndPassiveForces(
    const Eigen::VectorXd& qdot, Eigen::MatrixXd* mass,
    Eigen::VectorXd* passive) const {
  RequireArgument(dynamics_ != nullptr,
                  "PlanarTaskKinematics: no dynamics for force control");
  dynamics_->MassAndPassiveForces(pose_, qdot, mass, passive);
}

}  // namespace nullspace::internal
