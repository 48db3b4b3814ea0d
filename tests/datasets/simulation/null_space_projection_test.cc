#include <gtest/gtest.h>

#include <Eigen/Cholesky>
#include <Eigen/LU>
#include <string>
#include <vector>

#include "tests/solve_test_util.h"
#include <nullspace/base/error.h>
#include <nullspace/base/random.h>
#include <nullspace/datasets/simulation/null_space_projection.h>
#include <nullspace/datasets/simulation/planar_arm.h>
#include <nullspace/datasets/simulation/task_constraint.h>

namespace nullspace {

using test::RandomMatrix;
namespace {

Eigen::MatrixXd RandomSpd(int n, Random* rng) {
  const Eigen::MatrixXd b = RandomMatrix(n, n, rng);
  return b * b.transpose() + 0.5 * Eigen::MatrixXd::Identity(n, n);
}

// The properties every projection must have, to 1e-10 (scaled by ‖J‖).
void ExpectProjection(const Eigen::MatrixXd& jacobian,
                      const NullSpaceProjection& p, bool symmetric,
                      const std::string& what) {
  const Eigen::MatrixXd& n = p.projection();
  const double scale = std::max(1.0, jacobian.norm());
  if (jacobian.rows() > 0) {
    EXPECT_LT((jacobian * n).cwiseAbs().maxCoeff(), 1e-10 * scale) << what;
  }
  EXPECT_LT((n * n - n).cwiseAbs().maxCoeff(), 1e-10 * std::max(1.0, n.norm()))
      << what;
  if (symmetric) {
    EXPECT_LT((n - n.transpose()).cwiseAbs().maxCoeff(), 1e-10) << what;
  }
  // J J⁺ J = J: J⁺ is a generalised inverse.
  if (jacobian.rows() > 0) {
    EXPECT_LT((jacobian * p.pseudo_inverse() * jacobian - jacobian)
                  .cwiseAbs()
                  .maxCoeff(),
              1e-9 * scale)
        << what;
  }
  // The null space has dimension n − rank: trace of a projection = rank.
  EXPECT_NEAR(n.trace(), jacobian.cols() - p.rank(), 1e-9) << what;
}

TEST(NullSpaceProjectionTest, FullRankMatchesTheClosedForm) {
  Random rng(1);
  for (int k = 1; k <= 4; ++k) {
    const Eigen::MatrixXd j = RandomMatrix(k, 5, &rng);
    const Eigen::MatrixXd w = RandomSpd(5, &rng);
    NullSpaceProjection plain, weighted;
    plain.Compute(j);
    weighted.ComputeWeighted(j, w);
    EXPECT_EQ(plain.rank(), k);
    const Eigen::MatrixXd pinv = j.transpose() * (j * j.transpose()).inverse();
    const Eigen::MatrixXd winv = w.inverse();
    const Eigen::MatrixXd wpinv =
        winv * j.transpose() * (j * winv * j.transpose()).inverse();
    EXPECT_LT((plain.pseudo_inverse() - pinv).cwiseAbs().maxCoeff(), 1e-10);
    EXPECT_LT((weighted.pseudo_inverse() - wpinv).cwiseAbs().maxCoeff(), 1e-9);
    EXPECT_LT(
        (weighted.projection() - (Eigen::MatrixXd::Identity(5, 5) - wpinv * j))
            .cwiseAbs()
            .maxCoeff(),
        1e-9);
    ExpectProjection(j, plain, true, "plain k=" + std::to_string(k));
    ExpectProjection(j, weighted, false, "weighted k=" + std::to_string(k));
    // With W ≠ I the projection is oblique.
    EXPECT_GT((weighted.projection() - weighted.projection().transpose())
                  .cwiseAbs()
                  .maxCoeff(),
              1e-6);
  }
}

TEST(NullSpaceProjectionTest, RankDeficientJacobians) {
  Random rng(2);
  // Rank 1 with 3 rows: every row a multiple of one vector.
  const Eigen::RowVectorXd v = RandomMatrix(1, 4, &rng);
  Eigen::MatrixXd j(3, 4);
  j << v, 2 * v, -0.5 * v;
  NullSpaceProjection p;
  p.Compute(j);
  EXPECT_EQ(p.rank(), 1);
  ExpectProjection(j, p, true, "rank 1");
  // N projects v's direction away and keeps the rest.
  const Eigen::VectorXd dir = v.transpose() / v.norm();
  EXPECT_NEAR((p.projection() * dir).norm(), 0.0, 1e-12);
  // Weighted rank-deficient.
  NullSpaceProjection w;
  w.ComputeWeighted(j, RandomSpd(4, &rng));
  EXPECT_EQ(w.rank(), 1);
  ExpectProjection(j, w, false, "weighted rank 1");
  // Zero Jacobian and no rows: N = I.
  NullSpaceProjection zero, none;
  zero.Compute(Eigen::MatrixXd::Zero(2, 3));
  none.Compute(Eigen::MatrixXd(0, 3));
  EXPECT_EQ(zero.rank(), 0);
  EXPECT_EQ(none.rank(), 0);
  EXPECT_EQ(zero.projection(), Eigen::MatrixXd::Identity(3, 3));
  EXPECT_EQ(none.projection(), Eigen::MatrixXd::Identity(3, 3));
  EXPECT_EQ(none.pseudo_inverse().rows(), 3);
  EXPECT_EQ(none.pseudo_inverse().cols(), 0);
  // More rows than columns, full column rank: N = 0.
  NullSpaceProjection tall;
  const Eigen::MatrixXd t = RandomMatrix(4, 2, &rng);
  tall.Compute(t);
  EXPECT_EQ(tall.rank(), 2);
  EXPECT_LT(tall.projection().cwiseAbs().maxCoeff(), 1e-12);
}

TEST(NullSpaceProjectionTest, ArmConstraintsIncludingSingularities) {
  Random rng(3);
  for (int links : {2, 3, 7}) {
    const PlanarArm arm(std::vector<double>(links, 1.0));
    const Eigen::MatrixXd w = RandomSpd(links, &rng);
    std::vector<std::string> names = {
        "hand",      "hand_x", "hand_y", "hand_orientation",
        "hand_pose", "wrist",  "elbow",  "none"};
    for (int trial = 0; trial < 20; ++trial) {
      Eigen::VectorXd q(links);
      for (int j = 0; j < links; ++j) q[j] = rng.Uniform(-3.0, 3.0);
      if (trial == 0) q.setZero();  // straight
      if (trial == 1) q = Eigen::VectorXd::Constant(links, 0.0), q[0] = 1.0;
      if (trial == 2 && links >= 2) q[1] = M_PI;  // folded
      const ArmPose pose = arm.Compute(q);
      for (const std::string& name : names) {
        const TaskConstraint c = MakeConstraint(name, &arm, links, &rng);
        Eigen::MatrixXd j;
        c.Jacobian(&arm, &pose, &j);
        NullSpaceProjection plain, weighted;
        plain.Compute(j);
        weighted.ComputeWeighted(j, w);
        ExpectProjection(j, plain, true, name);
        ExpectProjection(j, weighted, false, name + " weighted");
        Eigen::FullPivLU<Eigen::MatrixXd> lu(j);
        lu.setThreshold(1e-9);
        if (j.rows() > 0) {
          EXPECT_EQ(plain.rank(), lu.rank()) << name << " trial " << trial;
        }
      }
    }
  }
  // The three-link elbow constraint has rank 1 everywhere; the straight arm's
  // hand has rank 1.
  const PlanarArm arm({1.0, 1.0, 1.0});
  Random r(4);
  NullSpaceProjection p;
  Eigen::MatrixXd j;
  const ArmPose bent = arm.Compute(Eigen::Vector3d(0.2, 0.3, 0.4));
  MakeConstraint("elbow", &arm, 3, &r).Jacobian(&arm, &bent, &j);
  p.Compute(j);
  EXPECT_EQ(p.rank(), 1);
  const ArmPose straight = arm.Compute(Eigen::Vector3d::Zero());
  MakeConstraint("hand", &arm, 3, &r).Jacobian(&arm, &straight, &j);
  p.Compute(j);
  EXPECT_EQ(p.rank(), 1);
  ExpectProjection(j, p, true, "straight hand");
}

TEST(NullSpaceProjectionTest, NearSingularJacobianKeepsAnExactProjection) {
  // σ_min = 1e-7: above the tolerance, so the direction is removed exactly
  // even though J⁺ is large.
  Eigen::MatrixXd j(2, 3);
  j << 1, 0, 0, 0, 1e-7, 0;
  NullSpaceProjection p;
  p.Compute(j);
  EXPECT_EQ(p.rank(), 2);
  ExpectProjection(j, p, true, "near singular");
  EXPECT_NEAR(p.projection()(2, 2), 1.0, 1e-15);
  EXPECT_NEAR(p.projection()(1, 1), 0.0, 1e-15);
  // Below the tolerance: rank 1, the tiny row is treated as absent.
  j(1, 1) = 1e-12;
  p.Compute(j);
  EXPECT_EQ(p.rank(), 1);
  ExpectProjection(j, p, true, "numerically singular");
}

TEST(NullSpaceProjectionTest, DampedInverseIsBoundedAndExactWithoutDamping) {
  Eigen::MatrixXd j(2, 3);
  j << 1, 0, 0, 0, 1e-6, 0;
  NullSpaceProjection p;
  p.Compute(j);
  EXPECT_EQ(p.DampedPseudoInverse(0), p.pseudo_inverse());
  const Eigen::MatrixXd damped = p.DampedPseudoInverse(0.1);
  EXPECT_LT(damped.cwiseAbs().maxCoeff(), 5.0 + 1e-12);  // ≤ 1/(2λ)
  // Matches Jᵀ(JJᵀ + λ²I)⁻¹.
  const Eigen::MatrixXd reference =
      j.transpose() *
      (j * j.transpose() + 0.01 * Eigen::MatrixXd::Identity(2, 2)).inverse();
  EXPECT_LT((damped - reference).cwiseAbs().maxCoeff(), 1e-12);
}

}  // namespace
}  // namespace nullspace

