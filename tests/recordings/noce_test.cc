// nOCE, the held-out error that needs no ground truth: a known answer, equal
// to nCPE when u = N a, and printed by `evaluate` on a recording's own u.
#include <gtest/gtest.h>

#include "tests/test_util.h"
#include <nullspace/base/error.h>
#include <nullspace/base/random.h>
#include <nullspace/datasets/dataset.h>
#include <nullspace/datasets/metrics.h>

namespace nullspace {
namespace {

TEST(Noce, KnownAnswer) {
  RowMatrix u(2, 2), estimate(2, 2), projection(2, 4);
  // N = projection onto the first axis; u = N a.
  projection << 1, 0, 0, 0, 1, 0, 0, 0;
  u << 1, 0, -1, 0;
  estimate << 1, 7, -1, -3;  // errors orthogonal to N: invisible
  EXPECT_EQ(Noce(u, estimate, projection), 0.0);
  estimate(1, 0) = 0.0;  // ‖u − N â‖² = 1; Σ var(u) = 1 → 1 / (2 · 1)
  EXPECT_DOUBLE_EQ(Noce(u, estimate, projection), 0.5);
  RowMatrix constant(2, 2);
  constant << 1, 1, 1, 1;
  EXPECT_THROW(Noce(constant, estimate, projection), InputError);
}

TEST(Noce, EqualsNcpeWhenTheObservationsAreNoiseFree) {
  Random rng(5);
  const int n = 200, dim = 3;
  RowMatrix a(n, dim), estimate(n, dim), projection(n, dim * dim), u(n, dim);
  for (int i = 0; i < n; ++i) {
    Eigen::Vector3d row(rng.Normal(), rng.Normal(), rng.Normal());
    row.normalize();
    const Eigen::Matrix3d N =
        Eigen::Matrix3d::Identity() - row * row.transpose();
    Eigen::Map<RowMatrix>(projection.row(i).data(), dim, dim) = N;
    for (int d = 0; d < dim; ++d) {
      a(i, d) = rng.Normal();
      estimate(i, d) = a(i, d) + 0.1 * rng.Normal();
    }
    u.row(i) = (N * a.row(i).transpose()).transpose();
  }
  EXPECT_NEAR(Noce(u, estimate, projection), Ncpe(a, estimate, projection),
              1e-12);
}

TEST(Noce, EvaluatePrintsItOnTheDatasOwnActions) {
  const std::string dir = test::TempDir();
  ASSERT_EQ(test::RunApp("generate seed --trajectories 6 --steps 20 "
                         "--output " +
                         dir + "/noce_train.csv")
                .status,
            0);
  const std::string problem =
      test::WriteTempFile("noce.yaml",
                          "data: noce_train.csv\nmethod: potential\n"
                          "projection: known\noutput: noce.json\n");
  ASSERT_EQ(test::RunApp("solve " + problem).status, 0);
  // Test data with u and N only, the columns renamed as a logger would.
  const Dataset full = ReadDataset(dir + "/noce_train.csv");
  Dataset observed = full;
  observed.a.resize(0, 0);
  observed.phi.resize(0);
  WriteDataset(dir + "/noce_test.csv", observed);
  const test::AppResult r =
      test::RunApp("evaluate --model " + dir + "/noce.json --data " + dir +
                   "/noce_test.csv");
  ASSERT_EQ(r.status, 0) << r.err;
  const size_t at = r.out.find("nOCE ");
  ASSERT_NE(at, std::string::npos) << r.out;
  // Noise-free quadratic, projection known: the fit is near exact.
  EXPECT_LT(std::stod(r.out.substr(at + 5)), 1e-6) << r.out;
  EXPECT_EQ(r.out.find("nUPE"), std::string::npos);
  // The same with the ground truth: nOCE equals nCPE (u = N a exactly).
  const test::AppResult both =
      test::RunApp("evaluate --model " + dir + "/noce.json --data " + dir +
                   "/noce_train.csv");
  ASSERT_EQ(both.status, 0) << both.err;
  const double ncpe = std::stod(both.out.substr(both.out.find("nCPE ") + 5));
  const double noce = std::stod(both.out.substr(both.out.find("nOCE ") + 5));
  EXPECT_NEAR(noce, ncpe, 1e-6 * ncpe + 1e-15) << both.out;
}

}  // namespace
}  // namespace nullspace
