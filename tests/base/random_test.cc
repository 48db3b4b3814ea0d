#include <gtest/gtest.h>

#include <cmath>
#include <random>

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
