// Euclid reconstruction at scale (solvers/methods/euclid_reconstruction.h,
// solvers/methods/state_index.h): the per-point least squares on several
// threads give the single-threaded result bit for bit, and the sorting grouping
// of exactly equal states (tolerance 0) finds the same points as the tree's
// radius search (a tiny positive tolerance) in the same order.
#include <gtest/gtest.h>

#include "solvers/methods/euclid_reconstruction.h"
#include "solvers/methods/state_index.h"
#include <nullspace/base/random.h>
#include <nullspace/datasets/simulation/presets.h>

namespace nullspace {

using internal::EuclidOptions;
using internal::EuclidPoint;
using internal::EuclidReconstruction;
using internal::GroupStates;
using internal::ReconstructPolicy;
using internal::StateGroup;
using internal::StateIndex;

namespace {

Dataset Revisits(int points, unsigned seed) {
  RevisitOptions options;
  options.policy.kind = PolicyKind::kLimitCycle;
  options.dim = 4;
  options.points = points;
  options.seed = seed;
  Dataset data = GenerateRevisits(options);
  // Shuffle the rows: a point's visits are no longer consecutive.
  Random rng(seed);
  std::vector<int64_t> order(static_cast<size_t>(data.size()));
  for (size_t i = 0; i < order.size(); ++i) order[i] = static_cast<int64_t>(i);
  rng.Shuffle(&order);
  return data.Subset(order);
}

TEST(EuclidThreadsTest, ThreadCountDoesNotChangeTheReconstruction) {
  const Dataset data = Revisits(3000, 3);
  EuclidOptions one;
  one.threads = 1;
  EuclidOptions two = one;
  two.threads = 2;
  const EuclidReconstruction a = ReconstructPolicy(data.x, data.u, one);
  const EuclidReconstruction b = ReconstructPolicy(data.x, data.u, two);
  ASSERT_EQ(a.points.size(), 3000u);
  ASSERT_EQ(b.points.size(), a.points.size());
  EXPECT_EQ(a.Table(), b.Table());
  EXPECT_EQ(a.full_rank, b.full_rank);
  EXPECT_EQ(a.median_residual, b.median_residual);
  EXPECT_EQ(a.max_condition, b.max_condition);
  // And the points recover the policy (noise-free, D + 1 visits).
  int64_t close = 0;
  for (const EuclidPoint& p : a.points) {
    const VectorXd truth = data.a.row(p.rows[0]).transpose();
    if (p.rank == 4 && (p.policy - truth).norm() < 1e-8 * truth.norm() + 1e-12)
      ++close;
  }
  EXPECT_EQ(close, a.full_rank);
  EXPECT_GT(a.full_rank, 2900);
}

TEST(EuclidThreadsTest, SortedGroupingEqualsTheTreeSearch) {
  const Dataset data = Revisits(500, 5);
  const StateIndex index(data.x);
  const std::vector<StateGroup> sorted = GroupStates(index, 0.0);
  // Distinct uniform states are far apart: a tolerance far below their
  // spacing groups exactly the equal ones, through the tree.
  const std::vector<StateGroup> searched = GroupStates(index, 1e-12);
  ASSERT_EQ(sorted.size(), 500u);
  ASSERT_EQ(searched.size(), sorted.size());
  for (size_t g = 0; g < sorted.size(); ++g) {
    EXPECT_EQ(sorted[g].rows, searched[g].rows);
    // The tree's groups keep the mean state (may round in the last bit).
    EXPECT_LE((sorted[g].state - searched[g].state).norm(),
              1e-15 * sorted[g].state.norm());
    EXPECT_EQ(sorted[g].extent, 0.0);
  }
}

}  // namespace
}  // namespace nullspace
