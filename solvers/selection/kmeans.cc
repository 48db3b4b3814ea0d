#include "solvers/selection/kmeans.h"

#include <glog/logging.h>

#include <algorithm>
#include <cmath>
#include <cstring>
#include <limits>
#include <numeric>
#include <vector>

#include "base/argument_check.h"
#include "base/parallel_for.h"
#include "base/simd_dispatch.h"
#include <nullspace/base/random.h>
#include <nullspace/models/gaussian_rbf.h>

namespace nullspace::internal {
namespace {

// The distance loops below are NULLSPACE_SIMD_CLONES_EXACT
// (base/simd_dispatch.h): vectorised per CPU, yet rounded alike on every
// CPU, so the centres do not depend on the machine.

// The nearest centre to a point: the first index of the smallest squared
// distance, the smallest and the second smallest (the smallest of the
// others; ∞ with one centre).
struct Nearest {
  int index;
  double first, second;
};

// Eight doubles (GCC's vector extension): one AVX-512 register, two AVX2
// ones or four SSE2 ones, whatever the clone.
typedef double Lanes __attribute__((vector_size(64)));

// Centres per block of NearestCentre: four vectors of distances stay in
// registers while they are summed over the dimensions.
constexpr int kBlockCentres = 32;

// The centres' coordinates dimension-major with a row stride that is a
// multiple of 8, the padding centres at +∞ (their distances are +∞, so they
// are never the nearest nor the second nearest).
int CentreStride(int k) { return (k + 7) / 8 * 8; }

// Folds eight distances of centres j … j+7 into one lane group's smallest,
// its first index (as doubles: one width) and second smallest.
// (Inlined into every clone of NearestCentre, not cloned itself: a clone
// would be called through the CPU dispatch.)
inline __attribute__((always_inline)) void FoldLanes(const Lanes& distance,
                                                     double j, Lanes* first,
                                                     Lanes* second,
                                                     Lanes* index) {
  const Lanes offsets = {0, 1, 2, 3, 4, 5, 6, 7};
  const auto smaller = distance < *first;
  *second = smaller ? *first : (distance < *second ? distance : *second);
  *index = smaller ? offsets + j : *index;
  *first = smaller ? distance : *first;
}

// sum[g] = squared distances from x to centres j + 8g … j + 8g + 7 for
// g < G (by_dim: dim × stride), summed over d in order, exactly as
// SquaredDistance (inlined like FoldLanes).
template <int G>
inline __attribute__((always_inline)) void SumSquaredDistances(
    const double* by_dim, int stride, int j, int dim, const double* x,
    Lanes* sum) {
  for (int g = 0; g < G; ++g) {
    Lanes c;
    std::memcpy(&c, by_dim + j + 8 * g, sizeof(c));
    const Lanes diff = c - x[0];
    sum[g] = diff * diff;  // = 0 + diff², as SquaredDistance starts
  }
  for (int d = 1; d < dim; ++d) {
    const double* row = by_dim + static_cast<size_t>(d) * stride + j;
    for (int g = 0; g < G; ++g) {
      Lanes c;
      std::memcpy(&c, row + 8 * g, sizeof(c));
      const Lanes diff = c - x[d];
      sum[g] += diff * diff;
    }
  }
}

// Lane by lane minimum into `a`, and the smallest lane (inlined like
// FoldLanes).
inline __attribute__((always_inline)) void KeepSmaller(Lanes* a,
                                                       const Lanes& b) {
  *a = b < *a ? b : *a;
}
inline __attribute__((always_inline)) double LowestLane(const Lanes& a) {
  double m = a[0];
  for (int l = 1; l < 8; ++l) m = a[l] < m ? a[l] : m;
  return m;
}

// The nearest of k >= 1 centres (by_dim: dim × stride, see CentreStride) to
// point x. The distances are summed over d in order, exactly as
// SquaredDistance, in registers, 32 centres at a time; each lane keeps its
// two smallest and the first index of its smallest, and the lanes are
// merged at the end (the minimum and the first index among equal minima do
// not depend on the lane count).
NULLSPACE_SIMD_CLONES_EXACT Nearest NearestCentre(const double* by_dim, int k,
                                                  int dim, const double* x) {
  constexpr double kInf = std::numeric_limits<double>::infinity();
  constexpr int kGroups = kBlockCentres / 8;
  const int stride = CentreStride(k);
  Lanes first[kGroups], second[kGroups], index[kGroups];
  for (int g = 0; g < kGroups; ++g) {
    for (int l = 0; l < 8; ++l) {
      first[g][l] = second[g][l] = kInf;
      index[g][l] = 0.0;
    }
  }
  int j = 0;
  for (; j + kBlockCentres <= stride; j += kBlockCentres) {
    Lanes sum[kGroups];
    SumSquaredDistances<kGroups>(by_dim, stride, j, dim, x, sum);
    for (int g = 0; g < kGroups; ++g) {
      FoldLanes(sum[g], j + 8 * g, &first[g], &second[g], &index[g]);
    }
  }
  for (; j < stride; j += 8) {  // the last 8-centre groups
    Lanes sum;
    SumSquaredDistances<1>(by_dim, stride, j, dim, x, &sum);
    FoldLanes(sum, j, &first[0], &second[0], &index[0]);
  }
  // Across the lanes: the smallest, first by index among equal ones; the
  // second is the smallest of all the rest.
  Lanes smallest = first[0];
  for (int g = 1; g < kGroups; ++g) KeepSmaller(&smallest, first[g]);
  // When every distance is +∞ (overflow) or NaN, no lane took one: every
  // lane is still at +∞ with index 0, and centre 0 is the nearest.
  Nearest out{0, LowestLane(smallest), kInf};
  const Lanes none = kInf - Lanes{};  // +∞ in every lane
  Lanes at = none;
  for (int g = 0; g < kGroups; ++g) {
    KeepSmaller(&at, first[g] == out.first ? index[g] : none);
  }
  const double chosen = LowestLane(at);
  out.index = static_cast<int>(chosen);
  Lanes rest = none;
  for (int g = 0; g < kGroups; ++g) {
    const auto is_chosen = (first[g] == out.first) & (index[g] == chosen);
    KeepSmaller(&rest, second[g]);
    KeepSmaller(&rest, is_chosen ? none : first[g]);
  }
  out.second = LowestLane(rest);
  return out;
}

// distance[i] = squared distance from c to point i, the n points given
// dimension-major (dim × n) so that the loops run over them; summed over d
// in order, exactly as SquaredDistance.
NULLSPACE_SIMD_CLONES_EXACT void SquaredDistances(const double* by_dim,
                                                  int64_t n, int dim,
                                                  const double* c,
                                                  double* distance) {
  for (int64_t i = 0; i < n; ++i) {
    const double diff = by_dim[i] - c[0];
    distance[i] = diff * diff;  // = 0 + diff², as SquaredDistance starts
  }
  for (int d = 1; d < dim; ++d) {
    const double* coordinate = by_dim + static_cast<size_t>(d) * n;
    for (int64_t i = 0; i < n; ++i) {
      const double diff = coordinate[i] - c[d];
      distance[i] += diff * diff;
    }
  }
}

// Assigns points [begin, end) to their nearest centre (the first of equal
// ones), the centres given dimension-major (D × CentreStride(k), padded with
// +∞) so that the loop over them vectorises; the distances are summed over d
// in order, exactly as SquaredDistance. When `bounds` is set, also writes for
// each point i bounds[2i] = the distance to its centre and bounds[2i+1] = the
// distance to the nearest other one (∞ with one centre). Points with skip[i]
// set are left alone (null: none). Returns whether an assignment changed.
NULLSPACE_SIMD_CLONES_EXACT bool AssignRange(const ConstRowMatrixRef& points,
                                         const std::vector<double>& by_dim,
                                         int k, int64_t begin, int64_t end,
                                         const char* skip, int* assignment,
                                         double* bounds) {
  const int dim = static_cast<int>(points.cols());
  bool changed = false;
  for (int64_t i = begin; i < end; ++i) {
    if (skip != nullptr && skip[i]) continue;
    const Nearest nearest =
        NearestCentre(by_dim.data(), k, dim, points.row(i).data());
    if (assignment[i] != nearest.index) {
      assignment[i] = nearest.index;
      changed = true;
    }
    if (bounds != nullptr) {
      bounds[2 * i] = std::sqrt(nearest.first);
      bounds[2 * i + 1] = std::sqrt(nearest.second);
    }
  }
  return changed;
}

// Hamerly's bounds (Hamerly 2010, "Making k-means even faster"): after the
// centres moved by `moved`, a point whose distance to its centre (upper
// bound, grown by that centre's move) is below both half the distance from
// its centre to the nearest other centre and the distance to every other
// centre (lower bound, shrunk by the largest other move) cannot change its
// assignment, and its distances are not recomputed. `margin` keeps near
// ties (within rounding of the bounds) on the exact computation, so the
// assignments are those of plain Lloyd iterations. Marks in skip[i] the
// points that keep their centre.
void PruneWithBounds(const RowMatrix& centres, const std::vector<double>& moved,
                     int64_t n, double margin, const int* assignment,
                     double* bounds, char* skip) {
  const int k = static_cast<int>(centres.rows());
  const int dim = static_cast<int>(centres.cols());
  // Half the distance from each centre to its nearest other one.
  std::vector<double> half(k, std::numeric_limits<double>::infinity());
  for (int a = 0; a < k; ++a) {
    for (int b = a + 1; b < k; ++b) {
      const double d = std::sqrt(SquaredDistance(centres.row(a).data(),
                                                 centres.row(b).data(), dim)) /
                       2.0;
      half[a] = std::min(half[a], d);
      half[b] = std::min(half[b], d);
    }
  }
  // The largest move, and the largest among the others for its centre.
  int largest = 0;
  for (int j = 1; j < k; ++j) {
    if (moved[j] > moved[largest]) largest = j;
  }
  double runner_up = 0.0;
  for (int j = 0; j < k; ++j) {
    if (j != largest) runner_up = std::max(runner_up, moved[j]);
  }
  for (int64_t i = 0; i < n; ++i) {
    const int a = assignment[i];
    double& upper = bounds[2 * i];
    double& lower = bounds[2 * i + 1];
    upper += moved[a];
    lower -= a == largest ? runner_up : moved[largest];
    skip[i] = upper + margin < std::max(half[a], lower);
  }
}

}  // namespace

RowMatrix KMeansCentres(const ConstRowMatrixRef& all_points, int count,
                        const KMeansOptions& options) {
  RequireArgument(all_points.rows() >= 1 && all_points.cols() >= 1,
                  "KMeansCentres: at least one point needed");
  RequireArgument(count >= 1, "KMeansCentres: count must be >= 1");
  RequireArgument(all_points.allFinite(),
                  "KMeansCentres: points must be finite");
  Random rng(options.seed);
  const int dim = static_cast<int>(all_points.cols());

  // A fixed random subset bounds the cost.
  RowMatrix subset;
  if (options.max_points > 0 && all_points.rows() > options.max_points) {
    std::vector<int64_t> order(all_points.rows());
    std::iota(order.begin(), order.end(), 0);
    rng.Shuffle(&order);
    order.resize(options.max_points);
    std::sort(order.begin(), order.end());
    subset.resize(options.max_points, dim);
    for (int64_t i = 0; i < options.max_points; ++i) {
      subset.row(i) = all_points.row(order[i]);
    }
  }
  const ConstRowMatrixRef points =
      subset.rows() > 0 ? ConstRowMatrixRef(subset) : all_points;
  const int64_t n = points.rows();

  // k-means++ seeding.
  std::vector<double> points_by_dim(static_cast<size_t>(n) * dim);
  for (int64_t i = 0; i < n; ++i) {
    for (int d = 0; d < dim; ++d) points_by_dim[d * n + i] = points(i, d);
  }
  std::vector<double> scratch(n);
  std::vector<int64_t> chosen;
  chosen.reserve(count);
  std::vector<double> nearest(n, std::numeric_limits<double>::infinity());
  chosen.push_back(rng.UniformInt(n));
  while (static_cast<int>(chosen.size()) < count) {
    SquaredDistances(points_by_dim.data(), n, dim,
                     points.row(chosen.back()).data(), scratch.data());
    double total = 0.0;
    for (int64_t i = 0; i < n; ++i) {
      nearest[i] = std::min(nearest[i], scratch[i]);
      total += nearest[i];
    }
    if (!(total > 0.0)) break;  // every point coincides with a centre
    double target = rng.Uniform() * total;
    int64_t pick = -1;
    for (int64_t i = 0; i < n; ++i) {
      if (nearest[i] <= 0.0) continue;
      pick = i;
      target -= nearest[i];
      if (target <= 0.0) break;
    }
    CHECK_GE(pick, 0);
    chosen.push_back(pick);
  }
  const int k = static_cast<int>(chosen.size());
  RowMatrix centres(k, dim);
  for (int j = 0; j < k; ++j) centres.row(j) = points.row(chosen[j]);

  // Lloyd iterations.
  std::vector<int> assignment(n, -1);
  RowMatrix sums(k, dim);
  std::vector<int64_t> sizes(k);
  const int64_t min_points_per_worker = 1000;
  const int workers =
      ParallelWorkers(n, options.threads, min_points_per_worker);
  const int stride = CentreStride(k);
  std::vector<double> by_dim(static_cast<size_t>(stride) * dim,
                             std::numeric_limits<double>::infinity());
  // Distance bounds per point (Hamerly), and how far each centre moved.
  std::vector<double> bounds;
  std::vector<char> skip;
  std::vector<double> moved(k, 0.0);
  double margin = 0.0;
  if (options.bounds) {
    bounds.assign(2 * static_cast<size_t>(n), 0.0);
    skip.assign(n, 0);
    // Rounding in the distances and their bounds is relative to the
    // coordinates' size.
    margin = 1e-9 * (points.cwiseAbs().maxCoeff() + 1e-300);
  }
  for (int iteration = 0; iteration < options.iterations; ++iteration) {
    for (int j = 0; j < k; ++j)
      for (int d = 0; d < dim; ++d) by_dim[d * stride + j] = centres(j, d);
    if (options.bounds && iteration > 0) {
      PruneWithBounds(centres, moved, n, margin, assignment.data(),
                      bounds.data(), skip.data());
    }
    std::vector<char> changed_in(workers, 0);
    ParallelFor(n, options.threads, min_points_per_worker,
                [&](int64_t begin, int64_t end, int worker) {
                  changed_in[worker] = AssignRange(
                      points, by_dim, k, begin, end,
                      skip.empty() ? nullptr : skip.data(), assignment.data(),
                      bounds.empty() ? nullptr : bounds.data());
                });
    const bool changed =
        std::find(changed_in.begin(), changed_in.end(), 1) != changed_in.end();
    if (!changed) break;
    sums.setZero();
    std::fill(sizes.begin(), sizes.end(), 0);
    for (int64_t i = 0; i < n; ++i) {
      sums.row(assignment[i]) += points.row(i);
      ++sizes[assignment[i]];
    }
    for (int j = 0; j < k; ++j) {
      // An empty cluster keeps its centre (a data point, distinct).
      if (sizes[j] > 0) {
        const Eigen::RowVectorXd updated =
            sums.row(j) / static_cast<double>(sizes[j]);
        moved[j] = std::sqrt(
            SquaredDistance(updated.data(), centres.row(j).data(), dim));
        centres.row(j) = updated;
      } else {
        moved[j] = 0.0;
      }
    }
  }
  return centres;
}

int AutoCentreCount(int64_t equations, int dim) {
  const int64_t cap = std::min<int64_t>(60 * static_cast<int64_t>(dim), 500);
  const int64_t by_data = equations / 8;
  return static_cast<int>(std::max<int64_t>(1, std::min(cap, by_data)));
}

double MeanNearestCentreDistance(const RowMatrix& centres,
                                 const ConstRowMatrixRef& points) {
  const int k = static_cast<int>(centres.rows());
  const int dim = static_cast<int>(centres.cols());
  if (k == 1) {
    double s = 0.0;
    for (int64_t i = 0; i < points.rows(); ++i) {
      s += SquaredDistance(points.row(i).data(), centres.row(0).data(), dim);
    }
    const double rms = points.rows() > 0 ? std::sqrt(s / points.rows()) : 0.0;
    return rms > 0.0 ? rms : 1.0;
  }
  double total = 0.0;
  for (int j = 0; j < k; ++j) {
    double best = std::numeric_limits<double>::infinity();
    for (int i = 0; i < k; ++i) {
      if (i == j) continue;
      best = std::min(best, SquaredDistance(centres.row(i).data(),
                                            centres.row(j).data(), dim));
    }
    total += std::sqrt(best);
  }
  const double mean = total / k;
  return mean > 0.0 ? mean : 1.0;
}

}  // namespace nullspace::internal
