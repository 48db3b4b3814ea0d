#include <gtest/gtest.h>

#include <cmath>
#include <vector>

#include <nullspace/base/error.h>
#include <nullspace/base/random.h>
#include <nullspace/datasets/simulation/planar_arm.h>

namespace nullspace {
namespace {

// Central difference of a point's position; error O(h²) ≈ 1e-11 here.
Eigen::MatrixXd NumericPositionJacobian(const PlanarArm& arm,
                                        const Eigen::VectorXd& q,
                                        const ArmPoint& point) {
  const double h = 1e-6;
  Eigen::MatrixXd jacobian(2, q.size());
  for (int j = 0; j < q.size(); ++j) {
    Eigen::VectorXd plus = q, minus = q;
    plus[j] += h;
    minus[j] -= h;
    jacobian.col(j) = (arm.Position(arm.Compute(plus), point) -
                       arm.Position(arm.Compute(minus), point)) /
                      (2 * h);
  }
  return jacobian;
}

TEST(PlanarArmTest, KnownPositions) {
  const PlanarArm arm({1.0, 2.0, 0.5});
  const ArmPose straight = arm.Compute(Eigen::Vector3d::Zero());
  EXPECT_NEAR(arm.Position(straight, arm.Hand())[0], 3.5, 1e-15);
  EXPECT_NEAR(arm.Position(straight, arm.Hand())[1], 0.0, 1e-15);
  EXPECT_NEAR(arm.Position(straight, {2, 0.5})[0], 2.0, 1e-15);
  // Right angles: up 1, left 2, down 0.5.
  const ArmPose bent =
      arm.Compute(Eigen::Vector3d(M_PI / 2, M_PI / 2, M_PI / 2));
  const Eigen::Vector2d hand = arm.Position(bent, arm.Hand());
  EXPECT_NEAR(hand[0], -2.0, 1e-14);
  EXPECT_NEAR(hand[1], 0.5, 1e-14);
  EXPECT_NEAR(arm.Orientation(bent, 3), 3 * M_PI / 2, 1e-15);
  EXPECT_EQ(arm.Elbow().link, 1);
  EXPECT_EQ(arm.Wrist().link, 2);
  EXPECT_EQ(arm.Hand().link, 3);
  for (int k = 0; k <= 3; ++k) {
    EXPECT_NEAR(
        (bent.points.row(k).transpose() - arm.Position(bent, arm.JointPoint(k)))
            .norm(),
        0.0, 1e-15);
  }
}

TEST(PlanarArmTest, PositionJacobiansMatchFiniteDifferences) {
  Random rng(7);
  for (int links : {1, 2, 3, 7}) {
    std::vector<double> lengths;
    for (int k = 0; k < links; ++k) lengths.push_back(rng.Uniform(0.3, 1.5));
    const PlanarArm arm(lengths);
    for (int trial = 0; trial < 10; ++trial) {
      Eigen::VectorXd q(links);
      for (int j = 0; j < links; ++j) q[j] = rng.Uniform(-3.0, 3.0);
      if (trial == 0) q.setZero();  // the straight, singular arm
      const ArmPose pose = arm.Compute(q);
      for (int link = 0; link <= links; ++link) {
        for (double fraction : {0.0, 0.3, 0.5, 1.0}) {
          const ArmPoint point{link, fraction};
          const Eigen::MatrixXd analytic = arm.PositionJacobian(pose, point);
          const Eigen::MatrixXd numeric =
              NumericPositionJacobian(arm, q, point);
          EXPECT_LT((analytic - numeric).cwiseAbs().maxCoeff(), 1e-7)
              << "links " << links << " point " << link << "/" << fraction;
        }
      }
    }
  }
}

TEST(PlanarArmTest, OrientationJacobiansMatchFiniteDifferences) {
  const PlanarArm arm({1.0, 0.7, 0.4, 0.9});
  Random rng(3);
  Eigen::VectorXd q(4);
  for (int j = 0; j < 4; ++j) q[j] = rng.Uniform(-3.0, 3.0);
  const double h = 1e-6;
  for (int link = 0; link <= 4; ++link) {
    const Eigen::RowVectorXd analytic = arm.OrientationJacobian(link);
    for (int j = 0; j < 4; ++j) {
      Eigen::VectorXd plus = q, minus = q;
      plus[j] += h;
      minus[j] -= h;
      const double numeric = (arm.Orientation(arm.Compute(plus), link) -
                              arm.Orientation(arm.Compute(minus), link)) /
                             (2 * h);
      EXPECT_NEAR(analytic[j], numeric, 1e-7);
    }
  }
}

TEST(PlanarArmTest, PositionBiasIsTimeDerivativeOfJacobianTimesVelocity) {
  // J̇q̇ = d/ds [J(q + s q̇) q̇] at s = 0.
  const PlanarArm arm({1.0, 0.8, 0.6});
  Random rng(11);
  for (int trial = 0; trial < 10; ++trial) {
    Eigen::VectorXd q(3), qdot(3);
    for (int j = 0; j < 3; ++j) {
      q[j] = rng.Uniform(-3.0, 3.0);
      qdot[j] = rng.Uniform(-2.0, 2.0);
    }
    const double h = 1e-6;
    for (int link = 1; link <= 3; ++link) {
      for (double fraction : {0.5, 1.0}) {
        const ArmPoint point{link, fraction};
        const Eigen::Vector2d numeric =
            (arm.PositionJacobian(arm.Compute(q + h * qdot), point) -
             arm.PositionJacobian(arm.Compute(q - h * qdot), point)) *
            qdot / (2 * h);
        const Eigen::Vector2d analytic =
            arm.PositionBias(arm.Compute(q), point, qdot);
        EXPECT_LT((analytic - numeric).cwiseAbs().maxCoeff(), 1e-7);
      }
    }
  }
}

TEST(PlanarArmTest, ElbowOfThreeLinkArmHasRankOneJacobian) {
  const PlanarArm arm({1.0, 1.0, 1.0});
  const ArmPose pose = arm.Compute(Eigen::Vector3d(0.3, -0.4, 1.1));
  const Eigen::MatrixXd jacobian = arm.PositionJacobian(pose, arm.Elbow());
  EXPECT_EQ(jacobian.col(1).norm(), 0.0);
  EXPECT_EQ(jacobian.col(2).norm(), 0.0);
  EXPECT_GT(jacobian.col(0).norm(), 0.5);
}

TEST(PlanarArmTest, RejectsBadLengths) {
  EXPECT_THROW(PlanarArm({}), InputError);
  EXPECT_THROW(PlanarArm({1.0, 0.0}), InputError);
  EXPECT_THROW(PlanarArm({1.0, -2.0}), InputError);
  EXPECT_THROW(PlanarArm({NAN}), InputError);
}

}  // namespace
}  // namespace nullspace
