// The held-out part scored row by row (solvers/selection/held_out_rows.h)
// against the part's normal equations, and the search that uses it
// (HyperparameterSearchOptions::score_held_out_rows) against the search
// that accumulates every fold.
#include "solvers/selection/held_out_rows.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <map>
#include <memory>

#include "solvers/linalg/linear_least_squares.h"
#include "solvers/selection/hyperparameter_search.h"
#include <nullspace/base/random.h>

namespace nullspace {

using internal::AccumulatePartNormalEquations;
using internal::HeldOutSquaredResiduals;
using internal::HeldOutSums;
using internal::HyperparameterCandidate;
using internal::HyperparameterChoice;
using internal::HyperparameterSearchOptions;
using internal::LinearRows;
using internal::NormalEquations;
using internal::RowsForWidth;
using internal::SearchHyperparameters;
using internal::SquaredResidual;
using internal::SumHeldOut;

namespace {

// y = sin(3x₁) + x₂² sampled at random 2-D points, one or two rows per
// sample (the second of weight ½), with Gaussian features of width σ at a
// grid of centres, an equation count unlike the rows and a residual offset
// (both must be passed through), and some samples without rows; with
// Gaussian noise of std `noise` on y.
class GaussianRows : public LinearRows {
 public:
  GaussianRows(int64_t samples, int grid, double width, unsigned seed,
               double noise = 0.0)
      : width_(width) {
    Random rng(seed);
    for (int64_t n = 0; n < samples; ++n) {
      const double a = rng.Uniform(-1.0, 1.0), b = rng.Uniform(-1.0, 1.0);
      x_.push_back({a, b});
      noise_.push_back(noise > 0.0 ? noise * rng.Normal() : 0.0);
      counts_.push_back(n % 11 == 0 ? 0 : 1 + static_cast<int>(n % 2));
    }
    for (int i = 0; i < grid; ++i) {
      for (int j = 0; j < grid; ++j) {
        centres_.push_back(
            {-1.0 + 2.0 * i / (grid - 1), -1.0 + 2.0 * j / (grid - 1)});
      }
    }
  }
  int num_parameters() const override {
    return static_cast<int>(centres_.size());
  }
  int64_t num_samples() const override {
    return static_cast<int64_t>(x_.size());
  }
  int max_rows() const override { return 2; }
  int NumRows(int64_t n) const override { return counts_[n]; }
  int EquationCount(int64_t n) const override { return counts_[n] + 1; }
  double ResidualOffset(int64_t n) const override { return 1e-3 * (n % 3); }
  void Rows(int64_t n, double* jacobian, double* target) const override {
    const auto& x = x_[n];
    const int p = num_parameters();
    const double value = std::sin(3.0 * x[0]) + x[1] * x[1] + noise_[n];
    for (int j = 0; j < counts_[n]; ++j) {
      const double scale = j == 0 ? 1.0 : 0.5;
      for (int k = 0; k < p; ++k) {
        const double dx = x[0] - centres_[k][0], dy = x[1] - centres_[k][1];
        jacobian[j * p + k] =
            scale * std::exp(-0.5 * (dx * dx + dy * dy) / (width_ * width_));
      }
      target[j] = scale * value;
    }
  }