namespace nullspace {
namespace {

TEST(TaskConstraintTest, CombinedRowsStackTheirJacobians) {
  const PlanarArm arm({1.0, 0.8, 0.6, 0.4});
  Random rng(5);
  const ArmPose pose = arm.Compute(Eigen::Vector4d(0.3, -0.2, 0.9, 0.4));
  Eigen::MatrixXd combined, hand_x, elbow;
  MakeConstraint("hand_x+elbow", &arm, 4, &rng)
      .Jacobian(&arm, &pose, &combined);
  MakeConstraint("hand_x", &arm, 4, &rng).Jacobian(&arm, &pose, &hand_x);
  MakeConstraint("elbow", &arm, 4, &rng).Jacobian(&arm, &pose, &elbow);
  ASSERT_EQ(combined.rows(), 3);
  EXPECT_EQ(combined.row(0), hand_x.row(0));
  EXPECT_TRUE(combined.bottomRows(2) == elbow);
  EXPECT_THROW(MakeConstraint("hand+random", &arm, 4, &rng), InputError);
  EXPECT_THROW(MakeConstraint("hand+", &arm, 4, &rng), InputError);
  EXPECT_THROW(MakeConstraint("point:9", &arm, 4, &rng), InputError);
  EXPECT_THROW(MakeConstraint("random:0", nullptr, 4, &rng), InputError);
}

}  // namespace
}  // namespace nullspace
