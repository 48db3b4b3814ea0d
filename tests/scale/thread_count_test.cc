// `solver.threads` changes how the work is spread (base/parallel_for.h),
// not what is computed where the code says so: CSV parsing and the data
// set's gathering and k-means' centres are the same bit for bit on 1, 2
// and 3 threads, and so is the search's width; the normal equations'
// partial sums are merged in a fixed order per thread count, so the ridge
// (scaled by the sums) and the weights agree to rounding.
#include <gtest/gtest.h>

#include <cstdio>
#include <string>

#include "solvers/selection/kmeans.h"
#include "tests/potential/synthetic_data.h"
#include "tests/test_util.h"
#include <nullspace/base/random.h>
#include <nullspace/datasets/dataset.h>
#include <nullspace/datasets/io/csv.h>
#include <nullspace/models/rbf_potential.h>
#include <nullspace/solvers/solve.h>

namespace nullspace {

using internal::KMeansCentres;
using internal::KMeansOptions;

namespace {

TEST(ThreadCountTest, CsvReadingAndGatheringDoNotDependOnThreads) {
  // Enough rows for several parsing (2048 lines) and gathering (20000
  // rows) workers.
  Random rng(4);
  std::string text = "u1,x2,x1,u2\n";
  const int rows = 45000;
  for (int r = 0; r < rows; ++r) {
    for (int c = 0; c < 4; ++c) {
      if (c > 0) text += ',';
      AppendCsvNumber(rng.Uniform(-1.0, 1.0), &text);
    }
    text += '\n';
  }
  const std::string path = test::WriteTempFile("thread_count_read.csv", text);
  DatasetRequirements required;
  required.u = true;
  required.threads = 1;
  const Dataset one = ReadDataset(path, required);
  ASSERT_EQ(one.size(), rows);
  for (int threads : {2, 3}) {
    required.threads = threads;
    const Dataset many = ReadDataset(path, required);
    EXPECT_EQ(many.x, one.x) << threads;
    EXPECT_EQ(many.u, one.u) << threads;
    EXPECT_EQ(many.lines, one.lines) << threads;
    EXPECT_EQ(ReadCsv(path, threads).values.col(0), one.u.col(0));
  }
  // The gathered columns are the file's, in x/u order.
  const CsvTable table = ReadCsv(path, 1);
  EXPECT_EQ(one.x.col(0), table.values.col(2));
  EXPECT_EQ(one.x.col(1), table.values.col(1));
  EXPECT_EQ(one.u.col(1), table.values.col(3));
}

TEST(ThreadCountTest, KMeansCentresDoNotDependOnThreads) {
  Random rng(9);
  RowMatrix points(6000, 3);
  for (Eigen::Index i = 0; i < points.size(); ++i) {
    points.data()[i] = rng.Normal();
  }
  KMeansOptions options;
  options.threads = 1;
  const RowMatrix one = KMeansCentres(points, 40, options);
  for (int threads : {2, 3}) {
    options.threads = threads;
    EXPECT_EQ(KMeansCentres(points, 40, options), one) << threads;
  }
}

TEST(ThreadCountTest, PotentialSolveOnOneAndTwoThreads) {
  test::SyntheticOptions data_options;
  data_options.samples = 3000;
  data_options.dim = 2;
  const Dataset data =
      test::MakeSyntheticData(test::SinusoidalPotential, data_options);
  ProblemSpec spec;
  spec.path = "problem.yaml";
  spec.method = Method::kPotential;
  spec.projection = ProjectionMode::kKnown;
  spec.solver.threads = 1;
  const SolveResult one = Solve(spec, data);
  spec.solver.threads = 2;
  const SolveResult two = Solve(spec, data);
  const auto& a = static_cast<const RbfPotential&>(*one.model.model);
  const auto& b = static_cast<const RbfPotential&>(*two.model.model);
  // Centres (k-means) and the search's width: identical.
  EXPECT_EQ(a.basis().centres(), b.basis().centres());
  EXPECT_EQ(one.model.hyperparameters["width"],
            two.model.hyperparameters["width"]);
  // The ridge is a chosen factor times a scale of the sums: the same
  // factor, the scale to rounding.
  const double ridge_one = one.model.hyperparameters["regularization"];
  const double ridge_two = two.model.hyperparameters["regularization"];
  EXPECT_NEAR(ridge_two, ridge_one, 1e-12 * ridge_one);
  // Predictions: the same to the rounding of the sums' merge order (the
  // weights themselves are not compared: with the tiny ridge the search
  // picks on noise-free data they are ill-conditioned, and OpenBLAS' dsyrk
  // on 1 or 2 threads — NULLSPACE_BLAS_ONLY — moved them by 1 %).
  const RowMatrix pa = a.EvaluateRows(data.x), pb = b.EvaluateRows(data.x);
  std::printf(
      "thread count: weights differ by %.3g, predictions by %.3g "
      "(relative)\n",
      (a.weights() - b.weights()).norm() / a.weights().norm(),
      (pa - pb).norm() / pa.norm());
  EXPECT_LE((pa - pb).norm(), 1e-6 * pa.norm());
}

}  // namespace
}  // namespace nullspace
