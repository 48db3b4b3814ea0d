// The policy fit's vectorised features (solvers/methods/policy_features.h)
// against the model's own (RbfPolicy::Features), normalised or not, near
// and far from the centres.
#include "solvers/methods/policy_features.h"

#include <gtest/gtest.h>

#include <cmath>

#include <nullspace/base/random.h>
#include <nullspace/models/rbf_policy.h>

namespace nullspace {

using internal::PolicyFeatures;

namespace {

TEST(PolicyFeatures, EqualTheRbfPolicysFeatures) {
  Random rng(17);
  const int k = 37, dim = 7;  // not a multiple of any vector width
  RowMatrix centres(k, dim);
  for (Eigen::Index i = 0; i < centres.size(); ++i) {
    centres.data()[i] = rng.Normal();
  }
  for (bool normalised : {true, false}) {
    for (double width : {0.3, 1.7, 25.0}) {
      const RbfPolicy model(GaussianRbf(centres, width),
                            RowMatrix::Zero(k, dim), normalised);
      const PolicyFeatures features(centres, width, normalised);
      ASSERT_EQ(features.size(), k);
      for (int trial = 0; trial < 50; ++trial) {
        VectorXd x(dim);
        // Mostly near the centres; some far enough for every Gaussian to
        // underflow (the normalised features' uniform fallback).
        const double spread = trial % 10 == 9 ? 1e3 : 2.0;
        for (int d = 0; d < dim; ++d) x(d) = spread * rng.Normal();
        VectorXd expected(k), got(k);
        model.Features(x.data(), expected.data());
        features(x.data(), got.data());
        for (int i = 0; i < k; ++i) {
          EXPECT_NEAR(got(i), expected(i),
                      1e-14 * std::abs(expected(i)) + 1e-300)
              << "normalised " << normalised << " width " << width << " trial "
              << trial << " feature " << i;
        }
      }
    }
  }
}

TEST(PolicyFeatures, ExponentialIsWithinTwoUlpsOverItsRange) {
  // One centre at 0, σ = 1, unnormalised: the feature at x is exp(−x²/2),
  // swept over arguments 0…−708 and past (0 there, std::exp subnormal).
  RowMatrix centre = RowMatrix::Zero(1, 1);
  const PolicyFeatures features(centre, 1.0, false);
  for (double x = 0.0; x < 40.0; x += 0.0137) {
    double got = 0.0;
    features(&x, &got);
    const double expected = std::exp(-0.5 * (x * x));
    if (0.5 * x * x > 708.0) {
      EXPECT_EQ(got, 0.0) << x;
    } else {
      EXPECT_LE(std::abs(got - expected), 4.5e-16 * expected) << x;
    }
  }
}

}  // namespace
}  // namespace nullspace
