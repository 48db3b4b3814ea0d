// k-means++ placement of radial-basis centres over a set of points, and the
// data-driven defaults that go with it (how many centres, their spacing).
//
// Usage:
//   KMeansOptions options;  options.seed = spec.seed;
//   RowMatrix centres = KMeansCentres(data.x, AutoCentreCount(rows, D),
//                                     options);
//   double spacing = MeanNearestCentreDistance(centres);
//
// Seeding is k-means++ (Arthur & Vassilvitskii 2007): each new centre is a
// data point drawn with probability proportional to its squared distance to
// the nearest centre chosen so far; Lloyd iterations then refine. The result
// is deterministic for a given seed. Centres are always distinct: when the
// points have fewer distinct values than requested, fewer centres are
// returned (never duplicates, which would make the basis rank-deficient).
#ifndef NULLSPACE_SOLVERS_SELECTION_KMEANS_H_
#define NULLSPACE_SOLVERS_SELECTION_KMEANS_H_

#include <cstdint>

#include <nullspace/base/matrix.h>

namespace nullspace::internal {

struct KMeansOptions {
  // Lloyd iterations after the k-means++ seeding (stops early when no
  // assignment changes).
  int iterations = 25;
  // Seed of the random draws (seeding and subsampling).
  unsigned seed = 1;
  // At most this many points (a fixed random subset) are clustered; bounds
  // the cost on large data sets. 0: all points.
  int64_t max_points = 20000;
  // Skip the distances of points that provably keep their centre
  // (Hamerly's bounds); the centres are the same either way.
  bool bounds = true;
  // Threads for the assignment step (0: all cores). The result does not
  // depend on it.
  int threads = 0;
};

// Returns min(count, distinct points) centres (rows, same columns as
// `points`). Requires finite points, points.rows() >= 1 and count >= 1
// (std::invalid_argument otherwise).
RowMatrix KMeansCentres(const ConstRowMatrixRef& points, int count,
                        const KMeansOptions& options = {});

// The default number of centres for a linear-in-the-weights fit with
// `equations` scalar residual rows in dimension `dim`: grows with the data
// (one centre per 8 equations) and with the dimension, but is capped at
// 60·dim and at 500 so that the system stays well determined and the dense
// solve cheap. At least 1.
int AutoCentreCount(int64_t equations, int dim);

// Mean over centres of the distance to the nearest other centre — the
// natural length scale for Gaussian widths. With one centre, returns the RMS
// distance of `points` to it (or 1 when that is zero).
double MeanNearestCentreDistance(const RowMatrix& centres,
                                 const ConstRowMatrixRef& points);

}  // namespace nullspace::internal

#endif  // NULLSPACE_SOLVERS_SELECTION_KMEANS_H_
