// The policies' Kronecker-structured normal equations
// (solvers/linalg/kronecker_normal_equations.h) against the rows they stand
// for, and every path of the policy fit (Kronecker normal equations, the rows'
// normal equations, Ceres from zero) on the same centres, width and ridge.
#include "solvers/linalg/kronecker_normal_equations.h"

#include <gtest/gtest.h>

#include "problems/rows/forwarding_rows.h"
#include "solvers/linalg/ceres_linear_fit.h"
#include "solvers/linalg/linear_least_squares.h"
#include "solvers/methods/policy_fit.h"
#include "solvers/methods/policy_residuals.h"
#include "tests/policy/policy_test_data.h"
#include <nullspace/base/random.h>

namespace nullspace {

using internal::AccumulateKroneckerParts;
using internal::AccumulateNormalEquations;
using internal::AccumulatePartNormalEquations;
using internal::CeresLinearFit;
using internal::FitLinearRowsWithCeres;
using internal::FitPolicy;
using internal::InconsistencyResiduals;
using internal::KnownProjectionResiduals;
using internal::KroneckerRows;
using internal::LinearRows;
using internal::NormalEquations;
using internal::PolicyFit;
using internal::PolicyFitOptions;
using internal::PolicyResiduals;
using internal::RbfPolicyRows;
using internal::RidgeSolution;
using internal::SolveRidge;
using internal::SquaredResidual;

namespace {

// Random factors: K features, blocks of 0…4 rows of D signed entries (some
// exactly zero), targets; with an offset and equation counts unlike the
// rows, so that those are passed through.
class RandomKroneckerRows : public KroneckerRows {
 public:
  RandomKroneckerRows(int64_t samples, int k, int dim, unsigned seed)
      : k_(k), dim_(dim) {
    Random rng(seed);
    for (int64_t n = 0; n < samples; ++n) {
      const int m = static_cast<int>(rng.UniformInt(5));
      counts_.push_back(m);
      for (int i = 0; i < k; ++i) features_.push_back(rng.Normal());
      for (int i = 0; i < m * dim; ++i) {
        blocks_.push_back(rng.UniformInt(7) == 0 ? 0.0 : rng.Normal());
      }
      for (int i = 0; i < m; ++i) targets_.push_back(rng.Normal());
      begin_.push_back(static_cast<int64_t>(targets_.size()) - m);
    }
  }
  int num_features() const override { return k_; }
  int block_dim() const override { return dim_; }
  int64_t num_samples() const override {
    return static_cast<int64_t>(counts_.size());
  }
  int max_rows() const override { return 4; }
  int NumRows(int64_t n) const override { return counts_[n]; }
  int EquationCount(int64_t n) const override { return counts_[n] + 1; }
  double ResidualOffset(int64_t n) const override { return 0.25 * (n % 3); }
  void Factors(int64_t n, double* f, double* block,
               double* target) const override {
    for (int i = 0; i < k_; ++i) f[i] = features_[n * k_ + i];
    for (int j = 0; j < counts_[n]; ++j) {
      target[j] = targets_[begin_[n] + j];
      for (int d = 0; d < dim_; ++d) {
        block[j * dim_ + d] = blocks_[(begin_[n] + j) * dim_ + d];
      }
    }
  }

 private:
  int k_, dim_;
  std::vector<int> counts_;
  std::vector<int64_t> begin_;
  std::vector<double> features_, blocks_, targets_;
};

// The same problem without the Kronecker interface: the rows' path.
class RowsOnly : public LinearRows {
 public:
  explicit RowsOnly(const LinearRows& rows) : rows_(rows) {}
  int num_parameters() const override { return rows_.num_parameters(); }
  int64_t num_samples() const override { return rows_.num_samples(); }
  int max_rows() const override { return rows_.max_rows(); }
  int NumRows(int64_t n) const override { return rows_.NumRows(n); }
  void Rows(int64_t n, double* j, double* y) const override {
    rows_.Rows(n, j, y);
  }
  int EquationCount(int64_t n) const override { return rows_.EquationCount(n); }
  double ResidualOffset(int64_t n) const override {
    return rows_.ResidualOffset(n);
  }

