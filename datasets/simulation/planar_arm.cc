#include "datasets/simulation/planar_arm.h"

#include <glog/logging.h>

#include <cmath>
#include <string>

#include <nullspace/base/error.h>

namespace nullspace {

PlanarArm::PlanarArm(const std::vector<double>& lengths) : lengths_(lengths) {
  if (lengths_.empty())
    throw InputError("a planar arm needs at least one link");
  for (size_t i = 0; i < lengths_.size(); ++i) {
    if (!std::isfinite(lengths_[i]) || lengths_[i] <= 0) {
      throw InputError("link " + std::to_string(i + 1) +
                       " of the planar arm has length " +
                       std::to_string(lengths_[i]) +
                       "; lengths must be finite and positive");
    }
  }
}

void PlanarArm::Compute(const Eigen::VectorXd& q, ArmPose* pose) const {
  const int n = links();
  CHECK_EQ(q.size(), n);
  pose->angles.resize(n);
  pose->cos.resize(n);
  pose->sin.resize(n);
  pose->points.resize(n + 1, 2);
  pose->points.row(0).setZero();
  double angle = 0;
  for (int k = 0; k < n; ++k) {
    angle += q[k];
    pose->angles[k] = angle;
    pose->cos[k] = std::cos(angle);
    pose->sin[k] = std::sin(angle);
    pose->points(k + 1, 0) = pose->points(k, 0) + lengths_[k] * pose->cos[k];
    pose->points(k + 1, 1) = pose->points(k, 1) + lengths_[k] * pose->sin[k];
  }
}

void PlanarArm::CheckPoint(const ArmPoint& point) const {
  CHECK_GE(point.link, 0);
  CHECK_LE(point.link, links());
}

Eigen::Vector2d PlanarArm::Position(const ArmPose& pose,
                                    const ArmPoint& point) const {
  CheckPoint(point);
  if (point.link == 0) return Eigen::Vector2d::Zero();
  const int k = point.link - 1;  // 0-based link
  const double reach = point.fraction * lengths_[k];
  return Eigen::Vector2d(pose.points(k, 0) + reach * pose.cos[k],
                         pose.points(k, 1) + reach * pose.sin[k]);
}

double PlanarArm::Orientation(const ArmPose& pose, int link) const {
  CHECK_GE(link, 0);
  CHECK_LE(link, links());
  return link == 0 ? 0.0 : pose.angles[link - 1];
}

void PlanarArm::PositionJacobian(const ArmPose& pose, const ArmPoint& point,
                                 Eigen::MatrixXd* jacobian) const {
  CHECK_EQ(jacobian->rows(), 2);
  CHECK_EQ(jacobian->cols(), links());
  const Eigen::Vector2d p = Position(pose, point);
  // Joint j (0-based) sits at joint point j and turns every link after it:
  // ∂p/∂q_j = e_z × (p − point_j) for j < link, 0 otherwise.
  for (int j = 0; j < links(); ++j) {
    if (j < point.link) {
      (*jacobian)(0, j) = -(p[1] - pose.points(j, 1));
      (*jacobian)(1, j) = p[0] - pose.points(j, 0);
    } else {
      (*jacobian)(0, j) = 0;
      (*jacobian)(1, j) = 0;
    }
  }
}

Eigen::MatrixXd PlanarArm::PositionJacobian(const ArmPose& pose,
                                            const ArmPoint& point) const {
  Eigen::MatrixXd jacobian(2, links());
  PositionJacobian(pose, point, &jacobian);
  return jacobian;
}

Eigen::RowVectorXd PlanarArm::OrientationJacobian(int link) const {
  CHECK_GE(link, 0);
  CHECK_LE(link, links());
  Eigen::RowVectorXd row = Eigen::RowVectorXd::Zero(links());
  row.head(link).setOnes();
  return row;
}

Eigen::Vector2d PlanarArm::PositionBias(const ArmPose& pose,
                                        const ArmPoint& point,
                                        const Eigen::VectorXd& qdot) const {
  CheckPoint(point);
  CHECK_EQ(qdot.size(), links());
  // p = Σ_i r_i e(θ_i) with r_i = l_i (or fraction·l_i on the last link), so
  // p̈ = Σ_i r_i (θ̈_i e⊥(θ_i) − θ̇_i² e(θ_i)); the q̈-free part is the bias.
  Eigen::Vector2d bias = Eigen::Vector2d::Zero();
  double rate = 0;
  for (int i = 0; i < point.link; ++i) {
    rate += qdot[i];
    const double reach =
        (i + 1 == point.link ? point.fraction : 1.0) * lengths_[i];
    bias[0] -= reach * rate * rate * pose.cos[i];
    bias[1] -= reach * rate * rate * pose.sin[i];
  }
  return bias;
}

}  // namespace nullspace
