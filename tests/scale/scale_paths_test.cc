// The scale paths (issue 6): the BLAS wrappers, the sparse-aware normal
// equations, the Ceres block-sparse path and the streaming solve must all
// solve the same least-squares problem as the dense paths.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdlib>

#include "problems/rows/potential_rows.h"
#include "problems/rows/truncated_rbf_rows.h"
#include "solvers/linalg/blas.h"
#include "solvers/linalg/linear_least_squares.h"
#include "solvers/linalg/lower_gram_kernel.h"
#include "solvers/linalg/sparse_normal_equations.h"
#include "solvers/methods/potential_solver.h"
#include "solvers/selection/solver_path.h"
#include "tests/potential/synthetic_data.h"
#include "tests/test_util.h"
#include <nullspace/base/error.h>
#include <nullspace/base/random.h>
#include <nullspace/datasets/dataset.h>
#include <nullspace/models/rbf_potential.h>
#include <nullspace/solvers/streaming_solve.h>

namespace nullspace {

using internal::AccumulateNormalEquations;
using internal::AccumulateSparseNormalEquations;
using internal::AddLowerGramAvx512;
using internal::AddLowerGramBlas;
using internal::AddNormalEquationsAvx512;
using internal::AddNormalEquationsBlock;
using internal::AddTransposeTimes;
using internal::ChooseSolverPath;
using internal::FactorCholeskyLower;
using internal::FinalLinearFit;
using internal::FitPotential;
using internal::FitPotentialWeights;
using internal::KnownProjectionRows;
using internal::LimitBlasIdleSpinning;
using internal::LowerGramKernelAvailable;
using internal::NormalEquations;
using internal::RbfFitOptions;
using internal::SamplesWithAction;
using internal::SingleThreadedBlas;
using internal::SolveCholeskyLower;
using internal::SolverPath;
using internal::SparseAccumulationStats;
using internal::TruncatedPotentialRows;

namespace {

using test::MakeSyntheticData;
using test::SinusoidalPotential;
using test::SyntheticOptions;

RowMatrix GridCentres(int per_side, double box) {
  RowMatrix c(per_side * per_side, 2);
  for (int i = 0; i < per_side; ++i)
    for (int j = 0; j < per_side; ++j) {
      c(i * per_side + j, 0) = -box + 2.0 * box * i / (per_side - 1);
      c(i * per_side + j, 1) = -box + 2.0 * box * j / (per_side - 1);
    }
  return c;
}

Dataset Data2d(int64_t samples, unsigned seed) {
  SyntheticOptions options;
  options.samples = samples;
  options.dim = 2;
  options.seed = seed;
  return MakeSyntheticData(SinusoidalPotential, options);
}

double RelativeDifference(const VectorXd& a, const VectorXd& b) {
  return (a - b).cwiseAbs().maxCoeff() / b.cwiseAbs().maxCoeff();
}

TEST(BlasTest, CholeskySolvesMatchEigenAndRejectIndefiniteMatrices) {
  Random rng(5);
  for (int n : {1, 7, 200, 700}) {
    const MatrixXd b =
        MatrixXd::NullaryExpr(n + 5, n, [&] { return rng.Normal(); });
    const MatrixXd a = b.transpose() * b + 1e-3 * MatrixXd::Identity(n, n);
    const VectorXd y = VectorXd::NullaryExpr(n, [&] { return rng.Normal(); });
    MatrixXd factor = a;
    ASSERT_TRUE(FactorCholeskyLower(factor.data(), n, n)) << n;
    VectorXd x = y;
    SolveCholeskyLower(factor.data(), n, n, x.data());
    const VectorXd expected = a.llt().solve(y);
    EXPECT_LT((x - expected).cwiseAbs().maxCoeff(),
              1e-8 * expected.cwiseAbs().maxCoeff())
        << n;
    EXPECT_LT((a * x - y).norm(), 1e-8 * y.norm()) << n;
  }
  MatrixXd indefinite = MatrixXd::Identity(3, 3);
  indefinite(2, 2) = -1.0;
  EXPECT_FALSE(FactorCholeskyLower(indefinite.data(), 3, 3));
}

TEST(BlasTest, ThreadPoolRestartsAfterSpinningIsLimited) {
  LimitBlasIdleSpinning();
  ASSERT_NE(std::getenv("OPENBLAS_THREAD_TIMEOUT"), nullptr);
  // Large enough for OpenBLAS to split the factorisation over its threads,
  // which must come back after the pool was stopped.
  const int n = 1500;
  Random rng(11);
  const MatrixXd b =
      MatrixXd::NullaryExpr(n + 5, n, [&] { return rng.Normal(); });
  const MatrixXd a = b.transpose() * b + 1e-3 * MatrixXd::Identity(n, n);
  MatrixXd factor = a;
  ASSERT_TRUE(FactorCholeskyLower(factor.data(), n, n));
  const MatrixXd l = factor.triangularView<Eigen::Lower>();
  EXPECT_LT((l * l.transpose() - a).cwiseAbs().maxCoeff(),
            1e-10 * a.cwiseAbs().maxCoeff());
  {
    const SingleThreadedBlas single;  // and back to the pool afterwards
    factor = a;
    ASSERT_TRUE(FactorCholeskyLower(factor.data(), n, n));
  }
  factor = a;
  ASSERT_TRUE(FactorCholeskyLower(factor.data(), n, n));
  EXPECT_LT((MatrixXd(factor.triangularView<Eigen::Lower>()) - l)
                .cwiseAbs()
                .maxCoeff(),
            1e-12 * l.cwiseAbs().maxCoeff());
}

using NormalEquationsBlockFunction = void (*)(const double*, int, int, int,
                                              const double*, double*, int,
                                              double*);

// Checks C += AᵀA and b += Aᵀy by `add` against naive sums: the lower
// triangle of the cols × cols block (column stride ldc > cols) is summed,
// the upper one and the rows between the block and the next column are left
// untouched. With `lower_only`, `add` sums C alone and b is not
// checked.
void ExpectNormalEquationsMatchNaiveSums(NormalEquationsBlockFunction add,
                                         const std::vector<int>& cols_list,
                                         const std::vector<int>& rows_list,
                                         bool lower_only = false) {
  Random rng(3);
  for (int cols : cols_list) {
    for (int rows : rows_list) {
      const int lda = cols + 3;
      const int ldc = cols + 2;
      std::vector<double> a(static_cast<size_t>(rows) * lda);
      for (double& v : a) v = rng.Normal();
      std::vector<double> y(rows);
      for (double& v : y) v = rng.Normal();
      MatrixXd c = MatrixXd::Constant(ldc, cols, 0.5);
      VectorXd b = VectorXd::Constant(cols, 0.25);
      add(a.data(), rows, cols, lda, y.data(), c.data(), ldc, b.data());
      for (int l = 0; l < cols; ++l) {
        if (!lower_only) {
          double by = 0.25;
          for (int r = 0; r < rows; ++r) by += a[r * lda + l] * y[r];
          ASSERT_NEAR(b(l), by, 1e-12 * (rows + std::abs(by)))
              << rows << "x" << cols << " at " << l;
        }
        for (int k = 0; k < ldc; ++k) {
          double sum = 0.5;
          if (k >= l && k < cols) {
            for (int r = 0; r < rows; ++r)
              sum += a[r * lda + k] * a[r * lda + l];
          }
          ASSERT_NEAR(c(k, l), sum, 1e-12 * (rows + std::abs(sum)))
              << rows << "x" << cols << " at " << k << "," << l;
        }
      }
    }
  }
}

TEST(BlasTest, GramAndTransposeTimesMatchNaiveSums) {
  const SingleThreadedBlas single_threaded;
  const std::vector<int> cols_list = {1, 3, 7, 8, 9, 15, 16, 17, 31, 40, 67};
  const std::vector<int> rows_list = {0, 1, 5, 33, 600};
  // dsyrk and dgemv, whatever the CPU.
  ExpectNormalEquationsMatchNaiveSums(
      [](const double* a, int rows, int cols, int lda, const double* y,
         double* c, int ldc, double* b) {
        AddLowerGramBlas(a, rows, cols, lda, c, ldc);
        AddTransposeTimes(a, rows, cols, lda, y, b);
      },
      cols_list, rows_list);
  ExpectNormalEquationsMatchNaiveSums(AddNormalEquationsBlock, cols_list,
                                      rows_list);
}

TEST(LowerGramKernelTest, MatchesNaiveSums) {
  if (!LowerGramKernelAvailable()) GTEST_SKIP() << "no AVX-512 on this CPU";
  ExpectNormalEquationsMatchNaiveSums(
      AddNormalEquationsAvx512,
      {1, 2, 7, 8, 9, 16, 17, 23, 24, 25, 33, 47, 49, 200}, {0, 1, 2, 9, 100});
  ExpectNormalEquationsMatchNaiveSums(AddNormalEquationsAvx512, {200}, {1400});
  ExpectNormalEquationsMatchNaiveSums(AddNormalEquationsAvx512, {1000}, {300});
  // C alone (no y, b).
  ExpectNormalEquationsMatchNaiveSums(
      [](const double* a, int rows, int cols, int lda, const double*, double* c,
         int ldc, double*) { AddLowerGramAvx512(a, rows, cols, lda, c, ldc); },
      {7, 200}, {0, 33}, /*lower_only=*/true);
}

// Each entry is summed over the rows in order, so the same rows give the
// same bits whatever the block they come in.
TEST(LowerGramKernelTest, SumsRowsInOrder) {
  if (!LowerGramKernelAvailable()) GTEST_SKIP() << "no AVX-512 on this CPU";
  Random rng(5);
  const int rows = 900, cols = 37;
  std::vector<double> a(static_cast<size_t>(rows) * cols);
  for (double& v : a) v = rng.Normal();
  MatrixXd whole = MatrixXd::Zero(cols, cols);
  AddLowerGramAvx512(a.data(), rows, cols, cols, whole.data(), cols);
  MatrixXd rowwise = MatrixXd::Zero(cols, cols);
  for (int r = 0; r < rows; ++r) {
    AddLowerGramAvx512(a.data() + r * cols, 1, cols, cols, rowwise.data(),
                       cols);
  }
  EXPECT_EQ((whole - rowwise).cwiseAbs().maxCoeff(), 0.0);
}

TEST(TruncatedRbfRowsTest, DenseFormMatchesPotentialRowsNearTheCentres) {
  const Dataset data = Data2d(50, 4);
  // A radius larger than the box: nothing is truncated.
  const GaussianRbf basis(GridCentres(5, 1.0), 0.3);
  const TruncatedPotentialRows truncated(&basis, &data, true, {}, 1e-300);
  const KnownProjectionRows full(&basis, &data);
  std::vector<double> a(2 * 25), b(2 * 25);
  double ya[2], yb[2];
  for (int64_t n = 0; n < data.size(); ++n) {
    truncated.Rows(n, a.data(), ya);
    full.Rows(n, b.data(), yb);
    for (int i = 0; i < 50; ++i) ASSERT_NEAR(a[i], b[i], 1e-14);
    ASSERT_EQ(ya[0], yb[0]);
  }
  // With a cut-off, a sample touches only centres within the radius.
  const TruncatedPotentialRows sparse(&basis, &data, true, {}, 1e-3);
  std::vector<int> near;
  std::vector<double> local(sparse.max_rows() * sparse.num_parameters());
  for (int64_t n = 0; n < data.size(); ++n) {
    sparse.LocalRows(n, &near, local.data(), ya);
    for (int k = 0; k < 25; ++k) {
      const double distance = (data.x.row(n) - basis.centres().row(k)).norm();
      const bool inside = std::find(near.begin(), near.end(), k) != near.end();
      ASSERT_EQ(inside, distance <= sparse.radius()) << n << " " << k;
    }
  }
  EXPECT_LT(sparse.NearFraction(), 0.5);
}

TEST(SparseNormalEquationsTest, EqualDenseAccumulation) {
  const Dataset data = Data2d(3000, 5);
  const GaussianRbf basis(GridCentres(12, 1.0), 0.12);
  for (bool known : {true, false}) {
    const std::vector<int64_t> samples =
        known ? std::vector<int64_t>{} : SamplesWithAction(data);
    const TruncatedPotentialRows rows(&basis, &data, known, samples, 1e-8);
    ASSERT_LT(rows.NearFraction(), 0.6);
    const NormalEquations dense = AccumulateNormalEquations(rows, 2);
    // One sample per batch: its few centres (sparse); batches of many
    // samples touch all centres (dense) while each sample touches few.
    for (int batch_rows : {2, 64, 4096}) {
      NormalEquations sparse(basis.size());
      SparseAccumulationStats stats;
      AccumulateSparseNormalEquations(rows, 2, &sparse, &stats, batch_rows);
      EXPECT_EQ(sparse.rows, dense.rows);
      EXPECT_EQ(sparse.samples, dense.samples);
      EXPECT_LT((sparse.lhs - dense.lhs).cwiseAbs().maxCoeff(),
                1e-12 * dense.lhs.cwiseAbs().maxCoeff())
          << batch_rows;
      EXPECT_LT((sparse.rhs - dense.rhs).cwiseAbs().maxCoeff(),
                1e-12 * dense.rhs.cwiseAbs().maxCoeff());
      EXPECT_NEAR(sparse.yy, dense.yy, 1e-12 * dense.yy);
      EXPECT_LT(stats.mean_near, 0.6 * basis.size());
      if (batch_rows == 2) {
        EXPECT_LT(stats.mean_union, 0.6 * basis.size());
      }
      if (batch_rows == 4096) {
        EXPECT_EQ(stats.mean_union, basis.size());
      }
    }
  }
}

TEST(SolverPathTest, AllPathsAgreeOnTheSameProblem) {
  const Dataset data = Data2d(2000, 6);
  const GaussianRbf basis(GridCentres(10, 1.1), 0.15);
  for (bool known : {true, false}) {
    const std::vector<int64_t> samples =
        known ? std::vector<int64_t>{} : SamplesWithAction(data);
    SolverSpec solver;
    solver.threads = 2;
    solver.linear_solver = LinearSolverKind::kNormalEquations;
    const FinalLinearFit reference =
        FitPotentialWeights(basis, data, known, samples, 1e-9, solver, "d");
    EXPECT_EQ(reference.training["path"], "normal_equations");
    for (LinearSolverKind kind :
         {LinearSolverKind::kAuto, LinearSolverKind::kSparseNormalCholesky,
          LinearSolverKind::kDenseQr, LinearSolverKind::kDenseNormalCholesky}) {
      solver.linear_solver = kind;
      const FinalLinearFit fit =
          FitPotentialWeights(basis, data, known, samples, 1e-9, solver, "d");
      EXPECT_TRUE(fit.converged) << ToString(kind) << "\n" << fit.report;
      EXPECT_LT(RelativeDifference(fit.w, reference.w), 1e-8)
          << ToString(kind) << " known " << known << "\n"
          << fit.report;
    }
  }
}

TEST(SolverPathTest, AutoChoiceAndLimits) {
  SolverSpec solver;
  EXPECT_EQ(ChooseSolverPath(solver, 1000, 100, 0.1, "p").path,
            SolverPath::kCeresSparse);
  EXPECT_EQ(ChooseSolverPath(solver, 1000, 100, 0.9, "p").path,
            SolverPath::kCeresDenseQr);
  EXPECT_EQ(ChooseSolverPath(solver, 1000000, 100, 0.1, "p").path,
            SolverPath::kNormalEquations);
  solver.loss = LossKind::kHuber;
  EXPECT_EQ(ChooseSolverPath(solver, 1000, 100, 0.1, "p").path,
            SolverPath::kCeresSparse);
  EXPECT_EQ(ChooseSolverPath(solver, 1000, 100, 0.9, "p").path,
            SolverPath::kCeresDenseQr);
  // Past Ceres' 32-bit non-zero limit.
  EXPECT_THROW(ChooseSolverPath(solver, int64_t{70000000}, 200, 1.0, "p"),
               InputError);
  solver.linear_solver = LinearSolverKind::kNormalEquations;
  EXPECT_THROW(ChooseSolverPath(solver, 1000, 100, 0.1, "p"), InputError);
}

TEST(SolverPathTest, RobustSparsePathIgnoresOutliers) {
  Dataset data = Data2d(1500, 8);
  const Dataset clean = data;
  for (int64_t n = 0; n < data.size(); n += 50) data.u.row(n) *= 30.0;
  const GaussianRbf basis(GridCentres(12, 1.1), 0.11);
  SolverSpec solver;
  solver.threads = 2;
  solver.loss = LossKind::kCauchy;
  solver.loss_scale = 0.05;
  const FinalLinearFit robust =
      FitPotentialWeights(basis, data, true, {}, 1e-9, solver, "d");
  EXPECT_EQ(robust.training["path"], "ceres_sparse_normal_cholesky");
  solver.loss = LossKind::kNone;
  const FinalLinearFit plain =
      FitPotentialWeights(basis, data, true, {}, 1e-9, solver, "d");
  const FinalLinearFit truth =
      FitPotentialWeights(basis, clean, true, {}, 1e-9, solver, "d");
  EXPECT_LT(RelativeDifference(robust.w, truth.w),
            0.2 * RelativeDifference(plain.w, truth.w));
}

TEST(StreamingSolveTest, EqualsInMemoryFit) {
  const Dataset data = Data2d(1500, 9);
  const std::string path = test::TempDir() + "/scale_stream.csv";
  WriteDataset(path, data);
  for (ProjectionMode projection :
       {ProjectionMode::kKnown, ProjectionMode::kUnknown}) {
    ProblemSpec spec;
    spec.path = "problem.yaml";
    spec.data = path;
    spec.projection = projection;
    spec.model.centres = 40;
    spec.model.width = 0.4;
    spec.model.regularization = 1e-6;
    spec.solver.threads = 2;
    spec.solver.linear_solver = LinearSolverKind::kNormalEquations;
    StreamingOptions options;
    options.chunk_rows = 97;  // many chunks
    const SolveResult streamed = SolvePotentialStreaming(spec, options);
    const Dataset read = ReadDataset(path, {});
    const SolveResult whole =
        FitPotential(spec, read, projection, RbfFitOptions());
    const auto& a = static_cast<const RbfPotential&>(*streamed.model.model);
    const auto& b = static_cast<const RbfPotential&>(*whole.model.model);
    ASSERT_EQ(a.basis().width(), b.basis().width());
    ASSERT_EQ(a.basis().centres(), b.basis().centres());
    EXPECT_LT(RelativeDifference(a.weights(), b.weights()), 1e-8)
        << streamed.report << whole.report;
    EXPECT_EQ(streamed.model.training["path"], "streaming_normal_equations");
    EXPECT_EQ(streamed.model.training["samples"], 1500);
  }
}

TEST(StreamingSolveTest, BadRowNamesFileAndLine) {
  const std::string path = test::WriteTempFile(
      "scale_bad.csv", "x1,x2,u1,u2\n0,0,1,0\n0.5,0.1,0,1\n1,nan,0,0\n");
  ProblemSpec spec;
  spec.path = "problem.yaml";
  spec.data = path;
  try {
    SolvePotentialStreaming(spec);
    FAIL() << "no error";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("scale_bad.csv:4"), std::string::npos)
        << e.what();
  }
}

}  // namespace
}  // namespace nullspace
