// Known projections in rank(N) rows (problems/rows/projection_factors.h): the
// factor reproduces N and every residual norm, other projections are kept
// whole, and fits with and without the factors are the same fit.
#include "problems/rows/projection_factors.h"

#include <gtest/gtest.h>

#include "problems/rows/potential_rows.h"
#include "problems/rows/truncated_rbf_rows.h"
#include "solvers/linalg/linear_least_squares.h"
#include "solvers/linalg/sparse_normal_equations.h"
#include "solvers/selection/solver_path.h"
#include "tests/potential/synthetic_data.h"
#include <nullspace/base/random.h>

namespace nullspace {

using internal::AccumulateNormalEquations;
using internal::FactorProjections;
using internal::FinalLinearFit;
using internal::FitPotentialWeights;
using internal::KnownProjectionRows;
using internal::NormalEquations;
using internal::ProjectionFactors;
using internal::SquaredResidual;

namespace {

using test::MakeSyntheticData;
using test::SinusoidalPotential;
using test::SyntheticOptions;

// u = N∇φ plus noise: u leaves the range of N, so the omitted part
// ‖u‖² − ‖Mu‖² is not zero.
Dataset Data(int dim, int64_t samples, unsigned seed) {
  SyntheticOptions options;
  options.samples = samples;
  options.dim = dim;
  options.seed = seed;
  Dataset data = MakeSyntheticData(SinusoidalPotential, options);
  Random rng(seed + 100);
  for (int64_t n = 0; n < data.size(); ++n)
    for (int d = 0; d < dim; ++d) data.u(n, d) += (0.05 * rng.Normal());
  return data;
}

// 4 × 4 × 4 centres on [−1, 1]³.
RowMatrix GridCentres3d() {
  RowMatrix centres(64, 3);
  for (int i = 0; i < 64; ++i) {
    centres.row(i) << -1.0 + 2.0 * (i % 4) / 3.0,
        -1.0 + 2.0 * (i / 4 % 4) / 3.0, -1.0 + 2.0 * (i / 16) / 3.0;
  }
  return centres;
}

TEST(ProjectionFactorsTest, ReproduceTheProjectionAndEveryResidualNorm) {
  const Dataset data = Data(5, 400, 3);
  const ProjectionFactors factors = FactorProjections(data, 2);
  ASSERT_EQ(factors.num_samples(), data.size());
  Random rng(4);
  int64_t rows = 0;
  for (int64_t n = 0; n < data.size(); ++n) {
    const MatrixXd projection = data.Projection(n);
    const int rank = static_cast<int>(std::lround(projection.trace()));
    ASSERT_EQ(factors.rank(n), rank) << n;
    rows += rank;
    const Eigen::Map<const RowMatrix> m(factors.rows(n), rank, data.dim);
    EXPECT_LT((m.transpose() * m - projection).cwiseAbs().maxCoeff(), 1e-12);
    // ‖N g − u‖² = ‖M g − M u‖² + omitted, for any g.
    const VectorXd u = data.u.row(n).transpose();
    const VectorXd g =
        VectorXd::NullaryExpr(data.dim, [&] { return rng.Normal(); });
    const Eigen::Map<const VectorXd> t(factors.targets(n), rank);
    const double full = (projection * g - u).squaredNorm();
    const double reduced = (m * g - t).squaredNorm() + factors.omitted[n];
    EXPECT_NEAR(reduced, full, 1e-12 * (1.0 + full)) << n;
  }
  EXPECT_EQ(factors.total_rows(), rows);
  EXPECT_GT(factors.omitted.sum(), 1e-4 * data.u.squaredNorm());
  EXPECT_LT(rows, data.size() * data.dim);
  EXPECT_GT(factors.reduced(), data.size() / 2);
}

TEST(ProjectionFactorsTest, OtherProjectionsAreKeptWhole) {
  Dataset data = Data(3, 30, 5);
  // Sample 0: oblique (N² = N, N ≠ Nᵀ); 1: orthogonal but noisy; 2: I.
  // Their rows stay N and u.
  const Eigen::Vector3d a(1.0, 0.0, 0.0), b(1.0, 1.0, 0.0);
  const Eigen::Matrix3d oblique =
      Eigen::Matrix3d::Identity() - a * b.transpose() / b.dot(a);
  Eigen::Matrix3d noisy = data.Projection(1);
  noisy(0, 0) += 1e-7;
  noisy(1, 0) += 1e-7;
  noisy(0, 1) += 1e-7;
  data.Projection(0) = oblique;
  data.Projection(1) = noisy;
  data.Projection(2).setIdentity();
  // Sample 3: N = 0 (every direction constrained): no rows, only ‖u‖².
  data.Projection(3).setZero();
  const ProjectionFactors factors = FactorProjections(data, 1);
  EXPECT_EQ(factors.rank(3), 0);
  EXPECT_DOUBLE_EQ(factors.omitted[3], data.u.row(3).squaredNorm());
  for (int64_t n = 0; n < 3; ++n) {
    ASSERT_EQ(factors.rank(n), 3) << n;
    const Eigen::Map<const RowMatrix> m(factors.rows(n), 3, 3);
    EXPECT_EQ(m, data.Projection(n)) << n;
    for (int i = 0; i < 3; ++i) EXPECT_EQ(factors.targets(n)[i], data.u(n, i));
    EXPECT_EQ(factors.omitted[n], 0.0);
  }
}

TEST(ProjectionFactorsTest, SameNormalEquationsAndFit) {
  Dataset data = Data(3, 3000, 6);
  // Some fully constrained samples (N = 0): rank 0, no rows at all.
  for (int64_t n = 0; n < data.size(); n += 50) data.Projection(n).setZero();
  const ProjectionFactors factors = FactorProjections(data, 2);
  const GaussianRbf basis(GridCentres3d(), 0.6);
  const KnownProjectionRows full(&basis, &data);
  const KnownProjectionRows reduced(&basis, &data, {}, &factors);
  EXPECT_LT(reduced.max_rows(), 4);
  const NormalEquations a = AccumulateNormalEquations(full, 2);
  const NormalEquations b = AccumulateNormalEquations(reduced, 2);
  EXPECT_EQ(a.rows, b.rows);  // R counts D rows per sample either way
  EXPECT_EQ(a.samples, b.samples);
  const double scale = a.lhs.cwiseAbs().maxCoeff();
  EXPECT_LT((a.lhs - b.lhs).cwiseAbs().maxCoeff(), 1e-12 * scale);
  EXPECT_LT((a.rhs - b.rhs).cwiseAbs().maxCoeff(),
            1e-12 * a.rhs.cwiseAbs().maxCoeff());
  EXPECT_NEAR(a.yy, b.yy, 1e-12 * a.yy);
  // The residual reported for any weights includes the omitted part.
  const VectorXd w = VectorXd::LinSpaced(basis.size(), -1.0, 1.0);
  EXPECT_NEAR(SquaredResidual(reduced, w, 2), SquaredResidual(full, w, 2),
              1e-10 * SquaredResidual(full, w, 2));
  // Truncated rows, sparse accumulation and every final path.
  SolverSpec solver;
  solver.threads = 2;
  for (LinearSolverKind kind :
       {LinearSolverKind::kNormalEquations, LinearSolverKind::kDenseQr,
        LinearSolverKind::kSparseNormalCholesky}) {
    solver.linear_solver = kind;
    const FinalLinearFit plain =
        FitPotentialWeights(basis, data, true, {}, 1e-9, solver, "d");
    const FinalLinearFit factored =
        FitPotentialWeights(basis, data, true, {}, 1e-9, solver, "d", &factors);
    EXPECT_LT((plain.w - factored.w).cwiseAbs().maxCoeff(),
              1e-8 * plain.w.cwiseAbs().maxCoeff())
        << ToString(kind);
    EXPECT_EQ(plain.training["rows"], factored.training["rows"]);
    EXPECT_NEAR(factored.training["relative_residual"].get<double>(),
                plain.training["relative_residual"].get<double>(),
                1e-6 * plain.training["relative_residual"].get<double>());
  }
}

}  // namespace
}  // namespace nullspace
