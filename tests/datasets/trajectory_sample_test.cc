// The sample of whole trajectories (datasets/trajectory_sample.h) does not
// depend on how the trajectories are split between samplers, keeps whole
// trajectories within its row budget, and keeps everything, in data order,
// when it fits; TrajectoryOwners (datasets/trajectory_owners.h) finds a
// trajectory recorded in two shards by different samplers.
#include "datasets/trajectory_sample.h"

#include <gtest/gtest.h>

#include <map>
#include <random>

#include "datasets/trajectory_owners.h"
#include <nullspace/base/error.h>

namespace nullspace {

using internal::TrajectoryOwners;
using internal::TrajectorySample;

namespace {

// 120 trajectories of 5 to 40 rows; column 0 is the trajectory id, row r is
// on line r % 1000 + 2 of shard r / 1000.
RowMatrix Trajectories(std::vector<int64_t>* ids, uint64_t seed) {
  std::mt19937_64 rng(seed);
  std::uniform_int_distribution<int> length(5, 40);
  std::normal_distribution<double> normal;
  std::vector<double> values;
  for (int64_t id = 0; id < 120; ++id) {
    const int n = length(rng);
    for (int i = 0; i < n; ++i) {
      ids->push_back(id);
      values.push_back(static_cast<double>(id));
      values.push_back(normal(rng));
    }
  }
  return Eigen::Map<const RowMatrix>(values.data(),
                                     static_cast<int64_t>(ids->size()), 2);
}

TEST(TrajectorySample,
     SplitIntoPartsEqualsOneSamplerAndKeepsWholeTrajectories) {
  std::vector<int64_t> ids;
  const RowMatrix rows = Trajectories(&ids, 3);
  const int64_t n = rows.rows();
  TrajectorySample whole(400, 2, 7);
  for (int64_t r = 0; r < n; ++r)
    whole.Offer(rows.row(r).data(), ids[r], static_cast<int>(r / 1000),
                r % 1000 + 2);
  // Three samplers over contiguous ranges cut at trajectory boundaries.
  TrajectorySample parts[3] = {{400, 2, 7}, {400, 2, 7}, {400, 2, 7}};
  for (int64_t r = 0; r < n; ++r) {
    const int part = ids[r] < 17 ? 0 : (ids[r] < 90 ? 1 : 2);
    parts[part].Offer(rows.row(r).data(), ids[r], static_cast<int>(r / 1000),
                      r % 1000 + 2);
  }
  parts[0].Merge(parts[1].Serialize());
  parts[0].Merge(parts[2].Serialize());
  RowMatrix a, b;
  std::vector<int64_t> lines_a, lines_b;
  whole.InDataOrder(&a, &lines_a);
  parts[0].InDataOrder(&b, &lines_b);
  EXPECT_EQ(a, b);
  EXPECT_EQ(lines_a, lines_b);
  // Within the budget, and more than a longest trajectory short of it (the
  // next trajectory in key order did not fit).
  EXPECT_LE(a.rows(), 400);
  EXPECT_GT(a.rows(), 400 - 40);
  // Whole trajectories only, each in one run, in data order.
  std::map<int64_t, int64_t> kept;
  for (int64_t r = 0; r < a.rows(); ++r) ++kept[std::llround(a(r, 0))];
  int64_t before = -1;
  for (int64_t r = 0; r < a.rows(); ++r) {
    const int64_t id = std::llround(a(r, 0));
    if (id != before) {
      EXPECT_GT(id, before) << "trajectory " << id << " split or out of order";
      before = id;
    }
  }
  for (const auto& [id, count] : kept) {
    EXPECT_EQ(count, std::count(ids.begin(), ids.end(), id)) << id;
  }
  EXPECT_GT(kept.size(), 5u);
  EXPECT_LT(kept.size(), 60u);
}

TEST(TrajectorySample, KeepsEverythingInDataOrderWhenItFits) {
  std::vector<int64_t> ids;
  const RowMatrix rows = Trajectories(&ids, 4);
  TrajectorySample sample(rows.rows(), 2, 1);
  for (int64_t r = 0; r < rows.rows(); ++r)
    sample.Offer(rows.row(r).data(), ids[r], 0, r + 2);
  RowMatrix kept;
  std::vector<int64_t> lines;
  sample.InDataOrder(&kept, &lines);
  EXPECT_EQ(kept, rows);
  ASSERT_EQ(static_cast<int64_t>(lines.size()), rows.rows());
  EXPECT_EQ(lines.front(), 2);
  EXPECT_EQ(lines.back(), rows.rows() + 1);
}

TEST(TrajectorySample, OneTrajectoryLongerThanTheBudgetIsStillASample) {
  const RowMatrix rows = RowMatrix::Ones(50, 2);
  TrajectorySample sample(10, 2, 1);
  for (int64_t r = 0; r < 50; ++r) sample.Offer(rows.row(r).data(), 1, 0, r);
  RowMatrix kept;
  std::vector<int64_t> lines;
  sample.InDataOrder(&kept, &lines);
  EXPECT_EQ(kept.rows(), 50);
}

TEST(TrajectoryOwners, TrajectoryInShardsOfTwoRecordsIsTheFirstSuchRow) {
  TrajectoryOwners first, second;
  // Shard 0 and 1 on the first process, 2 and 3 on the second.
  for (int64_t line = 2; line < 12; ++line) first.Record(5, 0, line);
  for (int64_t line = 2; line < 12; ++line) first.Record(6, 1, line);
  for (int64_t line = 2; line < 12; ++line) second.Record(7, 2, line);
  for (int64_t line = 12; line < 20; ++line) second.Record(6, 2, line);
  for (int64_t line = 2; line < 9; ++line) second.Record(5, 3, line);
  const std::vector<std::string> paths = {"a.csv", "b.csv", "c.csv", "d.csv"};
  {
    TrajectoryOwners alone = first;  // no conflict on its own
    EXPECT_NO_THROW(alone.Check(paths));
  }
  first.Merge(second.Serialize());
  try {
    first.Check(paths);
    FAIL() << "no error";
  } catch (const InputError& e) {
    // The first row, in data order, of a trajectory already in an earlier
    // shard: trajectory 6 on line 12 of shard 2 (before trajectory 5 in
    // shard 3).
    EXPECT_STREQ(e.what(),
                 "c.csv:12: trajectory 6 is also in shard b.csv: a trajectory "
                 "must lie in one shard");
  }
}

}  // namespace
}  // namespace nullspace
