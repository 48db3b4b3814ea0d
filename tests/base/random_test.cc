#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <random>
#include <vector>

#include <nullspace/base/random.h>

namespace nullspace {
namespace {

TEST(RandomTest, EngineIsTheStandardMersenneTwister) {
  // The standard fixes the 10000th output of a default-seeded mt19937_64.
  std::mt19937_64 engine;
  engine.discard(9999);
  EXPECT_EQ(engine(), 9981545732273789042ull);
}

TEST(RandomTest, UniformIsInRangeAndFixedBySeed) {
  Random a(5), b(5), c(6);
  bool differs = false;
  for (int i = 0; i < 1000; ++i) {
    const double x = a.Uniform();
    EXPECT_GE(x, 0.0);
    EXPECT_LT(x, 1.0);
    EXPECT_EQ(x, b.Uniform());
    differs = differs || x != c.Uniform();
  }
  EXPECT_TRUE(differs);
}

TEST(RandomTest, FirstUniformIsTheTopBitsOfTheFirstOutput) {
  std::mt19937_64 engine(42);
  Random rng(42);
  EXPECT_EQ(rng.Uniform(),
            static_cast<double>(engine() >> 11) / 9007199254740992.0);
}

// Known answers from an independent implementation of mt19937_64 (Python,
// from the standard's recurrence; it gives the 10000th output above) and the
// transforms as random.h states them. Any standard library gives these.
TEST(RandomTest, KnownAnswersForFixedSeeds) {
  Random uniform(42);
  EXPECT_EQ(uniform.Uniform(), 0.755155532954539);
  EXPECT_EQ(uniform.Uniform(), 0.6390313938546974);
  EXPECT_EQ(uniform.Uniform(), 0.7521452007480266);

  Random integers(7);
  const int64_t expected[] = {5, 0, 8, 6, 1, 8, 9, 8};
  for (int64_t value : expected) EXPECT_EQ(integers.UniformInt(10), value);

  Random order(3);
  std::vector<int> items = {0, 1, 2, 3, 4, 5};
  order.Shuffle(&items);
  EXPECT_EQ(items, (std::vector<int>{0, 4, 1, 3, 2, 5}));

  // Box-Muller: log, cos and sin of libm, so equal to a few ulps.
  Random normal(1);
  EXPECT_DOUBLE_EQ(normal.Normal(), 0.35099249780849107);
  EXPECT_DOUBLE_EQ(normal.Normal(), 0.405290193321616);
}

TEST(RandomTest, ShuffleIsAPermutationFixedBySeed) {
  std::vector<int> a(100), b;
  for (int i = 0; i < 100; ++i) a[i] = i;
  b = a;
  Random first(11), second(11);
  first.Shuffle(&a);
  second.Shuffle(&b);
  EXPECT_EQ(a, b);
  std::vector<int> sorted = a;
  std::sort(sorted.begin(), sorted.end());
  for (int i = 0; i < 100; ++i) EXPECT_EQ(sorted[i], i);
  std::vector<int> empty;
  first.Shuffle(&empty);
  EXPECT_TRUE(empty.empty());
}

TEST(RandomTest, NormalHasUnitMomentsAndIsFixedBySeed) {
  Random rng(1);
  const int n = 200000;
  double sum = 0, sum2 = 0, sum4 = 0;
  for (int i = 0; i < n; ++i) {
    const double z = rng.Normal();
    sum += z;
    sum2 += z * z;
    sum4 += z * z * z * z;
  }
  EXPECT_NEAR(sum / n, 0.0, 0.01);
  EXPECT_NEAR(sum2 / n, 1.0, 0.01);
  EXPECT_NEAR(sum4 / n, 3.0, 0.05);
  Random again(1);
  Random reference(1);
  EXPECT_EQ(again.Normal(), reference.Normal());
}

TEST(RandomTest, UniformIntCoversRangeWithoutBias) {
  Random rng(9);
  int counts[4] = {0, 0, 0, 0};
  for (int i = 0; i < 40000; ++i) ++counts[rng.UniformInt(4)];
  for (int k = 0; k < 4; ++k) EXPECT_NEAR(counts[k], 10000, 400);
}

TEST(RandomTest, UnitVectorHasUnitNorm) {
  Random rng(2);
  for (int i = 0; i < 100; ++i) {
    EXPECT_NEAR(rng.UnitVector(5).norm(), 1.0, 1e-14);
  }
}

}  // namespace
}  // namespace nullspace
