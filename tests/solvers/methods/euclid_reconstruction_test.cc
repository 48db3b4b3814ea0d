// Theorem 3.1 as a solver: exact recovery on spanning noise-free data in 2…20
// dimensions, smooth growth of the error with noise, the minimum-norm
// (span) solution and flags for rank-deficient points, the degenerate cases
// and the k-d tree grouping of rows at the same state.
#include "solvers/methods/euclid_reconstruction.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>

#include "solvers/methods/state_index.h"
#include "tests/policy/policy_test_data.h"
#include <nullspace/base/random.h>

namespace nullspace {

using internal::EuclidOptions;
using internal::EuclidPoint;
using internal::EuclidReconstruction;
using internal::GroupStates;
using internal::ReconstructPolicy;
using internal::SolveEuclidPoint;
using internal::StateGroup;
using internal::StateIndex;

namespace {

using test::RandomProjection;

// `points` states in [−1,1]^D, each seen `per_point` times under random
// constraints of rank 1…D−1; rows shuffled. Policy a(x) = M x + b.
struct SpanningData {
  RowMatrix x, u, a;  // a: true policy per row
};

SpanningData MakeSpanning(int dim, int points, int per_point, double noise,
                          unsigned seed) {
  Random rng(seed);
  MatrixXd m(dim, dim);
  VectorXd b(dim);
  for (int i = 0; i < dim; ++i) {
    b(i) = rng.Uniform(-1.0, 1.0);
    for (int j = 0; j < dim; ++j) m(i, j) = rng.Uniform(-1.0, 1.0);
  }
  SpanningData data;
  const int n = points * per_point;
  data.x.resize(n, dim);
  data.u.resize(n, dim);
  data.a.resize(n, dim);
  std::vector<int> order(n);
  for (int i = 0; i < n; ++i) order[i] = i;
  rng.Shuffle(&order);
  for (int p = 0; p < points; ++p) {
    VectorXd x(dim);
    for (int d = 0; d < dim; ++d) x(d) = rng.Uniform(-1.0, 1.0);
    const VectorXd a = m * x + b;
    for (int i = 0; i < per_point; ++i) {
      const int row = order[p * per_point + i];
      const int rank = 1 + static_cast<int>(rng.UniformInt(dim - 1));
      VectorXd u = RandomProjection(dim, rank, rng) * a;
      for (int d = 0; d < dim; ++d) u(d) += noise * rng.Normal();
      data.x.row(row) = x.transpose();
      data.u.row(row) = u.transpose();
      data.a.row(row) = a.transpose();
    }
  }
  return data;
}

// Largest relative error ‖â − a‖/‖a‖ over the points.
double MaxRelativeError(const EuclidReconstruction& r, const SpanningData& d) {
  double worst = 0.0;
  for (const EuclidPoint& p : r.points) {
    const VectorXd a = d.a.row(p.rows[0]).transpose();
    worst = std::max(worst, (p.policy - a).norm() / a.norm());
  }
  return worst;
}

TEST(EuclidReconstruction, ExactOnSpanningNoiseFreeDataFrom2To20Dimensions) {
  for (int dim : {2, 3, 5, 7, 10, 15, 20}) {
    SCOPED_TRACE("D = " + std::to_string(dim));
    const SpanningData data = MakeSpanning(dim, 30, dim + 2, 0.0, 100 + dim);
    const EuclidReconstruction r = ReconstructPolicy(data.x, data.u);
    ASSERT_EQ(r.points.size(), 30u);
    EXPECT_EQ(r.full_rank, 30);
    for (const EuclidPoint& p : r.points) {
      EXPECT_EQ(p.rank, dim);
      EXPECT_EQ(p.count, dim + 2);
      EXPECT_LT(p.residual, 1e-12 * p.policy.norm());
      EXPECT_GE(p.condition, 1.0);
    }
    const double error = MaxRelativeError(r, data);
    EXPECT_LT(error, 1e-10);
    std::printf(
        "[ euclid ] D = %2d  max relative error %.2e  max condition %.3g\n",
        dim, error, r.max_condition);
  }
}

TEST(EuclidReconstruction, ErrorGrowsSmoothlyWithNoise) {
  const int dim = 5;
  double previous = 0.0;
  for (double noise : {1e-8, 1e-6, 1e-4, 1e-2}) {
    const SpanningData data = MakeSpanning(dim, 200, 12, noise, 7);
    const EuclidReconstruction r = ReconstructPolicy(data.x, data.u);
    double sum = 0.0;
    for (const EuclidPoint& p : r.points) {
      sum += (p.policy - data.a.row(p.rows[0]).transpose()).squaredNorm();
    }
    const double rms = std::sqrt(sum / r.points.size());
    std::printf(
        "[ euclid ] D = 5 noise %.0e: RMS error %.3e (ratio %.2f), "
        "median residual %.3e\n",
        noise, rms, rms / noise, r.median_residual);
    // Linear in the noise: error/noise roughly constant (the average
    // amplification by the points' condition numbers).
    EXPECT_GT(rms, 1.0 * noise);
    EXPECT_LT(rms, 100.0 * noise);
    if (previous > 0.0) {
      EXPECT_GT(rms / previous, 100.0 / 4);
      EXPECT_LT(rms / previous, 100.0 * 4);
    }
    EXPECT_GT(r.median_residual, 0.1 * noise);
    EXPECT_LT(r.median_residual, 10.0 * noise);
    previous = rms;
  }
}

TEST(EuclidReconstruction, RankDeficientPointGivesComponentInObservedSpan) {
  Random rng(3);
  const int dim = 6;
  VectorXd a = VectorXd::Random(dim);
  // Two observations under rank-4 constraints: the span has dimension ≤ 4.
  RowMatrix obs(2, dim);
  obs.row(0) = (RandomProjection(dim, 4, rng) * a).transpose();
  obs.row(1) = (RandomProjection(dim, 4, rng) * a).transpose();
  const EuclidPoint p = SolveEuclidPoint(obs);
  EXPECT_EQ(p.rank, 2);
  EXPECT_FALSE(p.full_rank());
  ASSERT_EQ(p.span.cols(), 2);
  // The minimum-norm solution is the orthogonal projection of a on the span.
  const VectorXd expected = p.span * (p.span.transpose() * a);
  EXPECT_LT((p.policy - expected).norm(), 1e-12 * a.norm());
  EXPECT_GT((p.policy - a).norm(), 1e-3);  // not the full policy
  EXPECT_LT(p.residual, 1e-12);
}

TEST(EuclidReconstruction, SingleObservationIsItsOwnReconstructionAndFlagged) {
  RowMatrix x(1, 3), u(1, 3);
  x << 0.1, 0.2, 0.3;
  u << 1.0, -2.0, 0.5;
  const EuclidReconstruction r = ReconstructPolicy(x, u);
  ASSERT_EQ(r.points.size(), 1u);
  EXPECT_EQ(r.points[0].rank, 1);
  EXPECT_LT((r.points[0].policy - u.row(0).transpose()).norm(), 1e-15);
  EXPECT_EQ(r.single_observation, 1);
  EXPECT_EQ(r.rank_deficient, 1);
  EXPECT_NE(r.Report().find("single observation"), std::string::npos);
}

TEST(EuclidReconstruction, ZeroActionsDuplicatesAndNearParallelConstraints) {
  RowMatrix x(7, 2), u(7, 2);
  // Point A: two zero actions only.
  x.row(0) << 0, 0;
  u.row(0) << 0, 0;
  x.row(1) << 0, 0;
  u.row(1) << 0, 0;
  // Point B: the same observation twice.
  x.row(2) << 1, 1;
  u.row(2) << 0.5, 0.5;
  x.row(3) << 1, 1;
  u.row(3) << 0.5, 0.5;
  // Point C: projections of a = (1, 1) on two nearly parallel lines.
  const Eigen::Vector2d a(1, 1);
  const Eigen::Vector2d n1 = Eigen::Vector2d(1, 0);
  const Eigen::Vector2d n2 = Eigen::Vector2d(1, 1e-9).normalized();
  x.row(4) << 2, 2;
  u.row(4) = (n1 * n1.dot(a)).transpose();
  x.row(5) << 2, 2;
  u.row(5) = (n2 * n2.dot(a)).transpose();
  // Point D: one zero, one not.
  x.row(6) << 3, 3;
  u.row(6) << 0, 0;
  const EuclidReconstruction r = ReconstructPolicy(x, u);
  ASSERT_EQ(r.points.size(), 4u);
  EXPECT_EQ(r.points[0].rank, 0);
  EXPECT_EQ(r.points[0].zero_actions, 2);
  EXPECT_EQ(r.points[0].policy.norm(), 0.0);
  EXPECT_EQ(r.points[1].rank, 1);
  EXPECT_EQ(r.points[1].duplicates, 1);
  EXPECT_EQ(r.points[2].rank, 2);
  EXPECT_GT(r.points[2].condition, 1e8);
  EXPECT_EQ(r.no_information, 2);
  EXPECT_EQ(r.zero_actions, 3);
  EXPECT_EQ(r.duplicates, 1);
  EXPECT_EQ(r.ill_conditioned, 1);
  const std::string report = r.Report();
  EXPECT_NE(report.find("u = 0"), std::string::npos);
  EXPECT_NE(report.find("repeat"), std::string::npos);
  EXPECT_NE(report.find("ill-conditioned"), std::string::npos);
  // The table has x, a, rank, count, condition, residual.
  const RowMatrix table = r.Table();
  ASSERT_EQ(table.cols(), 8);
  EXPECT_EQ(r.Columns()[4], "rank");
  EXPECT_EQ(r.Columns()[5], "count");
  EXPECT_EQ(table(0, 5), 2.0);
  EXPECT_TRUE(table.allFinite());
}

TEST(EuclidReconstruction, ManyRepeatsAtOnePoint) {
  // 20000 rows at one state: 4 distinct observations, each repeated.
  Random rng(8);
  const Eigen::Vector3d a(0.5, -1.0, 2.0);
  RowMatrix distinct(4, 3);
  for (int i = 0; i < 4; ++i) {
    distinct.row(i) = (RandomProjection(3, 1, rng) * a).transpose();
  }
  const int n = 20000;
  RowMatrix x = RowMatrix::Constant(n, 3, 0.125), u(n, 3);
  for (int i = 0; i < n; ++i) u.row(i) = distinct.row(i % 4);
  const EuclidReconstruction r = ReconstructPolicy(x, u);
  ASSERT_EQ(r.points.size(), 1u);
  EXPECT_EQ(r.points[0].count, n);
  EXPECT_EQ(r.points[0].rank, 3);
  EXPECT_EQ(r.duplicates, n - 4);
  EXPECT_LT((r.points[0].policy - a).norm(), 1e-12);
}

TEST(EuclidReconstruction, NonOrthogonalProjectionShowsInTheResidual) {
  // N = I − J⁺J with a weighted pseudo-inverse is not symmetric.
  const Eigen::RowVector2d j1(1.0, 0.3), j2(-0.4, 1.0);
  const Eigen::Matrix2d w_inv = Eigen::Vector2d(1.0, 4.0).asDiagonal();
  auto projection = [&](const Eigen::RowVector2d& j) {
    const Eigen::Vector2d pinv =
        w_inv * j.transpose() / (j * w_inv * j.transpose());
    return Eigen::Matrix2d(Eigen::Matrix2d::Identity() - pinv * j);
  };
  const Eigen::Vector2d a(1.0, 2.0);
  RowMatrix obs(2, 2);
  obs.row(0) = (projection(j1) * a).transpose();
  obs.row(1) = (projection(j2) * a).transpose();
  const EuclidPoint p = SolveEuclidPoint(obs);
  EXPECT_EQ(p.rank, 2);
  // Two equations, two unknowns: consistent but wrong; a third exposes it.
  RowMatrix three(3, 2);
  three.topRows(2) = obs;
  three.row(2) = (projection(Eigen::RowVector2d(1.0, 1.0)) * a).transpose();
  EXPECT_GT(SolveEuclidPoint(three).residual, 1e-3);
}

TEST(StateIndex, GroupsWithinToleranceIndependentOfRowOrder) {
  Random rng(11);
  const int points = 50, per = 4;
  RowMatrix x(points * per, 3);
  for (int p = 0; p < points; ++p) {
    const Eigen::RowVector3d c(rng.Uniform(-1.0, 1.0), rng.Uniform(-1.0, 1.0),
                               rng.Uniform(-1.0, 1.0));
    for (int i = 0; i < per; ++i) {
      x.row(p * per + i) = c + Eigen::RowVector3d(rng.Uniform(-1e-4, 1e-4),
                                                  rng.Uniform(-1e-4, 1e-4),
                                                  rng.Uniform(-1e-4, 1e-4));
    }
  }
  auto signature = [](const RowMatrix& states, double tolerance) {
    StateIndex index(states);
    std::vector<std::vector<double>> groups;
    for (const StateGroup& g : GroupStates(index, tolerance)) {
      groups.push_back({g.state(0), static_cast<double>(g.rows.size())});
    }
    std::sort(groups.begin(), groups.end());
    return groups;
  };
  const auto groups = signature(x, 1e-3);
  ASSERT_EQ(groups.size(), static_cast<size_t>(points));
  for (const auto& g : groups) EXPECT_EQ(g[1], per);
  // Reverse the rows: same points.
  RowMatrix reversed = x.colwise().reverse();
  const auto again = signature(reversed, 1e-3);
  ASSERT_EQ(again.size(), groups.size());
  for (size_t i = 0; i < groups.size(); ++i) {
    EXPECT_NEAR(again[i][0], groups[i][0], 1e-15);
    EXPECT_EQ(again[i][1], groups[i][1]);
  }
  // Tolerance 0: every jittered row is its own point.
  EXPECT_EQ(signature(x, 0.0).size(), static_cast<size_t>(points * per));
}

TEST(StateIndex, ToleranceZeroMeansExactlyEqual) {
  RowMatrix x(4, 2);
  const double next = std::nextafter(0.3, 1.0);
  x << 0.1, 0.3,  //
      0.1, next,  // one ulp away: a different point
      0.1, 0.3,   //
      1e-200, 0;  // differences whose squares underflow are still different
  RowMatrix y = x;
  y.row(3) << 0, 0;
  StateIndex index(x);
  const auto groups = GroupStates(index, 0.0);
  ASSERT_EQ(groups.size(), 3u);
  EXPECT_EQ(groups[0].rows, (std::vector<int64_t>{0, 2}));
  EXPECT_EQ(groups[0].state(1), 0.3);  // exact, not a rounded mean
  RowMatrix z(2, 2);
  z << 1e-200, 0, 0, 0;
  StateIndex tiny(z);
  EXPECT_EQ(GroupStates(tiny, 0.0).size(), 2u);
  // Many identical states in one tree.
  RowMatrix same = RowMatrix::Constant(2000, 3, 0.25);
  StateIndex many(same);
  const auto one = GroupStates(many, 0.0);
  ASSERT_EQ(one.size(), 1u);
  EXPECT_EQ(one[0].rows.size(), 2000u);
}

TEST(StateIndex, ChainedGroupsAreReported) {
  RowMatrix x(3, 1), u(3, 1);
  x << 0.0, 0.9, 1.8;  // a–b and b–c within 1, a–c not
  u << 1.0, 1.0, 1.0;
  EuclidOptions options;
  options.tolerance = 1.0;
  const EuclidReconstruction r = ReconstructPolicy(x, u, options);
  ASSERT_EQ(r.points.size(), 1u);
  EXPECT_EQ(r.chained, 1);
  EXPECT_NE(r.Report().find("chain"), std::string::npos);
}

}  // namespace
}  // namespace nullspace
