// Rigid-body dynamics of a planar arm (planar_arm.h) in a vertical plane:
//
//   M(q) q̈ + h(q, q̇) + g(q) + D q̇ = τ
//
// Each link is a uniform rod of mass m_k (centre of mass at its middle,
// inertia m_k l_k²/12 about it); gravity of strength `gravity` points along
// −y (0: a horizontal arm); D is viscous joint friction. With c_k the centre
// of link k, J_k its position Jacobian and J_ω,k its orientation Jacobian,
//
//   M = Σ_k m_k J_kᵀJ_k + I_k J_ω,kᵀJ_ω,k,  h = Σ_k m_k J_kᵀ J̇_k q̇
//   (Coriolis and centrifugal terms), g = Σ_k m_k·gravity·(∂y_k/∂q)ᵀ.
//
// The energy E = ½q̇ᵀMq̇ + Σ_k m_k·gravity·y_k is conserved when τ = 0 and
// D = 0. `Rk4Step` integrates the state with the classical Runge-Kutta rule
// (energy error O(h⁴) over a fixed time).
//
//   ArmDynamics dynamics(arm, {});
//   Eigen::VectorXd qdd = dynamics.Acceleration(q, qd, tau);
#ifndef NULLSPACE_DATASETS_SIMULATION_ARM_DYNAMICS_H_
#define NULLSPACE_DATASETS_SIMULATION_ARM_DYNAMICS_H_

#include <Eigen/Core>
#include <functional>
#include <vector>

#include <nullspace/datasets/simulation/planar_arm.h>

namespace nullspace {

struct ArmMassModel {
  // Mass of each link (empty: 1 each).
  std::vector<double> masses;
  // Gravitational acceleration along −y.
  double gravity = 0;
  // Viscous friction coefficient of every joint.
  double damping = 0;
};

class ArmDynamics {
 public:
  // Throws InputError for non-positive masses or negative damping.
  ArmDynamics(const PlanarArm& arm, const ArmMassModel& model);

  const PlanarArm& arm() const { return arm_; }
  int dim() const { return arm_.links(); }

  Eigen::MatrixXd MassMatrix(const ArmPose& pose) const;
  // h(q, q̇): Coriolis and centrifugal forces.
  Eigen::VectorXd Coriolis(const ArmPose& pose,
                           const Eigen::VectorXd& qdot) const;
  Eigen::VectorXd Gravity(const ArmPose& pose) const;
  // All passive forces h + g + D q̇ (the −F of seed eq. 4).
  Eigen::VectorXd PassiveForces(const ArmPose& pose,
                                const Eigen::VectorXd& qdot) const;
  // M and h + g + D q̇ in one pass over the links (what the simulators use).
  void MassAndPassiveForces(const ArmPose& pose, const Eigen::VectorXd& qdot,
                            Eigen::MatrixXd* mass,
                            Eigen::VectorXd* passive) const;
  double Energy(const Eigen::VectorXd& q, const Eigen::VectorXd& qdot) const;
  // q̈ = M⁻¹(τ − h − g − D q̇).
  Eigen::VectorXd Acceleration(const Eigen::VectorXd& q,
                               const Eigen::VectorXd& qdot,
                               const Eigen::VectorXd& tau) const;

  // One RK4 step of length h from time t; `acceleration(t, q, q̇)` gives q̈
  // (e.g. the closed-loop dynamics).
  using AccelerationFunction = std::function<Eigen::VectorXd(
      double t, const Eigen::VectorXd& q, const Eigen::VectorXd& qdot)>;
  static void Rk4Step(const AccelerationFunction& acceleration, double t,
                      double h, Eigen::VectorXd* q, Eigen::VectorXd* qdot);

 private:
  ArmPoint Centre(int link) const { return {link, 0.5}; }

  PlanarArm arm_;
  std::vector<double> masses_;
  std::vector<double> inertias_;
  double gravity_;
  double damping_;
};

}  // namespace nullspace

#endif  // NULLSPACE_DATASETS_SIMULATION_ARM_DYNAMICS_H_
