// The RKHS penalty of RBF potentials (solvers/selection/rkhs_penalty.h), the
// whitened rows it is fitted with (problems/rows/whitened_rows.h), the fit it
// gives against the closed form, and the cross-validation folds of the search.
#include "solvers/selection/rkhs_penalty.h"

#include <ceres/gradient_checker.h>
#include <gtest/gtest.h>

#include <memory>
#include <set>

#include "problems/rows/linear_rows_cost.h"
#include "problems/rows/potential_rows.h"
#include "problems/rows/trajectory_potential.h"
#include "problems/rows/whitened_cost.h"
#include "problems/rows/whitened_rows.h"
#include "solvers/linalg/linear_least_squares.h"
#include "solvers/methods/potential_solver.h"
#include "solvers/selection/hyperparameter_search.h"
#include "solvers/selection/kmeans.h"
#include "tests/potential/synthetic_data.h"
#include <nullspace/models/rbf_potential.h>

namespace nullspace {

using internal::AccumulateNormalEquations;
using internal::FitPotential;
using internal::FoldAssignment;
using internal::HyperparameterSearchOptions;
using internal::KMeansCentres;
using internal::KnownProjectionRows;
using internal::kRkhsMaxCentres;
using internal::kRkhsTolerance;
using internal::LinearRows;
using internal::LinearRowsCost;
using internal::NormalEquations;
using internal::RbfFitOptions;
using internal::RbfKernelMatrix;
using internal::RkhsWhitening;
using internal::SamplesWithAction;
using internal::SolveRidge;
using internal::TrajectoryPotentialCost;
using internal::TrajectoryRange;
using internal::UnknownProjectionRows;
using internal::UseRkhsPenalty;
using internal::WhitenedCost;
using internal::WhitenedRows;
using internal::WhitenRbfBasis;

namespace {

using test::MakeSyntheticData;
using test::SyntheticOptions;

Dataset Data(int64_t samples, unsigned seed) {
  SyntheticOptions options;
  options.samples = samples;
  options.seed = seed;
  return MakeSyntheticData(test::SinusoidalPotential, options);
}

TEST(RkhsPenaltyTest, KernelMatrixIsTheBasisAtTheCentres) {
  const Dataset data = Data(200, 3);
  const GaussianRbf basis(KMeansCentres(data.x, 9), 0.6);
  const MatrixXd kernel = RbfKernelMatrix(basis);
  for (int j = 0; j < basis.size(); ++j) {
    VectorXd unit = VectorXd::Zero(basis.size());
    unit(j) = 1.0;
    const RbfPotential psi_j(basis, unit);
    for (int k = 0; k < basis.size(); ++k) {
      EXPECT_NEAR(kernel(j, k), psi_j.Potential(basis.centres().row(k).data()),
                  1e-15);
    }
  }
}

// TᵀΨT = I, and for w = T v the penalty wᵀΨw is ‖v‖².
TEST(RkhsPenaltyTest, WhiteningIsOrthonormalInTheKernelMetric) {
  const Dataset data = Data(300, 4);
  for (double width : {0.2, 0.6, 8.0}) {
    const GaussianRbf basis(KMeansCentres(data.x, 30), width);
    const MatrixXd kernel = RbfKernelMatrix(basis);
    const RkhsWhitening white = WhitenRbfBasis(basis);
    ASSERT_EQ(white.transform.cols(), white.kept);
    const MatrixXd identity =
        white.transform.transpose() * kernel * white.transform;
    // Rounding in the smallest kept directions grows like condition · ε.
    const double tolerance = 1e-15 * white.condition + 1e-12;
    EXPECT_LT((identity - MatrixXd::Identity(white.kept, white.kept))
                  .cwiseAbs()
                  .maxCoeff(),
              std::max(tolerance, 1e-9))
        << "width " << width;
    EXPECT_LE(white.condition, 1.0 / kRkhsTolerance * (1 + 1e-12));
    const VectorXd v = VectorXd::Random(white.kept);
    const VectorXd w = white.transform * v;
    EXPECT_NEAR(w.dot(kernel * w), v.squaredNorm(),
                std::max(tolerance, 1e-9) * v.squaredNorm());
    if (width == 0.2) {
      EXPECT_EQ(white.kept, basis.size());
    }
  }
}

// A nearly flat basis has directions below the rounding level: dropped.
TEST(RkhsPenaltyTest, NearlyFlatBasisDropsDirections) {
  const Dataset data = Data(400, 4);
  const GaussianRbf basis(KMeansCentres(data.x, 100), 50.0);
  const RkhsWhitening white = WhitenRbfBasis(basis);
  EXPECT_LT(white.kept, basis.size());
  EXPECT_GE(white.kept, 1);
  EXPECT_TRUE(white.transform.allFinite());
}

TEST(WhitenedRowsTest, RowsAreTheRawRowsTimesTheTransform) {
  const Dataset data = Data(40, 5);
  const GaussianRbf basis(KMeansCentres(data.x, 8), 0.7);
  const MatrixXd transform = MatrixXd::Random(8, 5);
  const KnownProjectionRows raw(&basis, &data);
  const WhitenedRows rows(std::make_unique<KnownProjectionRows>(&basis, &data),
                          transform);
  ASSERT_EQ(rows.num_parameters(), 5);
  const int d = data.dim;
  RowMatrix b(d, 8), bt(d, 5);
  VectorXd y(d), yt(d);
  for (int64_t n = 0; n < data.size(); ++n) {
    raw.Rows(n, b.data(), y.data());
    rows.Rows(n, bt.data(), yt.data());
    EXPECT_LT((bt - b * transform).cwiseAbs().maxCoeff(), 1e-14);
    EXPECT_EQ(y, yt);
  }
}

TEST(WhitenedRowsTest, CeresJacobianIsCorrect) {
  const Dataset data = Data(20, 6);
  const GaussianRbf basis(KMeansCentres(data.x, 6), 0.7);
  const WhitenedRows rows(std::make_unique<UnknownProjectionRows>(
                              &basis, &data, SamplesWithAction(data)),
                          WhitenRbfBasis(basis).transform);
  VectorXd v = VectorXd::Random(rows.num_parameters());
  LinearRowsCost cost(&rows, 0, rows.num_samples());
  ceres::NumericDiffOptions numeric;
  const std::vector<const ceres::Manifold*>* manifolds = nullptr;
  ceres::GradientChecker checker(&cost, manifolds, numeric);
  ceres::GradientChecker::ProbeResults results;
  double* parameters[] = {v.data()};
  EXPECT_TRUE(checker.Probe(parameters, 1e-7, &results)) << results.error_log;
}

// r(T v, c) of the wrapped cost, with the chain-rule Jacobian in v and the
// other blocks untouched.
TEST(WhitenedCostTest, IsTheWrappedCostAtTvAndItsJacobianIsCorrect) {
  const test::SmallTrajectoryProblem problem =
      test::MakeSmallTrajectoryProblem();
  const TrajectoryRange traj = problem.trajs[1];
  const MatrixXd transform = MatrixXd::Random(5, 3);
  WhitenedCost cost(
      new TrajectoryPotentialCost(&problem.basis, &problem.data,
                                  &problem.values, traj.begin, traj.end),
      &transform);
  ASSERT_EQ(cost.parameter_block_sizes(), (std::vector<int32_t>{3, 1}));
  VectorXd v = VectorXd::Random(3);
  double offset = 0.3;
  const std::vector<const ceres::Manifold*>* manifolds = nullptr;
  ceres::GradientChecker checker(&cost, manifolds, ceres::NumericDiffOptions());
  ceres::GradientChecker::ProbeResults results;
  double* parameters[] = {v.data(), &offset};
  EXPECT_TRUE(checker.Probe(parameters, 1e-7, &results)) << results.error_log;

  const TrajectoryPotentialCost inner(&problem.basis, &problem.data,
                                      &problem.values, traj.begin, traj.end);
  const VectorXd w = transform * v;
  const double* raw[] = {w.data(), &offset};
  const double* white[] = {v.data(), &offset};
  VectorXd expected(cost.num_residuals()), got(cost.num_residuals());
  ASSERT_TRUE(inner.Evaluate(raw, expected.data(), nullptr));
  ASSERT_TRUE(cost.Evaluate(white, got.data(), nullptr));
  EXPECT_LT((got - expected).cwiseAbs().maxCoeff(), 1e-14);
}

// The fit with a given λ minimises (1/R) Σ‖B_n w − y_n‖² + λ wᵀΨw: on a
// well-conditioned basis it equals the closed form (BᵀB + λRΨ) w = Bᵀy.
TEST(RkhsPenaltyTest, FitEqualsTheClosedForm) {
  const Dataset data = Data(400, 7);
  const RowMatrix centres = KMeansCentres(data.x, 15);
  const GaussianRbf basis(centres, 0.5);
  for (ProjectionMode projection :
       {ProjectionMode::kKnown, ProjectionMode::kUnknown}) {
    const bool known = projection == ProjectionMode::kKnown;
    std::unique_ptr<LinearRows> raw;
    if (known) {
      raw = std::make_unique<KnownProjectionRows>(&basis, &data);
    } else {
      raw = std::make_unique<UnknownProjectionRows>(&basis, &data,
                                                    SamplesWithAction(data));
    }
    const double ridge = 1e-3;
    NormalEquations sums = AccumulateNormalEquations(*raw);
    const MatrixXd lhs = sums.lhs + ridge * sums.rows * RbfKernelMatrix(basis);
    const VectorXd expected = lhs.ldlt().solve(sums.rhs);

    ProblemSpec spec;
    spec.path = "problem.yaml";
    spec.method = Method::kPotential;
    spec.projection = projection;
    spec.model.width = 0.5;
    spec.model.regularization = ridge;
    RbfFitOptions options;
    options.centres.centres = centres;
    const SolveResult result = FitPotential(spec, data, projection, options);
    EXPECT_EQ(result.model.hyperparameters["penalty"], "rkhs");
    const auto& fitted = static_cast<const RbfPotential&>(*result.model.model);
    EXPECT_LT((fitted.weights() - expected).cwiseAbs().maxCoeff(),
              1e-8 * expected.cwiseAbs().maxCoeff())
        << result.report;
    // `penalty: ridge` gives the plain-ridge minimiser, a different model.
    const VectorXd ridge_w = SolveRidge(sums, ridge).w;
    EXPECT_GT((ridge_w - expected).cwiseAbs().maxCoeff(),
              1e-3 * expected.cwiseAbs().maxCoeff());
    spec.model.penalty = PenaltyKind::kRidge;
    const SolveResult plain = FitPotential(spec, data, projection, options);
    EXPECT_EQ(plain.model.hyperparameters["penalty"], "ridge");
    const auto& plain_fit =
        static_cast<const RbfPotential&>(*plain.model.model);
    EXPECT_LT((plain_fit.weights() - ridge_w).cwiseAbs().maxCoeff(),
              1e-8 * ridge_w.cwiseAbs().maxCoeff())
        << plain.report;
  }
}

TEST(RkhsPenaltyTest, NoPenaltyAndLargeProblemsUseTheRidge) {
  ModelSpec model;
  EXPECT_TRUE(UseRkhsPenalty(model, 100, 10));
  EXPECT_FALSE(UseRkhsPenalty(model, 100, kRkhsMaxCentres + 1));
  EXPECT_FALSE(UseRkhsPenalty(model, 1000000, 200));
  model.regularization = 1e-6;
  EXPECT_TRUE(UseRkhsPenalty(model, 100, 10));
  model.penalty = PenaltyKind::kRidge;
  EXPECT_FALSE(UseRkhsPenalty(model, 100, 10));
  model.penalty = PenaltyKind::kRkhs;
  EXPECT_TRUE(UseRkhsPenalty(model, 1000000, 200));
  model.regularization = 0.0;  // nothing to penalise
  EXPECT_FALSE(UseRkhsPenalty(model, 100, 10));
}

// Every group lands in exactly one fold, whole; folds differ in size by at
// most one group.
TEST(FoldAssignmentTest, WholeGroupsRoundRobin) {
  HyperparameterSearchOptions options;
  std::vector<int64_t> groups;
  for (int g = 0; g < 23; ++g)
    for (int i = 0; i < 5; ++i) groups.push_back(100 + 3 * g);
  options.groups = groups;
  const std::vector<int> fold =
      FoldAssignment(static_cast<int64_t>(groups.size()), 10, options);
  std::vector<std::set<int64_t>> members(10);
  for (size_t n = 0; n < groups.size(); ++n) {
    ASSERT_GE(fold[n], 0);
    ASSERT_LT(fold[n], 10);
    members[fold[n]].insert(groups[n]);
    // Same group, same fold.
    if (n > 0 && groups[n] == groups[n - 1]) {
      EXPECT_EQ(fold[n], fold[n - 1]);
    }
  }
  for (const auto& m : members) {
    EXPECT_GE(m.size(), 2u);
    EXPECT_LE(m.size(), 3u);
  }
  // Fewer units than folds: one fold per unit.
  options.groups.clear();
  const std::vector<int> few = FoldAssignment(3, 10, options);
  EXPECT_EQ(std::set<int>(few.begin(), few.end()), (std::set<int>{0, 1, 2}));
}

}  // namespace
}  // namespace nullspace
