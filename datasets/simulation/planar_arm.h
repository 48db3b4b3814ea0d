// Kinematics of a planar serial arm with revolute joints.
//
// The arm has n links of lengths l_1…l_n (any n ≥ 1, any positive lengths),
// its base at the origin and joint angles q ∈ R^n, each relative to the
// previous link; link k points along θ_k = q_1 + … + q_k. Joint point k
// (k = 0…n) is the end of link k: point 0 is the base, point n the hand.
// Any point on the arm is an `ArmPoint` {link, fraction}: the point at
// `fraction`·l_link along link `link` (fraction 1 is its end; link 0 is the
// base). Named points: hand = end of link n, wrist = end of link n−1, elbow
// = end of link max(1, ⌊n/2⌋) (for n = 3: the elbow position depends on q_1
// only, so its 2×3 Jacobian has rank 1).
//
//   PlanarArm arm({1.0, 1.0, 1.0});
//   ArmPose pose;
//   arm.Compute(q, &pose);
//   Eigen::Vector2d hand = arm.Position(pose, arm.Hand());
//   Eigen::MatrixXd J(2, 3);
//   arm.PositionJacobian(pose, arm.Hand(), &J);
//
// Everything is analytic: positions, 2×n position Jacobians, 1×n orientation
// Jacobians and the acceleration bias J̇q̇ of any point (for force control).
#ifndef NULLSPACE_DATASETS_SIMULATION_PLANAR_ARM_H_
#define NULLSPACE_DATASETS_SIMULATION_PLANAR_ARM_H_

#include <Eigen/Core>
#include <vector>

namespace nullspace {

// A point on the arm: `fraction` of the way along link `link` (1-based;
// link 0 is the fixed base).
struct ArmPoint {
  int link = 0;           // 0 (base) … n
  double fraction = 1.0;  // 0 (start of the link) … 1 (its end)
};

// Forward kinematics of one configuration: link angles and joint points.
struct ArmPose {
  Eigen::VectorXd angles;  // θ_k = q_1 + … + q_k, k = 1…n (0-based here)
  Eigen::VectorXd cos, sin;
  Eigen::Matrix<double, Eigen::Dynamic, 2> points;  // (n+1)×2, row k = point k
};

class PlanarArm {
 public:
  // Throws InputError unless there is at least one link and every length is
  // finite and positive.
  explicit PlanarArm(const std::vector<double>& lengths);

  int links() const { return static_cast<int>(lengths_.size()); }
  double length(int link) const { return lengths_[link - 1]; }  // 1-based
  const std::vector<double>& lengths() const { return lengths_; }

  ArmPoint Hand() const { return {links(), 1.0}; }
  ArmPoint Wrist() const { return {links() - 1, 1.0}; }
  ArmPoint Elbow() const { return {links() / 2 > 1 ? links() / 2 : 1, 1.0}; }
  ArmPoint JointPoint(int k) const { return {k, 1.0}; }

  // Forward kinematics of every joint point; q has n entries.
  void Compute(const Eigen::VectorXd& q, ArmPose* pose) const;
  ArmPose Compute(const Eigen::VectorXd& q) const {
    ArmPose pose;
    Compute(q, &pose);
    return pose;
  }

  Eigen::Vector2d Position(const ArmPose& pose, const ArmPoint& point) const;
  // Orientation of link `link` (θ_link; 0 for the base).
  double Orientation(const ArmPose& pose, int link) const;
  // ∂p/∂q (2×n) of the point; J must be 2×n (written, not accumulated).
  void PositionJacobian(const ArmPose& pose, const ArmPoint& point,
                        Eigen::MatrixXd* jacobian) const;
  Eigen::MatrixXd PositionJacobian(const ArmPose& pose,
                                   const ArmPoint& point) const;
  // ∂θ_link/∂q (1×n): ones on joints 1…link.
  Eigen::RowVectorXd OrientationJacobian(int link) const;
  // J̇(q, q̇) q̇ of the point's position: its acceleration when q̈ = 0.
  Eigen::Vector2d PositionBias(const ArmPose& pose, const ArmPoint& point,
                               const Eigen::VectorXd& qdot) const;

 private:
  void CheckPoint(const ArmPoint& point) const;
  std::vector<double> lengths_;
};

}  // namespace nullspace

#endif  // NULLSPACE_DATASETS_SIMULATION_PLANAR_ARM_H_
