// Bad arguments to the public C++ API throw std::invalid_argument, so that
// a host program (a robot controller linking the library) can catch them;
// before issue 15 they were CHECKs that aborted the process. Each call
// below aborted the test binary before the fix.
#include <gtest/gtest.h>

#include <limits>
#include <stdexcept>

#include "solvers/selection/kmeans.h"
#include <nullspace/datasets/simulation/force_control.h>
#include <nullspace/datasets/simulation/null_space_projection.h>
#include <nullspace/models/gaussian_rbf.h>
#include <nullspace/models/local_linear_policy.h>
#include <nullspace/models/rbf_policy.h>
#include <nullspace/models/rbf_potential.h>

namespace nullspace {

using internal::KMeansCentres;

namespace {

const double kNan = std::numeric_limits<double>::quiet_NaN();

GaussianRbf TwoCentres() { return GaussianRbf(RowMatrix::Identity(2, 2), 0.5); }

TEST(ApiArguments, GaussianRbf) {
  EXPECT_THROW(GaussianRbf(RowMatrix(0, 2), 1.0), std::invalid_argument);
  EXPECT_THROW(GaussianRbf(RowMatrix::Identity(2, 2), 0.0),
               std::invalid_argument);
  EXPECT_THROW(GaussianRbf(RowMatrix::Identity(2, 2), -1.0),
               std::invalid_argument);
  EXPECT_THROW(GaussianRbf(RowMatrix::Identity(2, 2), 1e-300),
               std::invalid_argument);  // 1/σ² overflows
  EXPECT_THROW(GaussianRbf(RowMatrix::Constant(2, 2, kNan), 1.0),
               std::invalid_argument);
  EXPECT_NO_THROW(TwoCentres());
}

TEST(ApiArguments, RbfPotential) {
  EXPECT_THROW(RbfPotential(TwoCentres(), VectorXd::Ones(3)),
               std::invalid_argument);
  EXPECT_THROW(RbfPotential(TwoCentres(), VectorXd::Constant(2, kNan)),
               std::invalid_argument);
  const RbfPotential ok(TwoCentres(), VectorXd::Ones(2));
  EXPECT_EQ(ok.dim(), 2);
}

TEST(ApiArguments, RbfPolicy) {
  EXPECT_THROW(RbfPolicy(TwoCentres(), RowMatrix::Ones(2, 3), true),
               std::invalid_argument);
  EXPECT_THROW(RbfPolicy(TwoCentres(), RowMatrix::Ones(1, 2), false),
               std::invalid_argument);
  EXPECT_NO_THROW(RbfPolicy(TwoCentres(), RowMatrix::Ones(2, 2), true));
}

TEST(ApiArguments, LocalLinearPolicy) {
  const RowMatrix centres = RowMatrix::Identity(2, 2);
  EXPECT_THROW(LocalLinearPolicy(centres, 1.0, RowMatrix::Ones(4, 2)),
               std::invalid_argument);  // needs K(D+1) = 6 rows
  EXPECT_THROW(LocalLinearPolicy(centres, 0.0, RowMatrix::Ones(6, 2)),
               std::invalid_argument);
  EXPECT_THROW(LocalLinearPolicy(RowMatrix(0, 2), 1.0, RowMatrix(0, 2)),
               std::invalid_argument);
  EXPECT_NO_THROW(LocalLinearPolicy(centres, 1.0, RowMatrix::Ones(6, 2)));
}

TEST(ApiArguments, KMeansCentres) {
  EXPECT_THROW(KMeansCentres(RowMatrix(0, 2), 3), std::invalid_argument);
  EXPECT_THROW(KMeansCentres(RowMatrix::Ones(5, 2), 0), std::invalid_argument);
  RowMatrix bad = RowMatrix::Ones(5, 2);
  bad(2, 1) = kNan;
  EXPECT_THROW(KMeansCentres(bad, 2), std::invalid_argument);
  EXPECT_EQ(KMeansCentres(RowMatrix::Ones(5, 2), 3).rows(), 1);
}

TEST(ApiArguments, NullSpaceProjection) {
  NullSpaceProjection p;
  const Eigen::MatrixXd j = Eigen::MatrixXd::Ones(1, 3);
  EXPECT_THROW(p.ComputeWeighted(j, Eigen::MatrixXd::Identity(2, 2)),
               std::invalid_argument);
  EXPECT_THROW(p.ComputeWeighted(j, -Eigen::MatrixXd::Identity(3, 3)),
               std::invalid_argument);  // not positive definite
  EXPECT_NO_THROW(p.ComputeWeighted(j, Eigen::MatrixXd::Identity(3, 3)));
}

TEST(ApiArguments, ComputeForceCommand) {
  const Eigen::MatrixXd a = Eigen::MatrixXd::Ones(1, 2);
  const Eigen::VectorXd f = Eigen::VectorXd::Zero(2),
                        b = Eigen::VectorXd::Zero(1);
  EXPECT_THROW(ComputeForceCommand(-Eigen::MatrixXd::Identity(2, 2), f, a, b,
                                   ForceWeighting::kRac),
               std::invalid_argument);
  EXPECT_THROW(
      ComputeForceCommand(Eigen::MatrixXd::Identity(2, 2),
                          Eigen::VectorXd::Zero(3), a, b, ForceWeighting::kRac),
      std::invalid_argument);
}

}  // namespace
}  // namespace nullspace
