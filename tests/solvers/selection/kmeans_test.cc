#include "solvers/selection/kmeans.h"

#include <gtest/gtest.h>

#include <set>
#include <tuple>
#include <vector>

namespace nullspace {

using internal::AutoCentreCount;
using internal::KMeansCentres;
using internal::KMeansOptions;
using internal::MeanNearestCentreDistance;

namespace {

TEST(KMeansTest, FindsWellSeparatedClusters) {
  // Three tight clusters: k-means++ puts one centre in each.
  RowMatrix points(300, 2);
  const double means[3][2] = {{0, 0}, {5, 5}, {-5, 5}};
  Eigen::MatrixXd noise = Eigen::MatrixXd::Random(300, 2) * 0.1;
  for (int i = 0; i < 300; ++i) {
    points(i, 0) = means[i % 3][0] + noise(i, 0);
    points(i, 1) = means[i % 3][1] + noise(i, 1);
  }
  const RowMatrix centres = KMeansCentres(points, 3);
  ASSERT_EQ(centres.rows(), 3);
  std::set<int> found;
  for (int j = 0; j < 3; ++j) {
    for (int m = 0; m < 3; ++m) {
      if (std::hypot(centres(j, 0) - means[m][0], centres(j, 1) - means[m][1]) <
          0.1) {
        found.insert(m);
      }
    }
  }
  EXPECT_EQ(found.size(), 3u);
}

TEST(KMeansTest, IsDeterministicForASeed) {
  const RowMatrix points = RowMatrix::Random(200, 3);
  KMeansOptions a;
  a.seed = 5;
  EXPECT_EQ(KMeansCentres(points, 10, a), KMeansCentres(points, 10, a));
  KMeansOptions b;
  b.seed = 6;
  EXPECT_NE(KMeansCentres(points, 10, a), KMeansCentres(points, 10, b));
}

TEST(KMeansTest, BoundsSkipWorkButNotTheResult) {
  // Hamerly's bounds only skip distances that cannot change an assignment:
  // the centres equal plain Lloyd's, bit for bit, in low and high dimension,
  // for clustered data and far from the origin (rounding of the bounds).
  for (const auto& [n, dim, k, offset] :
       std::vector<std::tuple<int, int, int, double>>{
           {3000, 2, 40, 0.0}, {5000, 7, 200, 0.0}, {2000, 3, 60, 1e4}}) {
    RowMatrix points = RowMatrix::Random(n, dim);
    for (int i = 0; i < n; ++i) points.row(i) *= 1.0 + (i % 5);  // clusters
    points.array() += offset;
    KMeansOptions bounded;
    bounded.bounds = true;
    bounded.iterations = 40;
    KMeansOptions plain = bounded;
    plain.bounds = false;
    const RowMatrix a = KMeansCentres(points, k, bounded);
    const RowMatrix b = KMeansCentres(points, k, plain);
    EXPECT_EQ(a, b) << n << " points, D = " << dim << ", " << k << " centres";
    // Still a k-means: the centres moved away from the seeding's data points.
    int at_points = 0;
    for (int j = 0; j < a.rows(); ++j) {
      for (int i = 0; i < n; ++i) at_points += a.row(j) == points.row(i);
    }
    EXPECT_LT(at_points, k / 4);
  }
}

TEST(KMeansTest, LloydStepSendsTiesToTheFirstNearest) {
  // Integer grid points and seeds at grid points: many points are exactly
  // as far from two centres, and go to the first (lowest index); k = 29 is
  // one block of 32 lanes with 3 padding lanes, k = 45 one block and two
  // groups of eight.
  RowMatrix points(400, 2);
  for (int i = 0; i < 400; ++i) {
    points(i, 0) = i % 20;
    points(i, 1) = (i / 20) % 7;  // rows repeated: duplicate points too
  }
  for (const auto& [k, bounds] : std::vector<std::pair<int, bool>>{
           {29, true}, {29, false}, {45, true}, {45, false}}) {
    KMeansOptions options;
    options.bounds = bounds;
    options.iterations = 0;
    const RowMatrix seeds = KMeansCentres(points, k, options);
    options.iterations = 1;
    const RowMatrix step = KMeansCentres(points, k, options);
    // One Lloyd step from the seeds, summed in the same order.
    RowMatrix sums = RowMatrix::Zero(seeds.rows(), 2);
    std::vector<int> sizes(seeds.rows(), 0);
    int ties = 0;
    for (int i = 0; i < points.rows(); ++i) {
      int best = 0;
      double nearest = (points.row(i) - seeds.row(0)).squaredNorm();
      for (int j = 1; j < seeds.rows(); ++j) {
        const double d = (points.row(i) - seeds.row(j)).squaredNorm();
        ties += d == nearest;
        if (d < nearest) nearest = d, best = j;
      }
      sums.row(best) += points.row(i);
      ++sizes[best];
    }
    EXPECT_GT(ties, 20);
    for (int j = 0; j < seeds.rows(); ++j) {
      const RowMatrix expected =
          sizes[j] > 0 ? RowMatrix(sums.row(j) / sizes[j]) : seeds.row(j);
      EXPECT_EQ(expected, RowMatrix(step.row(j)))
          << "centre " << j << (bounds ? " (bounds)" : "");
    }
  }
}

TEST(KMeansTest, OverflowingDistancesStillAssignEveryPoint) {
  // Coordinates of 1e300: every squared distance is +∞; each point still
  // goes to a centre (the first), and the centres stay finite.
  const RowMatrix points = RowMatrix::Random(60, 3) * 1e300;
  for (int k : {3, 9, 40}) {
    const RowMatrix centres = KMeansCentres(points, k);
    EXPECT_GE(centres.rows(), 1);
    EXPECT_TRUE(centres.allFinite()) << k;
  }
}

TEST(KMeansTest, NeverReturnsDuplicateCentres) {
  RowMatrix points(50, 2);
  for (int i = 0; i < 50; ++i) {
    points(i, 0) = i % 4;  // four distinct points, repeated
    points(i, 1) = 0.0;
  }
  const RowMatrix centres = KMeansCentres(points, 10);
  EXPECT_EQ(centres.rows(), 4);
  for (int i = 0; i < centres.rows(); ++i)
    for (int j = i + 1; j < centres.rows(); ++j)
      EXPECT_GT((centres.row(i) - centres.row(j)).norm(), 0.5);
  EXPECT_EQ(KMeansCentres(RowMatrix::Zero(5, 3), 3).rows(), 1);
}

TEST(KMeansTest, SubsamplesLargeInputs) {
  const RowMatrix points = RowMatrix::Random(3000, 2);
  KMeansOptions options;
  options.max_points = 500;
  const RowMatrix centres = KMeansCentres(points, 20, options);
  EXPECT_EQ(centres.rows(), 20);
  EXPECT_LE(centres.cwiseAbs().maxCoeff(), 1.0);
}

TEST(KMeansTest, AutoCountGrowsWithDataAndIsCapped) {
  EXPECT_EQ(AutoCentreCount(0, 3), 1);
  EXPECT_EQ(AutoCentreCount(800, 3), 100);
  EXPECT_LT(AutoCentreCount(800, 3), AutoCentreCount(1400, 3));
  EXPECT_EQ(AutoCentreCount(1000000, 3), 180);
  EXPECT_EQ(AutoCentreCount(1000000, 20), 500);
  EXPECT_LE(AutoCentreCount(1000000, 2), AutoCentreCount(1000000, 3));
}

TEST(KMeansTest, MeanNearestCentreDistance) {
  RowMatrix centres(3, 1);
  centres << 0, 1, 3;
  // nearest distances 1, 1, 2
  EXPECT_DOUBLE_EQ(MeanNearestCentreDistance(centres, centres), 4.0 / 3.0);
  RowMatrix one(1, 1);
  one << 0;
  RowMatrix points(2, 1);
  points << 2, -2;
  EXPECT_DOUBLE_EQ(MeanNearestCentreDistance(one, points), 2.0);
}

}  // namespace
}  // namespace nullspace
