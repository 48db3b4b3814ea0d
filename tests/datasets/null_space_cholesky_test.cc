// The Cholesky path of NullSpaceProjection against its SVD path: the same
// N, J⁺, damped inverse, rank and singular values whenever Cholesky is taken
// (to 1e-12 relative), the SVD itself for near-singular, rank-deficient and
// tall Jacobians, and on the shipped robots' constraints at random and
// singular configurations.
#include <gtest/gtest.h>

#include <Eigen/LU>
#include <Eigen/SVD>
#include <cmath>
#include <string>

#include "tests/robot/robot_test_util.h"
#include "tests/solve_test_util.h"
#include <nullspace/base/random.h>
#include <nullspace/datasets/robot/robot_constraint.h>
#include <nullspace/datasets/simulation/null_space_projection.h>

namespace nullspace {

using test::RandomMatrix;
namespace {

using Factorization = NullSpaceProjection::Factorization;

// The agreement the Cholesky path promises (the header: ~1e-12, here with
// a margin for the factor-of-k slack of the 1-norm condition estimate).
constexpr double kTolerance = 1e-11;

// A k×n matrix with singular values 1, …, σ_min (log-spaced).
Eigen::MatrixXd WithConditioning(int k, int n, double sigma_min, Random* rng) {
  const Eigen::JacobiSVD<Eigen::MatrixXd> a(
      RandomMatrix(k, k, rng), Eigen::ComputeFullU | Eigen::ComputeFullV);
  const Eigen::JacobiSVD<Eigen::MatrixXd> b(
      RandomMatrix(n, n, rng), Eigen::ComputeFullU | Eigen::ComputeFullV);
  Eigen::MatrixXd sigma = Eigen::MatrixXd::Zero(k, n);
  for (int i = 0; i < k; ++i) {
    sigma(i, i) = k == 1 ? 1.0 : std::pow(sigma_min, double(i) / (k - 1));
  }
  return a.matrixU() * sigma * b.matrixV().transpose();
}

double MaxDifference(const Eigen::MatrixXd& a, const Eigen::MatrixXd& b) {
  EXPECT_EQ(a.rows(), b.rows());
  EXPECT_EQ(a.cols(), b.cols());
  if (a.size() == 0) return 0;
  return (a - b).cwiseAbs().maxCoeff() / std::max(1.0, b.cwiseAbs().maxCoeff());
}

// Both paths on J (W = I, or W⁻¹ = G Gᵀ); returns whether Cholesky was taken
// and expects the results to agree.
bool ExpectSameAsSvd(const Eigen::MatrixXd& j, const Eigen::MatrixXd* factor,
                     const Eigen::MatrixXd* factor_inverse,
                     const std::string& what) {
  NullSpaceProjection fast, svd;
  svd.set_factorization(Factorization::kSvd);
  if (factor == nullptr) {
    fast.Compute(j);
    svd.Compute(j);
  } else {
    fast.ComputeWithFactor(j, *factor, *factor_inverse);
    svd.ComputeWithFactor(j, *factor, *factor_inverse);
  }
  EXPECT_FALSE(svd.used_cholesky()) << what;
  EXPECT_EQ(fast.rank(), svd.rank()) << what;
  EXPECT_LE(MaxDifference(fast.projection(), svd.projection()), kTolerance)
      << what;
  EXPECT_LE(MaxDifference(fast.pseudo_inverse(), svd.pseudo_inverse()),
            kTolerance * 1e2)
      << what;  // J⁺ is as large as 1/σ_min: relative to its size
  EXPECT_LE(MaxDifference(fast.DampedPseudoInverse(0.05),
                          svd.DampedPseudoInverse(0.05)),
            kTolerance * 1e2)
      << what;
  const Eigen::VectorXd& s_fast = fast.singular_values();
  const Eigen::VectorXd& s_svd = svd.singular_values();
  EXPECT_LE(MaxDifference(s_fast, s_svd), kTolerance) << what;
  return fast.used_cholesky();
}

TEST(NullSpaceCholeskyTest, WellConditionedJacobiansTakeCholeskyAndAgree) {
  Random rng(11);
  for (int n : {3, 7}) {
    for (int k = 1; k <= n; ++k) {
      const Eigen::MatrixXd j = WithConditioning(k, n, 0.1, &rng);
      EXPECT_TRUE(ExpectSameAsSvd(j, nullptr, nullptr, "W = I"))
          << "k=" << k << " n=" << n;
      // A weighted projection: W⁻¹ = G Gᵀ with a random invertible G.
      const Eigen::MatrixXd g =
          0.3 * RandomMatrix(n, n, &rng) + Eigen::MatrixXd::Identity(n, n);
      const Eigen::MatrixXd g_inverse = g.inverse();
      EXPECT_TRUE(ExpectSameAsSvd(j * g_inverse, &g, &g_inverse, "weighted"))
          << "k=" << k << " n=" << n;
    }
  }
}

TEST(NullSpaceCholeskyTest, AgreesWithTheSvdAtEveryConditioning) {
  // σ_min/σ_max from 1 down to far below the rank tolerance: whichever path
  // is taken, the result is the SVD's; ill-conditioned ones fall back.
  Random rng(12);
  int cholesky = 0, svd = 0;
  for (int e = 0; e <= 14; ++e) {
    const double sigma_min = std::pow(10.0, -e);
    for (int k : {2, 3, 6}) {
      const Eigen::MatrixXd j = WithConditioning(k, 7, sigma_min, &rng);
      const bool fast =
          ExpectSameAsSvd(j, nullptr, nullptr, "σ_min 1e-" + std::to_string(e));
      (fast ? cholesky : svd) += 1;
      // cond(J) ≤ 10 takes Cholesky, cond(J) ≥ 1000 the SVD (between: the
      // estimate decides, and either agrees).
      if (e <= 1) {
        EXPECT_TRUE(fast) << "σ_min 1e-" << e << " k " << k;
      }
      if (e >= 3) {
        EXPECT_FALSE(fast) << "σ_min 1e-" << e << " k " << k;
      }
    }
  }
  EXPECT_GT(cholesky, 0);
  EXPECT_GT(svd, 0);
}

TEST(NullSpaceCholeskyTest, RankDeficientAndTallJacobiansUseTheSvd) {
  Random rng(13);
  const Eigen::RowVectorXd v = RandomMatrix(1, 5, &rng);
  Eigen::MatrixXd repeated(2, 5);
  repeated << v, -3 * v;
  EXPECT_FALSE(ExpectSameAsSvd(repeated, nullptr, nullptr, "repeated row"));
  NullSpaceProjection p;
  p.Compute(repeated);
  EXPECT_EQ(p.rank(), 1);
  EXPECT_FALSE(
      ExpectSameAsSvd(Eigen::MatrixXd::Zero(3, 5), nullptr, nullptr, "zero"));
  EXPECT_FALSE(
      ExpectSameAsSvd(RandomMatrix(6, 4, &rng), nullptr, nullptr, "tall"));
  p.Compute(RandomMatrix(6, 4, &rng));
  EXPECT_EQ(p.rank(), 4);
  EXPECT_LT(p.projection().cwiseAbs().maxCoeff(), 1e-12);
  // A matrix that is positive definite only in rounding: rows equal to
  // 1e-9 apart.
  Eigen::MatrixXd close(2, 5);
  close << v, v + 1e-9 * RandomMatrix(1, 5, &rng);
  EXPECT_FALSE(ExpectSameAsSvd(close, nullptr, nullptr, "near-equal rows"));
}

TEST(NullSpaceCholeskyTest, ShippedRobotsAtRandomAndSingularConfigurations) {
  Random rng(14);
  for (const std::string& urdf : test::ShippedRobots()) {
    const RobotModel robot = RobotModel::FromUrdfFile(urdf);
    // The planar arm moves in the x–y plane: its z and x/y-orientation
    // rows are zero, so only x, y and the z rotation make full-rank rows.
    const bool planar = robot.dof() == 3;
    std::vector<std::string> names =
        planar ? std::vector<std::string>{"hand_x", "hand_y", "hand_x+hand_y",
                                          "hand_pose"}
               : std::vector<std::string>{"hand", "hand_z+hand_orientation",
                                          "hand_pose", "hand_x",
                                          "hand_pose+link:" + robot.links()[4]};
    int cholesky = 0, total = 0;
    for (const std::string& name : names) {
      const RobotConstraint c = RobotConstraint::Parse(name, robot);
      Eigen::MatrixXd j;
      for (int trial = 0; trial < 40; ++trial) {
        // Trial 0: every joint at 0 (the planar arm straight along x, where
        // hand_x's row vanishes).
        const Eigen::VectorXd q = trial == 0
                                      ? Eigen::VectorXd::Zero(robot.dof())
                                      : test::RandomConfiguration(robot, &rng);
        c.Jacobian(robot, q, &j);
        const bool fast =
            ExpectSameAsSvd(j, nullptr, nullptr, urdf + " " + name);
        if (trial == 0 && planar && name != "hand_y") {
          EXPECT_FALSE(fast) << urdf << " straight, " << name;
        }
        cholesky += fast;
        ++total;
      }
    }
    // The fast path is the usual one at random configurations (the 9-row
    // union on a 7-joint arm and the planar hand_pose never take it).
    EXPECT_GT(cholesky, total / 2) << urdf;
  }
}

}  // namespace
}  // namespace nullspace