 private:
  double width_;
  std::vector<std::array<double, 2>> x_, centres_;
  std::vector<double> noise_;
  std::vector<int> counts_;
};

TEST(HeldOutRows, EqualThePartsNormalEquationsForEveryThreadCount) {
  const GaussianRows rows(1500, 5, 0.6, 3);
  std::vector<int> part(1500, -1);
  std::vector<int64_t> held;
  for (int64_t n = 0; n < 1500; ++n) {
    if (n % 4 == 1) {
      part[n] = 0;
      held.push_back(n);
    }
  }
  const NormalEquations sums =
      AccumulatePartNormalEquations(rows, part, 1, 1)[0];
  Random rng(9);
  std::vector<VectorXd> w(3, VectorXd(rows.num_parameters()));
  for (VectorXd& v : w) {
    for (int k = 0; k < v.size(); ++k) v(k) = rng.Normal();
  }
  const std::vector<const VectorXd*> weights = {&w[0], nullptr, &w[1], &w[2]};
  for (int threads : {1, 2, 3}) {
    const HeldOutSums got = SumHeldOut(rows, held, threads);
    EXPECT_EQ(got.samples, sums.samples);
    EXPECT_EQ(got.rows, sums.rows);
    EXPECT_NEAR(got.yy, sums.yy, 1e-12 * sums.yy);
    EXPECT_NEAR(got.trace, sums.lhs.trace(), 1e-12 * sums.lhs.trace());
    const std::vector<double> squared =
        HeldOutSquaredResiduals(rows, held, weights, threads);
    ASSERT_EQ(squared.size(), 4u);
    EXPECT_EQ(squared[1], 0.0);
    for (int i : {0, 2, 3}) {
      const double expected =
          SquaredResidual(sums, *weights[static_cast<size_t>(i)]);
      EXPECT_NEAR(squared[static_cast<size_t>(i)], expected, 1e-9 * expected);
    }
  }
}

TEST(HeldOutRows, SearchChoosesAsTheSearchOverEveryFoldsSums) {
  // 36 parameters above all_folds_max_parameters = 20: the first fold
  // only is held out, by either path. The training sums differ in
  // rounding only (the folds' sum against all folds minus the first), so
  // on a grid where every system is well conditioned both paths' errors
  // agree to 1e-8 for every candidate and the choice is the same. (At
  // ridges near rounding the solutions themselves differ.)
  HyperparameterSearchOptions options;
  options.width_factors = {0.5, 0.75, 1.0, 1.5};
  options.ridge_factors = {1e-2, 1e-3, 1e-4, 1e-5};
  options.all_folds_max_parameters = 20;
  options.max_samples = 800;  // a subsample too
  options.width_patience = 0;
  options.threads = 2;
  const RowsForWidth rows_for_width =
      [](double width) -> std::unique_ptr<LinearRows> {
    return std::make_unique<GaussianRows>(1200, 6, width, 4);
  };
  const HyperparameterChoice sums = SearchHyperparameters(
      rows_for_width, 0.4, std::nullopt, std::nullopt, options, "test");
  options.score_held_out_rows = true;
  const HyperparameterChoice rows = SearchHyperparameters(
      rows_for_width, 0.4, std::nullopt, std::nullopt, options, "test");
  EXPECT_EQ(rows.width, sums.width);
  EXPECT_NEAR(rows.ridge, sums.ridge, 1e-12 * sums.ridge);
  EXPECT_EQ(rows.folds, 1);
  EXPECT_EQ(rows.train_samples, sums.train_samples);
  EXPECT_EQ(rows.validation_samples, sums.validation_samples);
  ASSERT_EQ(rows.candidates.size(), sums.candidates.size());
  for (size_t i = 0; i < rows.candidates.size(); ++i) {
    const HyperparameterCandidate& a = rows.candidates[i];
    const HyperparameterCandidate& b = sums.candidates[i];
    EXPECT_EQ(a.width, b.width);
    EXPECT_NEAR(a.ridge, b.ridge, 1e-12 * b.ridge);
    ASSERT_EQ(a.ok, b.ok);
    EXPECT_TRUE(a.ok);
    EXPECT_NEAR(a.validation_error, b.validation_error,
                1e-8 * b.validation_error);
  }
  EXPECT_GE(rows.candidates.size(), 16u);
  EXPECT_LT(rows.validation_error, 1e-2);
}

// The local ridge search solves, after the first width, only the ridges
// around the last best: every candidate it scores has the error the full
// grid gives it, the best of each width is among them, and the choice is
// the same, from fewer solves.
TEST(HeldOutRows, LocalRidgeSearchChoosesAsEveryRidge) {
  HyperparameterSearchOptions options;
  options.width_factors = {0.5, 0.75, 1.0, 1.5, 2.0};
  options.ridge_factors = {1e-1, 1e-2, 1e-3, 1e-4, 1e-5, 1e-6, 1e-7};
  options.all_folds_max_parameters = 20;
  options.width_patience = 0;
  options.wider_widths = 0;
  options.score_held_out_rows = true;
  options.threads = 2;
  for (const double noise : {0.0, 0.3}) {
    SCOPED_TRACE(noise);
    const RowsForWidth rows_for_width =
        [noise](double width) -> std::unique_ptr<LinearRows> {
      return std::make_unique<GaussianRows>(1200, 6, width, 4, noise);
    };
    const HyperparameterChoice every = SearchHyperparameters(
        rows_for_width, 0.4, std::nullopt, std::nullopt, options, "test");
    HyperparameterSearchOptions local = options;
    local.local_ridge_search = true;
    const HyperparameterChoice around = SearchHyperparameters(
        rows_for_width, 0.4, std::nullopt, std::nullopt, local, "test");
    EXPECT_EQ(around.width, every.width);
    EXPECT_EQ(around.ridge, every.ridge);
    // (A solve alone may use both cores in BLAS: the same errors to
    // rounding.)
    EXPECT_NEAR(around.validation_error, every.validation_error,
                1e-9 * every.validation_error);
    const size_t per_width = options.ridge_factors.size();
    EXPECT_EQ(every.candidates.size(), 5 * per_width);
    // The first width every ridge, the others 2 to 5.
    EXPECT_LE(around.candidates.size(), per_width + 4 * 5);
    EXPECT_GE(around.candidates.size(), per_width + 4 * 2);
    std::map<double, double> width_best;
    for (const HyperparameterCandidate& c : every.candidates) {
      auto [it, added] = width_best.emplace(c.width, c.validation_error);
      if (!added) it->second = std::min(it->second, c.validation_error);
    }
    for (const HyperparameterCandidate& c : around.candidates) {
      const auto same =
          std::find_if(every.candidates.begin(), every.candidates.end(),
                       [&](const HyperparameterCandidate& e) {
                         return e.width == c.width && e.ridge == c.ridge;
                       });
      ASSERT_NE(same, every.candidates.end());
      EXPECT_NEAR(c.validation_error, same->validation_error,
                  1e-9 * same->validation_error);
    }
    for (const auto& entry : width_best) {
      // (Not a structured binding: C++17 lambdas cannot capture one.)
      const double width = entry.first, best = entry.second;
      EXPECT_TRUE(std::any_of(
          around.candidates.begin(), around.candidates.end(),
          [&](const HyperparameterCandidate& c) {
            return c.width == width &&
                   std::abs(c.validation_error - best) <= 1e-9 * best;
          }))
          << "width " << width;
    }
  }
}

}  // namespace
}  // namespace nullspace
