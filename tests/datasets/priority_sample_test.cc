// The bottom-k sample (datasets/priority_sample.h) does not depend on how
// the rows are split between samplers, and keeps every row, in data order,
// when there are no more rows than its capacity.
#include "datasets/priority_sample.h"

#include <gtest/gtest.h>

#include <set>

#include <nullspace/base/random.h>

namespace nullspace {

using internal::PrioritySample;

namespace {

RowMatrix Rows(int64_t n, uint64_t seed) {
  Random rng(seed);
  RowMatrix rows(n, 3);
  for (int64_t r = 0; r < n; ++r)
    for (int c = 0; c < 3; ++c) rows(r, c) = rng.Normal();
  return rows;
}

TEST(PrioritySample, SplitIntoPartsEqualsOneSampler) {
  const RowMatrix rows = Rows(5000, 3);
  PrioritySample whole(200, 3, 7);
  for (int64_t r = 0; r < rows.rows(); ++r)
    whole.Offer(rows.row(r).data(), static_cast<int>(r / 1000), r % 1000 + 2);
  // Three samplers over uneven contiguous ranges, merged on the first.
  PrioritySample parts[3] = {{200, 3, 7}, {200, 3, 7}, {200, 3, 7}};
  for (int64_t r = 0; r < rows.rows(); ++r) {
    const int part = r < 700 ? 0 : (r < 4100 ? 1 : 2);
    parts[part].Offer(rows.row(r).data(), static_cast<int>(r / 1000),
                      r % 1000 + 2);
  }
  parts[0].Merge(parts[1].Serialize());
  parts[0].Merge(parts[2].Serialize());
  RowMatrix a, b;
  std::vector<int64_t> lines_a, lines_b;
  whole.InDataOrder(&a, &lines_a);
  parts[0].InDataOrder(&b, &lines_b);
  ASSERT_EQ(a.rows(), 200);
  EXPECT_EQ(a, b);
  EXPECT_EQ(lines_a, lines_b);
  // A different seed picks other rows.
  PrioritySample other(200, 3, 8);
  for (int64_t r = 0; r < rows.rows(); ++r)
    other.Offer(rows.row(r).data(), static_cast<int>(r / 1000), r % 1000 + 2);
  RowMatrix c;
  std::vector<int64_t> lines_c;
  other.InDataOrder(&c, &lines_c);
  EXPECT_NE(a, c);
}

TEST(PrioritySample, KeepsEveryRowInDataOrderWhenTheyFit) {
  const RowMatrix rows = Rows(300, 4);
  PrioritySample sample(1000, 3, 1);
  // Offered out of order: shard 1 first, then shard 0.
  for (int64_t r = 150; r < 300; ++r)
    sample.Offer(rows.row(r).data(), 1, r - 150 + 2);
  for (int64_t r = 0; r < 150; ++r) sample.Offer(rows.row(r).data(), 0, r + 2);
  RowMatrix kept;
  std::vector<int64_t> lines;
  sample.InDataOrder(&kept, &lines);
  EXPECT_EQ(kept, rows);
}

TEST(PrioritySample, IsRoughlyUniform) {
  // 20 000 rows, keep 2000: each half of the data gets about half.
  const RowMatrix rows = Rows(20000, 5);
  PrioritySample sample(2000, 3, 1);
  for (int64_t r = 0; r < rows.rows(); ++r)
    sample.Offer(rows.row(r).data(), 0, r + 2);
  RowMatrix kept;
  std::vector<int64_t> lines;
  sample.InDataOrder(&kept, &lines);
  int64_t first_half = 0;
  for (int64_t line : lines) first_half += line < 10002 ? 1 : 0;
  // Binomial(2000, 1/2) (hypergeometric, a little narrower): sd ≈ 22.
  EXPECT_NEAR(first_half, 1000, 110);
}

}  // namespace
}  // namespace nullspace
