// Metrics: known answers for nUPE, nCPE and the offset-free potential error.
#include <gtest/gtest.h>

#include <nullspace/base/error.h>
#include <nullspace/datasets/metrics.h>

namespace nullspace {
namespace {

TEST(Metrics, NupeKnownAnswer) {
  RowMatrix truth(4, 2), estimate(4, 2);
  truth << 1, 0, -1, 0, 0, 2, 0, -2;
  // Σ_d var_d: var(x) = 0.5, var(y) = 2 → 2.5.
  estimate = truth;
  EXPECT_EQ(Nupe(truth, estimate), 0.0);
  estimate(0, 0) += 1.0;  // squared error 1 → 1 / (4 · 2.5) = 0.1
  EXPECT_DOUBLE_EQ(Nupe(truth, estimate), 0.1);
  // Predicting the mean everywhere gives exactly 1.
  RowMatrix mean = RowMatrix::Zero(4, 2);
  EXPECT_DOUBLE_EQ(Nupe(truth, mean), 1.0);
}

TEST(Metrics, NcpeOnlyCountsTheConstrainedPart) {
  RowMatrix truth(2, 2), estimate(2, 2), projection(2, 4);
  truth << 1, 1, -1, -1;
  // N projects onto the first axis for both samples.
  projection << 1, 0, 0, 0, 1, 0, 0, 0;
  estimate = truth;
  estimate(0, 1) += 5.0;  // error orthogonal to the projection: invisible
  EXPECT_EQ(Ncpe(truth, estimate, projection), 0.0);
  estimate(1, 0) += 1.0;  // N a = (1,0), (−1,0): Σ var = 1 → 1 / (2 · 1)
  EXPECT_DOUBLE_EQ(Ncpe(truth, estimate, projection), 0.5);
}

TEST(Metrics, PotentialErrorIgnoresOffset) {
  VectorXd truth(4), estimate(4);
  truth << 0, 1, 2, 3;
  estimate = truth.array() + 10.0;
  EXPECT_NEAR(PotentialError(truth, estimate), 0.0, 1e-15);
  estimate(0) += 4.0;  // differences 14,10,10,10 → mean 11, RMS sqrt(12/4)
  EXPECT_DOUBLE_EQ(PotentialError(truth, estimate), std::sqrt(3.0));
}

TEST(Metrics, ConstantTruthIsAnErrorNotNaN) {
  RowMatrix truth = RowMatrix::Ones(3, 2);
  EXPECT_THROW(Nupe(truth, truth), InputError);
}

}  // namespace
}  // namespace nullspace
