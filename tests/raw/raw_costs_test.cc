// Analytic Jacobians of the component and constraint costs against Ceres'
// numeric differentiation (ceres::GradientChecker), and the residuals
// against their definitions.
#include <ceres/gradient_checker.h>
#include <gtest/gtest.h>

#include <Eigen/Cholesky>
#include <Eigen/QR>
#include <Eigen/SVD>
#include <ostream>
#include <string>

#include "problems/rows/component_residual.h"
#include "problems/rows/constraint_residual.h"
#include <nullspace/base/matrix.h>

namespace nullspace {

using internal::ComponentCost;
using internal::ComponentResidual;
using internal::ConstraintCost;
using internal::ConstraintPriorCost;
using internal::ConstraintResidual;
using internal::ConstraintResidualSize;
using internal::ConstraintSamples;

namespace {

bool Check(const ceres::CostFunction& cost, double* w) {
  const std::vector<const ceres::Manifold*>* manifolds = nullptr;
  // Ridders' extrapolation from 0.1 % steps of each weight (Ceres' default
  // 1 % was measured 5 % off at one entry of the k = 1 task case, where
  // ‖M_n‖ = 0.22, while central differences with steps 1e-3…1e-9 and the
  // analytic value agree to 1e-9).
  ceres::NumericDiffOptions numeric;
  numeric.ridders_relative_initial_step_size = 1e-3;
  ceres::GradientChecker checker(&cost, manifolds, numeric);
  ceres::GradientChecker::ProbeResults results;
  double* parameters[] = {w};
  const bool ok = checker.Probe(parameters, 1e-7, &results);
  if (!ok) ADD_FAILURE() << results.error_log;
  return ok;
}

TEST(ComponentCostTest, JacobianMatchesNumericDifferences) {
  srand(3);
  const RowMatrix features = RowMatrix::Random(7, 5).cwiseAbs();
  const RowMatrix u = RowMatrix::Random(7, 3);
  RowMatrix w = RowMatrix::Random(5, 3);
  const ComponentCost cost(features, u, 1, 6, 1e-9);
  EXPECT_TRUE(Check(cost, w.data()));
}

TEST(ComponentCostTest, ResidualIsTheNormOfPvuMinusV) {
  const Eigen::Vector3d u(0.3, -1.2, 0.7), v(0.5, 0.1, -0.4);
  const double r = ComponentResidual(u.data(), v.data(), 3, 0.0, nullptr);
  const Eigen::Vector3d pv = v * v.dot(u) / v.squaredNorm();
  EXPECT_NEAR(std::abs(r), (pv - v).norm(), 1e-14);
}

struct ConstraintCase {
  int dim, rows, task_rows;
  bool task;
};
// How ctest names a case (GoogleTest would print the bytes, padding too,
// which change from build to build).
void PrintTo(const ConstraintCase& c, std::ostream* os) {
  *os << "D" << c.dim << "_k" << c.rows << "_of" << c.task_rows
      << (c.task ? "_task" : "_state");
}

class ConstraintCostTest : public ::testing::TestWithParam<ConstraintCase> {};

// ∂(P_M u)/∂W grows as 1/σ_min(M_n), and the checker's numeric Jacobian
// (Ridders' extrapolation from steps of 1 % of each weight) is only exact
// where M_n is far from rank deficient at that scale. A first random draw
// for D = 3, k = 1, m = 2 had ‖M_n‖ ≈ 0.01 at two samples (‖Λ_n‖ = 0.03 at
// one) and failed, although the analytic Jacobian there equals central
// differences (h = 10⁻⁶, and Ceres' CENTRAL numeric Jacobian) to 10⁻⁸.
// Weights and features are of order one, so a sample (its features and
// task Jacobian) is redrawn until σ_min(M_n) ≥ 0.2: the test checks the
// formula, not the step.
TEST_P(ConstraintCostTest, JacobianMatchesNumericDifferences) {
  const ConstraintCase c = GetParam();
  srand(5 + c.dim + c.rows);
  const int samples = 6, features_count = 4;
  RowMatrix features = RowMatrix::Random(samples, features_count).cwiseAbs();
  const RowMatrix u = RowMatrix::Random(samples, c.dim);
  RowMatrix jacobian = RowMatrix::Random(samples, c.task_rows * c.dim);
  RowMatrix w = RowMatrix::Random(features_count, c.rows * c.task_rows);
  for (int n = 0; n < samples; ++n) {
    for (int attempt = 0;; ++attempt) {
      ASSERT_LT(attempt, 1000);
      const Eigen::RowVectorXd flat = features.row(n) * w;
      const Eigen::MatrixXd lambda =
          Eigen::Map<const RowMatrix>(flat.data(), c.rows, c.task_rows);
      const Eigen::MatrixXd m =
          c.task ? Eigen::MatrixXd(
                       lambda * Eigen::Map<const RowMatrix>(
                                    jacobian.row(n).data(), c.task_rows, c.dim))
                 : lambda;
      const double smallest =
          Eigen::JacobiSVD<Eigen::MatrixXd>(m).singularValues().minCoeff();
      if (smallest >= 0.2) break;
      features.row(n) = Eigen::RowVectorXd::Random(features_count).cwiseAbs();
      jacobian.row(n) = Eigen::RowVectorXd::Random(c.task_rows * c.dim);
    }
  }
  ConstraintSamples s;
  s.features = &features;
  s.motions = &u;
  s.task_jacobian = c.task ? &jacobian : nullptr;
  s.rows = c.rows;
  s.task_rows = c.task_rows;
  const ConstraintCost cost(s, 0, samples);
  EXPECT_TRUE(Check(cost, w.data()));
}

// r = P_M u equals AᵀA u for the orthonormalised rows A, so ‖r‖ = ‖A u‖
// (k = 1: the scalar r = ±‖A u‖).
TEST_P(ConstraintCostTest, ResidualIsTheAnnihilatedPart) {
  const ConstraintCase c = GetParam();
  const RowMatrix features = RowMatrix::Constant(1, 1, 1.0);
  const RowMatrix u = RowMatrix::Random(1, c.dim);
  const RowMatrix jacobian = RowMatrix::Random(1, c.task_rows * c.dim);
  ConstraintSamples s;
  s.features = &features;
  s.motions = &u;
  s.task_jacobian = c.task ? &jacobian : nullptr;
  s.rows = c.rows;
  s.task_rows = c.task_rows;
  const RowMatrix w = RowMatrix::Random(1, c.rows * c.task_rows);
  Eigen::VectorXd r(ConstraintResidualSize(s));
  ASSERT_TRUE(ConstraintResidual(s, 0, w.data(), r.data(), nullptr));
  RowMatrix m = Eigen::Map<const RowMatrix>(w.data(), c.rows, c.task_rows);
  if (c.task) {
    m = m * Eigen::Map<const RowMatrix>(jacobian.data(), c.task_rows, c.dim);
  }
  const Eigen::MatrixXd q = m.transpose().householderQr().householderQ();
  const Eigen::MatrixXd a = q.leftCols(c.rows).transpose();
  const Eigen::VectorXd au = a * u.row(0).transpose();
  if (c.rows == 1) {  // the scalar residual, ± the annihilated part
    ASSERT_EQ(r.size(), 1);
    EXPECT_NEAR(std::abs(r[0]), au.norm(), 1e-12);
  } else {
    EXPECT_LT((r - a.transpose() * au).norm(), 1e-12);
  }
}

INSTANTIATE_TEST_SUITE_P(Forms, ConstraintCostTest,
                         ::testing::Values(ConstraintCase{2, 1, 2, false},
                                           ConstraintCase{3, 2, 3, false},
                                           ConstraintCase{4, 2, 4, false},
                                           ConstraintCase{3, 1, 2, true},
                                           ConstraintCase{5, 1, 5, false},
                                           ConstraintCase{4, 1, 3, true},
                                           ConstraintCase{4, 2, 3, true}),
                         // D, k, task rows and form in the ctest name (the
                         // default prints the struct's bytes, padding too).
                         [](const auto& info) {
                           const ConstraintCase& c = info.param;
                           return "D" + std::to_string(c.dim) + "_k" +
                                  std::to_string(c.rows) + "_of" +
                                  std::to_string(c.task_rows) +
                                  (c.task ? "_task" : "_state");
                         });

TEST(ConstraintPriorCostTest, JacobianMatchesNumericDifferences) {
  Eigen::VectorXd w = Eigen::VectorXd::Random(6);
  const ConstraintPriorCost cost(Eigen::VectorXd::Random(6), 0.7);
  EXPECT_TRUE(Check(cost, w.data()));
}

}  // namespace
}  // namespace nullspace