 private:
  const LinearRows& rows_;
};

double MaxRelative(const MatrixXd& a, const MatrixXd& b) {
  return (a - b).cwiseAbs().maxCoeff() / b.cwiseAbs().maxCoeff();
}

TEST(KroneckerNormalEquations, EqualTheRowsSumsForEveryPartAndThreadCount) {
  // 3000 samples: several 1024-sample blocks per thread, signed weights,
  // empty blocks.
  const RandomKroneckerRows rows(3000, 13, 4, 5);
  std::vector<int> part(3000);
  for (int n = 0; n < 3000; ++n) part[n] = n % 7 == 0 ? -1 : n % 3;
  const std::vector<NormalEquations> expected =
      AccumulatePartNormalEquations(RowsOnly(rows), part, 3, 1);
  for (int threads : {1, 2, 3}) {
    const std::vector<NormalEquations> got =
        AccumulateKroneckerParts(rows, part, 3, threads);
    ASSERT_EQ(got.size(), 3u);
    for (int k = 0; k < 3; ++k) {
      EXPECT_LT(MaxRelative(got[k].lhs, expected[k].lhs), 1e-13);
      EXPECT_LT(MaxRelative(got[k].rhs, expected[k].rhs), 1e-13);
      EXPECT_NEAR(got[k].yy, expected[k].yy, 1e-12 * expected[k].yy);
      EXPECT_EQ(got[k].samples, expected[k].samples);
      EXPECT_EQ(got[k].rows, expected[k].rows);
      // Both triangles, exactly symmetric.
      EXPECT_EQ((got[k].lhs - got[k].lhs.transpose()).cwiseAbs().maxCoeff(),
                0.0);
    }
  }
  // AccumulatePartNormalEquations sends KroneckerRows here.
  const std::vector<NormalEquations> dispatched =
      AccumulatePartNormalEquations(rows, part, 3, 2);
  EXPECT_EQ(dispatched[1].lhs,
            AccumulateKroneckerParts(rows, part, 3, 2)[1].lhs);

  VectorXd w(13 * 4);
  Random rng(3);
  for (int i = 0; i < w.size(); ++i) w(i) = rng.Normal();
  const double by_rows = SquaredResidual(RowsOnly(rows), w, 2);
  EXPECT_NEAR(SquaredResidual(rows, w, 2), by_rows, 1e-12 * by_rows);
}

// D = 4 states in [−1, 1]⁴, a smooth non-conservative policy under random
// projections of rank 1…3, noise 0.01.
Dataset NoisyPolicyData(int n, unsigned seed) {
  Random rng(seed);
  const int dim = 4;
  Dataset data;
  data.path = "policy.csv";
  data.dim = dim;
  data.x.resize(n, dim);
  data.u.resize(n, dim);
  data.projection.resize(n, dim * dim);
  for (int i = 0; i < n; ++i) {
    VectorXd x(dim), a(dim);
    for (int d = 0; d < dim; ++d) x(d) = rng.Uniform(-1.0, 1.0);
    for (int d = 0; d < dim; ++d) {
      a(d) = std::sin(2.0 * x((d + 1) % dim)) - 0.5 * x(d);
    }
    const MatrixXd proj = test::RandomProjection(
        dim, 1 + static_cast<int>(rng.UniformInt(3)), rng);
    VectorXd u = proj * a;
    for (int d = 0; d < dim; ++d) u(d) += (0.01 * rng.Normal());
    data.x.row(i) = x.transpose();
    data.u.row(i) = u.transpose();
    data.Projection(i) = proj;
  }
  return data;
}

TEST(KroneckerNormalEquations, EveryPolicyPathGivesTheSameWeights) {
  const Dataset data = NoisyPolicyData(2500, 8);
  RowMatrix centres(15, 4);
  Random rng(4);
  for (int i = 0; i < centres.size(); ++i)
    centres.data()[i] = rng.Uniform(-1.0, 1.0);
  const double width = 0.8, ridge = 1e-7;
  SolverSpec ceres_solver;
  ceres_solver.linear_solver = LinearSolverKind::kDenseQr;
  for (bool known : {true, false}) {
    const PolicyResiduals residuals =
        known ? KnownProjectionResiduals(data) : InconsistencyResiduals(data);
    for (bool normalised : {true, false}) {
      SCOPED_TRACE(std::string(known ? "known" : "unknown") +
                   (normalised ? ", normalised" : ", plain"));
      const auto rows = RbfPolicyRows(residuals, centres, width, normalised);
      ASSERT_EQ(rows->num_parameters(), 60);
      const RidgeSolution kronecker =
          SolveRidge(AccumulateNormalEquations(*rows, 2), ridge);
      const RidgeSolution by_rows =
          SolveRidge(AccumulateNormalEquations(RowsOnly(*rows), 2), ridge);
      ASSERT_TRUE(kronecker.ok && by_rows.ok);
      // Ceres on the rows, from zero (nothing shared with the normal
      // equations but the problem).
      const CeresLinearFit ceres =
          FitLinearRowsWithCeres(*rows, ridge, ceres_solver, VectorXd());
      ASSERT_TRUE(ceres.converged) << ceres.report;
      const double scale = by_rows.w.cwiseAbs().maxCoeff();
      EXPECT_LT((kronecker.w - by_rows.w).cwiseAbs().maxCoeff() / scale, 1e-8);
      EXPECT_LT((kronecker.w - ceres.w).cwiseAbs().maxCoeff() / scale, 1e-8);
    }
  }
}

TEST(KroneckerNormalEquations, FitPolicyPathsAgree) {
  // The whole RBF fit, given centres count, width and ridge: normal
  // equations (Kronecker) against Ceres DENSE_QR (which starts from the
  // normal equations' solution and would move off it if it were not the
  // minimum). Local linear fits have no Ceres path without a robust loss;
  // their fields are KroneckerRows with sample weights, covered above.
  const Dataset data = NoisyPolicyData(1500, 9);
  const PolicyResiduals residuals = KnownProjectionResiduals(data);
  for (ModelType type : {ModelType::kRbf}) {
    PolicyFitOptions options;
    options.type = type;
    options.centres = type == ModelType::kRbf ? 20 : 6;
    options.width = 0.7;
    options.regularization = 1e-7;
    options.solver.linear_solver = LinearSolverKind::kNormalEquations;
    const PolicyFit normal = FitPolicy(residuals, options);
    options.solver.linear_solver = LinearSolverKind::kDenseQr;
    const PolicyFit ceres = FitPolicy(residuals, options);
    RowMatrix x(200, 4);
    Random rng(2);
    for (int i = 0; i < x.size(); ++i) x.data()[i] = rng.Uniform(-1.0, 1.0);
    double largest = 0.0, difference = 0.0;
    VectorXd a(4), b(4);
    for (int i = 0; i < 200; ++i) {
      normal.model->Evaluate(x.row(i).data(), a.data());
      ceres.model->Evaluate(x.row(i).data(), b.data());
      largest = std::max(largest, a.cwiseAbs().maxCoeff());
      difference = std::max(difference, (a - b).cwiseAbs().maxCoeff());
    }
    EXPECT_LT(difference / largest, 1e-8) << ToString(type);
  }
}

}  // namespace
}  // namespace nullspace
