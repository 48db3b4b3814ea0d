// Double-double sums (base/compensated_sum.h) give the same rounded total
// whatever the grouping of the parts, where plain double sums do not.
#include "base/compensated_sum.h"

#include <gtest/gtest.h>

#include <cmath>

#include <nullspace/base/random.h>

namespace nullspace {

using internal::AddDoubleDouble;
using internal::CompensatedSum;
using internal::RoundPacked;

namespace {

TEST(CompensatedSum, TotalDoesNotDependOnTheGrouping) {
  // 10⁵ values over 12 orders of magnitude, both signs.
  Random rng(3);
  std::vector<double> values(100000);
  for (double& v : values)
    v = std::pow(10.0, rng.Uniform(-6.0, 6.0)) *
        (rng.UniformInt(2) ? 1.0 : -1.0);
  // In order, and as 3 groups summed separately then combined in a tree.
  CompensatedSum one(1);
  double plain_one = 0.0;
  for (double v : values) {
    one.Add(0, &v, 1);
    plain_one += v;
  }
  CompensatedSum parts[3] = {CompensatedSum(1), CompensatedSum(1),
                             CompensatedSum(1)};
  double plain_parts[3] = {0.0, 0.0, 0.0};
  for (size_t i = 0; i < values.size(); ++i) {
    const int part = i < 20000 ? 0 : (i < 73000 ? 1 : 2);
    parts[part].Add(0, &values[i], 1);
    plain_parts[part] += values[i];
  }
  std::vector<double> a = parts[0].Packed(), b = parts[1].Packed(),
                      c = parts[2].Packed();
  AddDoubleDouble(&b[0], &b[1], c[0], c[1]);  // rank 1 gets rank 2's
  AddDoubleDouble(&a[0], &a[1], b[0], b[1]);  // rank 0 gets rank 1's
  EXPECT_EQ(RoundPacked(a, 1)[0], one.Rounded()[0]);
  // Plain double sums of the same grouping differ (with this seed).
  const double plain_grouped =
      plain_parts[0] + (plain_parts[1] + plain_parts[2]);
  EXPECT_NE(plain_grouped, plain_one);
  EXPECT_NEAR(one.Rounded()[0], plain_one, 1e-6);
}

}  // namespace
}  // namespace nullspace
