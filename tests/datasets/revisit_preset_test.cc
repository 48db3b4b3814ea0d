// The revisit preset (datasets/simulation/presets.h GenerateRevisits): every
// point is one exact state seen under different constraints, so Euclid
// reconstruction recovers the true policy there.
#include <gtest/gtest.h>

#include "solvers/methods/euclid_reconstruction.h"
#include <nullspace/base/error.h>
#include <nullspace/datasets/simulation/presets.h>

namespace nullspace {

using internal::EuclidPoint;
using internal::EuclidReconstruction;
using internal::ReconstructPolicy;

namespace {

TEST(RevisitPreset, EuclidReconstructsEveryPointExactly) {
  RevisitOptions options;
  options.policy.kind = PolicyKind::kLimitCycle;
  options.dim = 4;
  options.points = 60;
  const Dataset data = GenerateRevisits(options);
  ASSERT_EQ(data.size(), 60 * 5);  // default visits: dim + 1
  for (int64_t n = 0; n < data.size(); ++n) {
    EXPECT_EQ(data.traj[n], n / 5);
    // Same state at every visit, and u = N a.
    EXPECT_EQ(data.x.row(n), data.x.row(n / 5 * 5));
    const VectorXd u = data.Projection(n) * data.a.row(n).transpose();
    EXPECT_LT((u - data.u.row(n).transpose()).norm(), 1e-12);
  }
  const EuclidReconstruction r = ReconstructPolicy(data.x, data.u, {});
  ASSERT_EQ(r.points.size(), 60u);
  int full = 0;
  for (const EuclidPoint& p : r.points) {
    EXPECT_EQ(p.count, 5);
    if (p.rank != 4) continue;
    ++full;
    // The point's true action: any of its rows' a.
    int64_t row = 0;
    while ((data.x.row(row).transpose() - p.state).norm() > 0.0) ++row;
    const VectorXd truth = data.a.row(row).transpose();
    EXPECT_LT((p.policy - truth).norm(), 1e-9 * (1.0 + truth.norm()));
  }
  // Five constraints of rank 1…3 in R⁴: their null spaces span R⁴ almost
  // always.
  EXPECT_GE(full, 57);
  // Deterministic by seed.
  EXPECT_EQ(GenerateRevisits(options).u, data.u);
  options.dim = 1;
  EXPECT_THROW(GenerateRevisits(options), InputError);
}

}  // namespace
}  // namespace nullspace
