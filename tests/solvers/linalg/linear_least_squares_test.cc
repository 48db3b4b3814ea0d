// The linear least-squares layer: normal equations vs Ceres on the same
// problem, ridge semantics, the held-out search and the cost functions'
// analytic Jacobians.
#include "solvers/linalg/linear_least_squares.h"

#include <ceres/gradient_checker.h>
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <memory>

#include "problems/rows/linear_rows_cost.h"
#include "problems/rows/potential_rows.h"
#include "problems/rows/ridge_cost.h"
#include "problems/rows/trajectory_potential.h"
#include "solvers/linalg/ceres_linear_fit.h"
#include "solvers/selection/hyperparameter_search.h"
#include "solvers/selection/kmeans.h"
#include "tests/potential/synthetic_data.h"

namespace nullspace {

using internal::AccumulateNormalEquations;
using internal::AccumulatePartNormalEquations;
using internal::CentredTrajectoryRows;
using internal::CeresLinearFit;
using internal::FitLinearRowsWithCeres;
using internal::HeldOutMask;
using internal::HyperparameterCandidate;
using internal::HyperparameterChoice;
using internal::HyperparameterSearchOptions;
using internal::KMeansCentres;
using internal::KnownProjectionRows;
using internal::LinearRows;
using internal::LinearRowsCost;
using internal::MeanNearestCentreDistance;
using internal::NormalEquations;
using internal::RidgeCost;
using internal::RidgeSolution;
using internal::RowsForWidth;
using internal::SamplesWithAction;
using internal::SearchHyperparameters;
using internal::SolveRidge;
using internal::SquaredResidual;
using internal::TrajectoryPotentialCost;
using internal::TrajectoryRange;
using internal::UnknownProjectionRows;

namespace {

using test::MakeSyntheticData;
using test::SyntheticOptions;

struct Fixture {
  Dataset data;
  GaussianRbf basis;
};

Fixture MakeFixture(int64_t samples, int centres, double width, unsigned seed) {
  SyntheticOptions options;
  options.samples = samples;
  options.seed = seed;
  Fixture f;
  f.data = MakeSyntheticData(test::SinusoidalPotential, options);
  f.basis = GaussianRbf(KMeansCentres(f.data.x, centres), width);
  return f;
}

TEST(LinearLeastSquaresTest, NormalEquationsMatchDirectSums) {
  Fixture f = MakeFixture(300, 12, 0.6, 3);
  KnownProjectionRows rows(&f.basis, &f.data);
  // Dense B and y.
  const int p = rows.num_parameters();
  RowMatrix b(rows.num_samples() * 3, p);
  VectorXd y(rows.num_samples() * 3);
  for (int64_t n = 0; n < rows.num_samples(); ++n) {
    rows.Rows(n, b.row(3 * n).data(), y.data() + 3 * n);
  }
  for (int threads : {1, 2, 3}) {
    const NormalEquations eq = AccumulateNormalEquations(rows, threads);
    EXPECT_EQ(eq.rows, 900);
    EXPECT_EQ(eq.samples, 300);
    EXPECT_LT((eq.lhs - MatrixXd(b.transpose() * b)).norm(),
              1e-10 * eq.lhs.norm());
    EXPECT_LT((eq.rhs - b.transpose() * y).norm(), 1e-10 * eq.rhs.norm());
    EXPECT_NEAR(eq.yy, y.squaredNorm(), 1e-10 * eq.yy);
  }
  // Split: the parts add up to the whole.
  const std::vector<char> mask = HeldOutMask(300, 0.2, 7);
  NormalEquations train, validation;
  AccumulateNormalEquations(rows, mask, 2, &train, &validation);
  EXPECT_EQ(validation.samples, 60);
  EXPECT_EQ(train.samples, 240);
  const NormalEquations all = AccumulateNormalEquations(rows, 1);
  EXPECT_LT((train.lhs + validation.lhs - all.lhs).norm(),
            1e-10 * all.lhs.norm());
  // SquaredResidual from sums equals the direct one.
  const VectorXd w = VectorXd::Random(p);
  EXPECT_NEAR(SquaredResidual(all, w), (b * w - y).squaredNorm(),
              1e-8 * (b * w - y).squaredNorm());
  EXPECT_NEAR(SquaredResidual(rows, w, 2), (b * w - y).squaredNorm(),
              1e-10 * (b * w - y).squaredNorm());
}

TEST(LinearLeastSquaresTest, PartSumsEqualDirectSumsOverEachPart) {
  Fixture f = MakeFixture(2000, 12, 0.6, 4);
  KnownProjectionRows rows(&f.basis, &f.data);
  const int p = rows.num_parameters();
  // Five parts of uneven size, part 3 empty (n² mod 7 is 0, 1, 2 or 4), and
  // every 11th sample in none.
  std::vector<int> part(rows.num_samples());
  for (int64_t n = 0; n < rows.num_samples(); ++n) {
    part[n] = n % 11 == 0 ? -1 : static_cast<int>((n * n) % 7) % 5;
  }
  std::vector<NormalEquations> expected(5, NormalEquations(p));
  RowMatrix b(3, p);
  VectorXd y(3);
  for (int64_t n = 0; n < rows.num_samples(); ++n) {
    if (part[n] < 0) continue;
    rows.Rows(n, b.data(), y.data());
    NormalEquations& e = expected[part[n]];
    e.lhs += b.transpose() * b;
    e.rhs += b.transpose() * y;
    e.yy += y.squaredNorm();
    e.samples += 1;
    e.rows += 3;
  }
  std::vector<NormalEquations> first;
  for (int threads : {1, 2, 3, 8}) {
    const std::vector<NormalEquations> sums =
        AccumulatePartNormalEquations(rows, part, 5, threads);
    ASSERT_EQ(sums.size(), 5u);
    for (int k = 0; k < 5; ++k) {
      EXPECT_EQ(sums[k].samples, expected[k].samples) << k;
      EXPECT_EQ(sums[k].rows, expected[k].rows) << k;
      EXPECT_LE((sums[k].lhs - expected[k].lhs).norm(),
                1e-10 * expected[k].lhs.norm())
          << k << " threads " << threads;
      EXPECT_LE((sums[k].rhs - expected[k].rhs).norm(),
                1e-10 * expected[k].rhs.norm());
      EXPECT_NEAR(sums[k].yy, expected[k].yy, 1e-10 * expected[k].yy);
      // Both triangles.
      EXPECT_EQ(sums[k].lhs, MatrixXd(sums[k].lhs.transpose()));
    }
    if (threads == 2) first = sums;
  }
  EXPECT_EQ(first[3].samples, 0);
  // The same thread count gives the same rounding, run after run.
  const std::vector<NormalEquations> again =
      AccumulatePartNormalEquations(rows, part, 5, 2);
  for (int k = 0; k < 5; ++k) {
    EXPECT_EQ(again[k].lhs, first[k].lhs);
    EXPECT_EQ(again[k].rhs, first[k].rhs);
  }
}

TEST(LinearLeastSquaresTest, RidgeSolutionMinimisesTheObjective) {
  Fixture f = MakeFixture(200, 10, 0.7, 5);
  UnknownProjectionRows rows(&f.basis, &f.data, SamplesWithAction(f.data));
  const NormalEquations eq = AccumulateNormalEquations(rows);
  const double ridge = 1e-3;
  const RidgeSolution s = SolveRidge(eq, ridge);
  ASSERT_TRUE(s.ok) << s.message;
  // Gradient of (1/R)‖Bw − y‖² + λ‖w‖² vanishes.
  const VectorXd gradient =
      (eq.lhs * s.w - eq.rhs) / static_cast<double>(eq.rows) + ridge * s.w;
  EXPECT_LT(gradient.norm(), 1e-10 * eq.rhs.norm());
}

TEST(LinearLeastSquaresTest, SingularSystemIsReportedNotSolved) {
  Fixture f = MakeFixture(50, 5, 0.5, 2);
  KnownProjectionRows rows(&f.basis, &f.data);
  NormalEquations eq = AccumulateNormalEquations(rows);
  eq.lhs.row(0).setZero();
  eq.lhs.col(0).setZero();
  EXPECT_FALSE(SolveRidge(eq, 0.0).ok);
  EXPECT_TRUE(SolveRidge(eq, 1e-6).ok);
}

// Both paths solve the same linear problem: they must agree to 1e-8.
TEST(LinearLeastSquaresTest, CeresAgreesWithNormalEquations) {
  Fixture f = MakeFixture(500, 20, 0.8, 11);
  for (bool known : {true, false}) {
    std::unique_ptr<LinearRows> rows;
    if (known) {
      rows = std::make_unique<KnownProjectionRows>(&f.basis, &f.data);
    } else {
      rows = std::make_unique<UnknownProjectionRows>(&f.basis, &f.data,
                                                     SamplesWithAction(f.data));
    }
    for (double ridge : {0.0, 1e-4}) {
      const RidgeSolution direct =
          SolveRidge(AccumulateNormalEquations(*rows), ridge);
      ASSERT_TRUE(direct.ok);
      for (LinearSolverKind kind :
           {LinearSolverKind::kAuto, LinearSolverKind::kDenseNormalCholesky}) {
        SolverSpec solver;
        solver.linear_solver = kind;
        const CeresLinearFit fit = FitLinearRowsWithCeres(*rows, ridge, solver);
        EXPECT_TRUE(fit.converged) << fit.report;
        const double scale = direct.w.cwiseAbs().maxCoeff();
        EXPECT_LT((fit.w - direct.w).cwiseAbs().maxCoeff(), 1e-8 * scale)
            << "known=" << known << " ridge=" << ridge << "\n"
            << fit.report;
      }
    }
  }
}

void CheckGradient(ceres::CostFunction* cost, std::vector<double*> parameters) {
  ceres::NumericDiffOptions numeric;
  const std::vector<const ceres::Manifold*>* manifolds = nullptr;
  ceres::GradientChecker checker(cost, manifolds, numeric);
  ceres::GradientChecker::ProbeResults results;
  EXPECT_TRUE(checker.Probe(parameters.data(), 1e-7, &results))
      << results.error_log;
}

TEST(CostFunctionTest, KnownProjectionJacobianIsCorrect) {
  Fixture f = MakeFixture(20, 6, 0.7, 4);
  KnownProjectionRows rows(&f.basis, &f.data);
  VectorXd w = VectorXd::Random(rows.num_parameters());
  LinearRowsCost cost(&rows, 3, 11);
  EXPECT_EQ(cost.num_residuals(), 8 * 3);
  CheckGradient(&cost, {w.data()});
}

TEST(CostFunctionTest, UnknownProjectionJacobianIsCorrect) {
  Fixture f = MakeFixture(20, 6, 0.7, 4);
  UnknownProjectionRows rows(&f.basis, &f.data, SamplesWithAction(f.data));
  VectorXd w = VectorXd::Random(rows.num_parameters());
  LinearRowsCost cost(&rows, 0, rows.num_samples());
  CheckGradient(&cost, {w.data()});
}

TEST(CostFunctionTest, TrajectoryPotentialJacobianIsCorrect) {
  const test::SmallTrajectoryProblem problem =
      test::MakeSmallTrajectoryProblem();
  const Dataset& data = problem.data;
  const GaussianRbf& basis = problem.basis;
  const std::vector<TrajectoryRange>& trajs = problem.trajs;
  const VectorXd& values = problem.values;
  VectorXd w = VectorXd::Random(5);
  double offset = 0.3;
  TrajectoryPotentialCost cost(&basis, &data, &values, trajs[1].begin + 1,
                               trajs[1].end);
  EXPECT_EQ(cost.num_residuals(), 5);
  CheckGradient(&cost, {w.data(), &offset});
  // The residual is ψᵀw − (φ̃ + c).
  double residuals[5];
  const double* parameters[2] = {w.data(), &offset};
  ASSERT_TRUE(cost.Evaluate(parameters, residuals, nullptr));
  std::vector<double> psi(5);
  basis.Values(data.x.row(trajs[1].begin + 1).data(), psi.data());
  EXPECT_NEAR(residuals[0],
              Eigen::Map<VectorXd>(psi.data(), 5).dot(w) -
                  values(trajs[1].begin + 1) - offset,
              1e-14);
  // The centred rows (offsets eliminated) as a Ceres cost.
  CentredTrajectoryRows centred(&basis, &data, &values, trajs);
  LinearRowsCost centred_cost(&centred, 0, centred.num_samples());
  CheckGradient(&centred_cost, {w.data()});
}

TEST(CostFunctionTest, RidgeJacobianIsCorrect) {
  VectorXd w = VectorXd::Random(5);
  RidgeCost cost(5, 0.3);
  CheckGradient(&cost, {w.data()});
}

// The residual itself: N∇φ − u vanishes at the generating weights.
TEST(CostFunctionTest, ResidualsVanishAtTheTruePotential) {
  const RowMatrix centres = RowMatrix::Random(8, 3);
  VectorXd weights = VectorXd::Random(8);
  const RbfPotential truth(GaussianRbf(centres, 0.6), weights);
  SyntheticOptions options;
  options.samples = 30;
  const Dataset data =
      MakeSyntheticData(test::RbfPotentialFunction(truth), options);
  const GaussianRbf basis(centres, 0.6);
  KnownProjectionRows known(&basis, &data);
  UnknownProjectionRows unknown(&basis, &data, SamplesWithAction(data));
  EXPECT_LT(SquaredResidual(known, weights), 1e-24);
  EXPECT_LT(SquaredResidual(unknown, weights), 1e-24);
  EXPECT_GT(SquaredResidual(known, VectorXd::Zero(8)), 1e-3);
}

TEST(HyperparameterSearchTest, HeldOutMaskIsFixedAndSized) {
  const std::vector<char> a = HeldOutMask(100, 0.2, 3);
  EXPECT_EQ(std::count(a.begin(), a.end(), 1), 20);
  EXPECT_EQ(a, HeldOutMask(100, 0.2, 3));
  EXPECT_NE(a, HeldOutMask(100, 0.2, 4));
  const std::vector<char> b = HeldOutMask(2, 0.01, 3);
  EXPECT_EQ(std::count(b.begin(), b.end(), 1), 1);
  EXPECT_TRUE(HeldOutMask(1, 0.5, 3) == std::vector<char>(1, 0));
}

// The search's problem: known-projection rows of one fixture for any width.
struct SearchFixture {
  Fixture f = MakeFixture(600, 30, 1.0, 9);
  std::vector<std::unique_ptr<GaussianRbf>> bases;
  RowsForWidth rows_for_width = [this](double width) {
    bases.push_back(std::make_unique<GaussianRbf>(f.basis.centres(), width));
    return std::unique_ptr<LinearRows>(
        std::make_unique<KnownProjectionRows>(bases.back().get(), &f.data));
  };
  double LengthScale() const {
    return MeanNearestCentreDistance(f.basis.centres(), f.data.x);
  }
  // The search over every width of the default grid.
  HyperparameterChoice EveryWidth(double length_scale) const {
    HyperparameterSearchOptions every;
    every.width_patience = 0;
    return SearchHyperparameters(rows_for_width, length_scale, std::nullopt,
                                 std::nullopt, every, "test");
  }
};

TEST(HyperparameterSearchTest, PicksTheCandidateWithTheLowestHeldOutError) {
  SearchFixture search;
  const Fixture& f = search.f;
  const RowsForWidth& rows_for_width = search.rows_for_width;
  HyperparameterSearchOptions options;
  options.width_patience = 0;  // every width
  const double scale = MeanNearestCentreDistance(f.basis.centres(), f.data.x);
  const HyperparameterChoice choice = SearchHyperparameters(
      rows_for_width, scale, std::nullopt, std::nullopt, options, "test");
  EXPECT_TRUE(choice.validated);
  EXPECT_EQ(choice.candidates.size(),
            options.width_factors.size() * options.ridge_factors.size());
  for (const HyperparameterCandidate& c : choice.candidates) {
    if (c.ok) {
      EXPECT_GE(c.validation_error, choice.validation_error);
    }
  }
  EXPECT_LT(choice.validation_error, 1e-2);
  // A large data set is searched on a subset.
  HyperparameterSearchOptions subset = options;
  subset.max_samples = 200;
  const HyperparameterChoice sub = SearchHyperparameters(
      rows_for_width, scale, std::nullopt, std::nullopt, subset, "test");
  EXPECT_TRUE(sub.validated);
  EXPECT_NEAR(sub.train_samples + sub.validation_samples, 200, 2);
  EXPECT_LT(sub.validation_error, 1e-2);
  // Fixed values are not searched.
  const HyperparameterChoice fixed =
      SearchHyperparameters(rows_for_width, scale, 0.5, 1e-3, options, "test");
  EXPECT_EQ(fixed.width, 0.5);
  EXPECT_EQ(fixed.ridge, 1e-3);
  EXPECT_EQ(fixed.candidates.size(), 1u);
  EXPECT_FALSE(fixed.width_searched);
}

TEST(HyperparameterSearchTest, GoesPastTheGridWhenTheWidestIsBest) {
  SearchFixture search;
  const Fixture& f = search.f;
  const RowsForWidth& rows_for_width = search.rows_for_width;
  const double scale = MeanNearestCentreDistance(f.basis.centres(), f.data.x);
  // A length scale far too small: every grid width is too narrow.
  const double small = scale / 64.0;
  HyperparameterSearchOptions grid_only;
  grid_only.wider_widths = 0;
  const HyperparameterChoice on_grid = SearchHyperparameters(
      rows_for_width, small, std::nullopt, std::nullopt, grid_only, "test");
  EXPECT_DOUBLE_EQ(on_grid.width, 16.0 * small);
  const HyperparameterChoice wider =
      SearchHyperparameters(rows_for_width, small, std::nullopt, std::nullopt,
                            HyperparameterSearchOptions(), "test");
  EXPECT_GT(wider.width, 16.0 * small);
  EXPECT_LE(wider.width, 256.0 * small);
  EXPECT_LT(wider.validation_error, on_grid.validation_error);
  // Every width tried past the grid doubled the last.
  for (const HyperparameterCandidate& c : wider.candidates) {
    if (c.width > 16.0 * small) {
      const double steps = std::log2(c.width / (16.0 * small));
      EXPECT_NEAR(steps, std::round(steps), 1e-9);
    }
  }
}

// Starting in the middle of the grid (start_width_factor) and going wider,
// then narrower, finds what trying every width finds — from any start, on
// this fixture's unimodal error — and from a start at the best, in fewer
// widths than from the widest down.
TEST(HyperparameterSearchTest, MiddleOutFindsTheChoiceOfEveryWidth) {
  SearchFixture search;
  const RowsForWidth& rows_for_width = search.rows_for_width;
  const double scale = search.LengthScale();
  const HyperparameterChoice all = search.EveryWidth(scale);
  const HyperparameterSearchOptions every;
  const HyperparameterChoice widest_first =
      SearchHyperparameters(rows_for_width, scale, std::nullopt, std::nullopt,
                            HyperparameterSearchOptions(), "test");
  const size_t per_width = every.ridge_factors.size();
  for (const double start :
       {0.5, 1.0, 2.0, 4.0, 8.0, 16.0, all.width / scale}) {
    HyperparameterSearchOptions middle_out;
    middle_out.start_width_factor = start;
    const HyperparameterChoice choice = SearchHyperparameters(
        rows_for_width, scale, std::nullopt, std::nullopt, middle_out, "test");
    SCOPED_TRACE(start);
    EXPECT_EQ(choice.width, all.width);
    EXPECT_EQ(choice.ridge, all.ridge);
    ASSERT_EQ(choice.candidates.size() % per_width, 0u);
    // The first width tried is the grid's nearest to the start.
    double nearest = every.width_factors[0];
    for (double w : every.width_factors) {
      if (std::abs(std::log(w / start)) < std::abs(std::log(nearest / start))) {
        nearest = w;
      }
    }
    EXPECT_DOUBLE_EQ(choice.candidates[0].width, nearest * scale);
    if (start == all.width / scale) {
      EXPECT_LT(choice.candidates.size(), widest_first.candidates.size());
      // The best, two wider, two narrower.
      EXPECT_LE(choice.candidates.size(), 5 * per_width);
    }
  }
}

// With a length scale far too small, every width near the start fits
// nothing (held-out errors ≈ 1, and not falling on the way to the widths
// that fit): the middle-out search does not trust its best and searches
// from the widest down as well, past the grid, as that order alone does.
TEST(HyperparameterSearchTest, MiddleOutFallsBackWhenNothingNearTheStartFits) {
  SearchFixture search;
  const Fixture& f = search.f;
  const double scale = MeanNearestCentreDistance(f.basis.centres(), f.data.x);
  const double small = scale / 64.0;
  const HyperparameterChoice widest_first = SearchHyperparameters(
      search.rows_for_width, small, std::nullopt, std::nullopt,
      HyperparameterSearchOptions(), "test");
  HyperparameterSearchOptions middle_out;
  middle_out.start_width_factor = 2.0;
  const HyperparameterChoice choice =
      SearchHyperparameters(search.rows_for_width, small, std::nullopt,
                            std::nullopt, middle_out, "test");
  EXPECT_GT(choice.width, 16.0 * small);
  EXPECT_LT(choice.validation_error, 0.5);
  EXPECT_EQ(choice.width, widest_first.width);
  EXPECT_EQ(choice.ridge, widest_first.ridge);
  // The start was tried first, and no width twice.
  EXPECT_DOUBLE_EQ(choice.candidates[0].width, 2.0 * small);
  std::vector<double> tried;
  for (const HyperparameterCandidate& c : choice.candidates) {
    tried.push_back(c.width);
  }
  tried.erase(std::unique(tried.begin(), tried.end()), tried.end());
  std::sort(tried.begin(), tried.end());
  EXPECT_EQ(std::adjacent_find(tried.begin(), tried.end()), tried.end());
}

// Every width above 4× the length scale gives the same (too wide) basis:
// a plateau of equal held-out errors at the wide end of the grid. Counting
// those widths against the patience stops the search there; with a plateau
// margin it goes on to the narrower, better widths.
TEST(HyperparameterSearchTest, PlateauOfWideWidthsDoesNotStopTheSearch) {
  SearchFixture search;
  const Fixture& f = search.f;
  const double scale = MeanNearestCentreDistance(f.basis.centres(), f.data.x);
  const RowsForWidth plateau_rows = [&](double width) {
    return search.rows_for_width(width > 4.5 * scale ? 64.0 * scale : width);
  };
  HyperparameterSearchOptions strict;
  strict.wider_widths = 0;
  HyperparameterSearchOptions plateau = strict;
  plateau.width_plateau = 0.05;
  const HyperparameterChoice stopped = SearchHyperparameters(
      plateau_rows, scale, std::nullopt, std::nullopt, strict, "test");
  const HyperparameterChoice went_on = SearchHyperparameters(
      plateau_rows, scale, std::nullopt, std::nullopt, plateau, "test");
  std::printf(
      "[ search ] plateau: %zu candidates, error %.3e at width %.3g; "
      "strict: %zu, %.3e at %.3g\n",
      went_on.candidates.size(), went_on.validation_error, went_on.width,
      stopped.candidates.size(), stopped.validation_error, stopped.width);
  // Strict: the widest and the two widths tied with it.
  EXPECT_EQ(stopped.candidates.size(), 3 * strict.ridge_factors.size());
  EXPECT_GT(went_on.candidates.size(), stopped.candidates.size());
  EXPECT_LT(went_on.width, 4.5 * scale);
  EXPECT_LT(went_on.validation_error, 0.5 * stopped.validation_error);
}

TEST(HyperparameterSearchTest, StopsWhenWiderWidthsNoLongerImprove) {
  SearchFixture search;
  const RowsForWidth& rows_for_width = search.rows_for_width;
  const double scale = search.LengthScale();
  const HyperparameterChoice all = search.EveryWidth(scale);
  HyperparameterSearchOptions early;
  early.width_patience = 2;
  const HyperparameterChoice stopped = SearchHyperparameters(
      rows_for_width, scale, std::nullopt, std::nullopt, early, "test");
  // This fixture's error is unimodal in the width: the same choice from
  // fewer candidates.
  EXPECT_EQ(stopped.width, all.width);
  EXPECT_EQ(stopped.ridge, all.ridge);
  const size_t per_width = early.ridge_factors.size();
  ASSERT_LT(stopped.candidates.size(), all.candidates.size());
  ASSERT_EQ(stopped.candidates.size() % per_width, 0u);
  // Widest first; the search ended with two widths that did not improve on
  // the best before them.
  const size_t tried = stopped.candidates.size() / per_width;
  ASSERT_GE(tried, 3u);
  std::vector<double> best(tried, std::numeric_limits<double>::infinity());
  for (size_t i = 0; i < stopped.candidates.size(); ++i) {
    const HyperparameterCandidate& c = stopped.candidates[i];
    if (i % per_width == 0 && i > 0) {
      EXPECT_LT(c.width, stopped.candidates[i - 1].width);
    }
    if (c.ok)
      best[i / per_width] = std::min(best[i / per_width], c.validation_error);
  }
  const double before = *std::min_element(best.begin(), best.end() - 2);
  EXPECT_GE(best[tried - 2], before);
  EXPECT_GE(best[tried - 1], before);
}

}  // namespace
}  // namespace nullspace
