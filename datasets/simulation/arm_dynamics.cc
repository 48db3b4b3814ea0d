#include "datasets/simulation/arm_dynamics.h"

#include <glog/logging.h>

#include <Eigen/Cholesky>
#include <cmath>
#include <string>

#include <nullspace/base/error.h>

namespace nullspace {

ArmDynamics::ArmDynamics(const PlanarArm& arm, const ArmMassModel& model)
    : arm_(arm),
      masses_(model.masses),
      gravity_(model.gravity),
      damping_(model.damping) {
  const int n = arm_.links();
  if (masses_.empty()) masses_.assign(n, 1.0);
  if (static_cast<int>(masses_.size()) != n) {
    throw InputError("the arm has " + std::to_string(n) + " links but " +
                     std::to_string(masses_.size()) + " masses were given");
  }
  for (int k = 0; k < n; ++k) {
    if (!(masses_[k] > 0) || !std::isfinite(masses_[k])) {
      throw InputError("link masses must be finite and positive");
    }
    const double l = arm_.length(k + 1);
    inertias_.push_back(masses_[k] * l * l / 12.0);
  }
  if (!std::isfinite(gravity_)) throw InputError("gravity must be finite");
  if (!(damping_ >= 0) || !std::isfinite(damping_)) {
    throw InputError("joint damping must be finite and ≥ 0");
  }
}

Eigen::MatrixXd ArmDynamics::MassMatrix(const ArmPose& pose) const {
  const int n = dim();
  Eigen::MatrixXd mass = Eigen::MatrixXd::Zero(n, n);
  Eigen::MatrixXd jacobian(2, n);
  for (int k = 1; k <= n; ++k) {
    arm_.PositionJacobian(pose, Centre(k), &jacobian);
    mass.noalias() += masses_[k - 1] * jacobian.transpose() * jacobian;
    // J_ω,k = ones on joints 1…k: adds I_k to the leading k×k block.
    mass.topLeftCorner(k, k).array() += inertias_[k - 1];
  }
  return 0.5 * (mass + mass.transpose());
}

Eigen::VectorXd ArmDynamics::Coriolis(const ArmPose& pose,
                                      const Eigen::VectorXd& qdot) const {
  const int n = dim();
  Eigen::VectorXd h = Eigen::VectorXd::Zero(n);
  Eigen::MatrixXd jacobian(2, n);
  for (int k = 1; k <= n; ++k) {
    arm_.PositionJacobian(pose, Centre(k), &jacobian);
    // Orientation Jacobians are constant: no angular bias term.
    h.noalias() += masses_[k - 1] * jacobian.transpose() *
                   arm_.PositionBias(pose, Centre(k), qdot);
  }
  return h;
}

Eigen::VectorXd ArmDynamics::Gravity(const ArmPose& pose) const {
  const int n = dim();
  Eigen::VectorXd g = Eigen::VectorXd::Zero(n);
  if (gravity_ == 0) return g;
  Eigen::MatrixXd jacobian(2, n);
  for (int k = 1; k <= n; ++k) {
    arm_.PositionJacobian(pose, Centre(k), &jacobian);
    g += masses_[k - 1] * gravity_ * jacobian.row(1).transpose();
  }
  return g;
}

Eigen::VectorXd ArmDynamics::PassiveForces(const ArmPose& pose,
                                           const Eigen::VectorXd& qdot) const {
  return Coriolis(pose, qdot) + Gravity(pose) + damping_ * qdot;
}

void ArmDynamics::MassAndPassiveForces(const ArmPose& pose,
                                       const Eigen::VectorXd& qdot,
                                       Eigen::MatrixXd* mass,
                                       Eigen::VectorXd* passive) const {
  const int n = dim();
  mass->setZero(n, n);
  *passive = damping_ * qdot;
  Eigen::MatrixXd jacobian(2, n);
  for (int k = 1; k <= n; ++k) {
    const ArmPoint centre = Centre(k);
    arm_.PositionJacobian(pose, centre, &jacobian);
    const double m = masses_[k - 1];
    mass->noalias() += m * jacobian.transpose() * jacobian;
    mass->topLeftCorner(k, k).array() += inertias_[k - 1];
    Eigen::Vector2d force = m * arm_.PositionBias(pose, centre, qdot);
    force[1] += m * gravity_;
    passive->noalias() += jacobian.transpose() * force;
  }
  *mass = 0.5 * (*mass + mass->transpose());
}

double ArmDynamics::Energy(const Eigen::VectorXd& q,
                           const Eigen::VectorXd& qdot) const {
  const ArmPose pose = arm_.Compute(q);
  double energy = 0.5 * qdot.dot(MassMatrix(pose) * qdot);
  for (int k = 1; k <= dim(); ++k) {
    energy += masses_[k - 1] * gravity_ * arm_.Position(pose, Centre(k))[1];
  }
  return energy;
}

Eigen::VectorXd ArmDynamics::Acceleration(const Eigen::VectorXd& q,
                                          const Eigen::VectorXd& qdot,
                                          const Eigen::VectorXd& tau) const {
  const ArmPose pose = arm_.Compute(q);
  return MassMatrix(pose).llt().solve(tau - PassiveForces(pose, qdot));
}

void ArmDynamics::Rk4Step(const AccelerationFunction& acceleration, double t,
                          double h, Eigen::VectorXd* q, Eigen::VectorXd* qdot) {
  const Eigen::VectorXd q0 = *q, v0 = *qdot;
  const Eigen::VectorXd a1 = acceleration(t, q0, v0);
  const Eigen::VectorXd v1 = v0;
  const Eigen::VectorXd q2 = q0 + 0.5 * h * v1, v2 = v0 + 0.5 * h * a1;
  const Eigen::VectorXd a2 = acceleration(t + 0.5 * h, q2, v2);
  const Eigen::VectorXd q3 = q0 + 0.5 * h * v2, v3 = v0 + 0.5 * h * a2;
  const Eigen::VectorXd a3 = acceleration(t + 0.5 * h, q3, v3);
  const Eigen::VectorXd q4 = q0 + h * v3, v4 = v0 + h * a3;
  const Eigen::VectorXd a4 = acceleration(t + h, q4, v4);
  *q = q0 + h / 6.0 * (v1 + 2 * v2 + 2 * v3 + v4);
  *qdot = v0 + h / 6.0 * (a1 + 2 * a2 + 2 * a3 + a4);
}

}  // namespace nullspace
