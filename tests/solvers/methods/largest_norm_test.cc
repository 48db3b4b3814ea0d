// Lemma 3.1: the largest observed norm is the closest observation to the
// policy (exactly, for orthogonal projections), and the iterative training
// scheme built on it moves a plain regression's estimate towards the true
// policy.
#include "solvers/methods/largest_norm.h"

#include <gtest/gtest.h>

#include <cstdio>

#include "tests/policy/policy_test_data.h"
#include <nullspace/base/error.h>
#include <nullspace/base/random.h>
#include <nullspace/datasets/metrics.h>

namespace nullspace {

using internal::LargestNormOptions;
using internal::LargestNormTraining;
using internal::SelectLargestNorm;
using internal::TrainWithLargestNorm;

namespace {

using test::RandomProjection;

TEST(LargestNorm, LargestNormIsClosestToThePolicy) {
  Random rng(5);
  const int dim = 6, points = 40, per = 5;
  RowMatrix x(points * per, dim), u(points * per, dim), a(points * per, dim);
  for (int p = 0; p < points; ++p) {
    const VectorXd state = VectorXd::Random(dim);
    const VectorXd policy = VectorXd::Random(dim);
    for (int i = 0; i < per; ++i) {
      const int rank =
          static_cast<int>(rng.UniformInt(dim));  // 0: unconstrained
      const VectorXd obs =
          rank == 0 ? policy
                    : VectorXd(RandomProjection(dim, rank, rng) * policy);
      x.row(p * per + i) = state.transpose();
      u.row(p * per + i) = obs.transpose();
      a.row(p * per + i) = policy.transpose();
    }
  }
  const std::vector<int64_t> kept = SelectLargestNorm(x, u, 0.0);
  ASSERT_EQ(kept.size(), static_cast<size_t>(points));
  for (int64_t k : kept) {
    const int p = static_cast<int>(k / per);
    const double chosen = (a.row(k) - u.row(k)).norm();
    for (int i = 0; i < per; ++i) {
      const int64_t row = p * per + i;
      // Pythagoras: ‖a − N a‖² = ‖a‖² − ‖N a‖².
      EXPECT_NEAR((a.row(row) - u.row(row)).squaredNorm(),
                  a.row(row).squaredNorm() - u.row(row).squaredNorm(), 1e-12);
      EXPECT_LE(chosen, (a.row(row) - u.row(row)).norm() + 1e-12);
    }
  }
}

TEST(LargestNorm, RadiusDefinesTheNeighbourhood) {
  RowMatrix x(3, 1), u(3, 1);
  x << 0.0, 0.05, 1.0;
  u << 1.0, 2.0, 0.5;
  EXPECT_EQ(SelectLargestNorm(x, u, 0.0), (std::vector<int64_t>{0, 1, 2}));
  EXPECT_EQ(SelectLargestNorm(x, u, 0.1), (std::vector<int64_t>{1, 2}));
  EXPECT_EQ(SelectLargestNorm(x, u, 2.0), (std::vector<int64_t>{1}));
}

// 3-D states, a smooth rotational policy, each sample under a random
// constraint of rank 0 (none), 1 or 2.
TEST(LargestNorm, IterativeTrainingMovesTheEstimateTowardsThePolicy) {
  Random rng(17);
  const int n = 600, dim = 3;
  auto policy = [](const VectorXd& x) {
    VectorXd a(3);
    a << -x(1) + 0.5, x(0), 0.3 * std::sin(2.0 * x(2)) + 1.0;
    return a;
  };
  RowMatrix x(n, dim), u(n, dim);
  for (int i = 0; i < n; ++i) {
    VectorXd s(dim);
    for (int d = 0; d < dim; ++d) s(d) = rng.Uniform(-1.0, 1.0);
    const int rank = static_cast<int>(rng.UniformInt(3));
    const VectorXd a = policy(s);
    VectorXd obs =
        rank == 0 ? a : VectorXd(RandomProjection(dim, rank, rng) * a);
    for (int d = 0; d < dim; ++d) obs(d) += 0.005 * rng.Normal();
    x.row(i) = s.transpose();
    u.row(i) = obs.transpose();
  }
  RowMatrix test_x(300, dim), test_a(300, dim);
  for (int i = 0; i < 300; ++i) {
    VectorXd s(dim);
    for (int d = 0; d < dim; ++d) s(d) = 0.9 * rng.Uniform(-1.0, 1.0);
    test_x.row(i) = s.transpose();
    test_a.row(i) = policy(s).transpose();
  }
  auto nupe = [&](const PolicyModel& m) {
    return Nupe(test_a, m.EvaluateRows(test_x));
  };
  LargestNormOptions options;
  options.fit.centres = 60;
  const LargestNormTraining t = TrainWithLargestNorm(x, u, options);
  ASSERT_GE(t.models.size(), 2u);
  std::vector<double> errors;
  for (const auto& m : t.models) errors.push_back(nupe(*m));
  for (size_t i = 0; i < errors.size(); ++i) {
    std::printf("[ largest-norm ] fit %zu: %lld samples, test nUPE %.4f\n", i,
                static_cast<long long>(t.history[i].kept), errors[i]);
  }
  std::printf("%s", t.report.c_str());
  // The plain regression is biased towards the constrained observations;
  // the scheme converges and cuts its error tenfold (measured 0.377 → 0.005).
  EXPECT_TRUE(t.converged);
  EXPECT_LT(errors.back(), 0.1 * errors.front());
  EXPECT_LT(errors[1], errors[0]);
  EXPECT_LT(t.kept.size(), static_cast<size_t>(n));
}

TEST(LargestNorm, AllZeroActionsAreAnInputError) {
  RowMatrix x = RowMatrix::Random(5, 2), u = RowMatrix::Zero(5, 2);
  EXPECT_THROW(TrainWithLargestNorm(x, u, {}, "zeros.csv"), InputError);
}

}  // namespace
}  // namespace nullspace
