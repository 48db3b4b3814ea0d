// method: potential and method: integrate on synthetic data with known
// answers: exact recovery of a generating RBF potential, accuracy on smooth
// potentials, robust losses, degenerate data.
#include "solvers/methods/potential_solver.h"

#include <gtest/gtest.h>

#include "problems/rows/trajectory_potential.h"
#include "solvers/methods/integrate_solver.h"
#include "tests/potential/synthetic_data.h"
#include "tests/solve_test_util.h"
#include <nullspace/base/error.h>
#include <nullspace/base/random.h>
#include <nullspace/datasets/metrics.h>
#include <nullspace/models/rbf_potential.h>

namespace nullspace {

using test::MinimalSpec;
using test::TestNupe;

using internal::FitIntegrate;
using internal::FitPotential;
using internal::IntegrateAlongTrajectories;
using internal::RbfFitOptions;
using internal::SplitTrajectories;
using internal::TrajectoryRange;

namespace {

using test::MakeSyntheticData;
using test::MakeTrajectoryData;
using test::SyntheticOptions;
using test::TrajectoryOptions;

RbfPotential GeneratingPotential(int centres, int dim, double width,
                                 unsigned seed) {
  Random rng(seed);
  RowMatrix c(centres, dim);
  VectorXd w(centres);
  for (int k = 0; k < centres; ++k) {
    for (int d = 0; d < dim; ++d) c(k, d) = rng.Uniform(-1.0, 1.0);
    w(k) = rng.Uniform(-1.0, 1.0);
  }
  return RbfPotential(GaussianRbf(c, width), w);
}

// Noise-free data from an RBF potential, the generating centres and width
// given, no regularisation: the weights are recovered.
TEST(PotentialSolverTest, RecoversGeneratingWeightsExactly) {
  const RbfPotential truth = GeneratingPotential(12, 3, 0.7, 21);
  SyntheticOptions options;
  options.samples = 400;
  const Dataset data =
      MakeSyntheticData(test::RbfPotentialFunction(truth), options);
  for (ProjectionMode projection :
       {ProjectionMode::kKnown, ProjectionMode::kUnknown}) {
    ProblemSpec spec = MinimalSpec(Method::kPotential, projection);
    spec.model.width = 0.7;
    spec.model.regularization = 0.0;
    RbfFitOptions fit;
    fit.centres.centres = truth.basis().centres();
    const SolveResult result = FitPotential(spec, data, projection, fit);
    EXPECT_TRUE(result.converged) << result.report;
    const auto& model = dynamic_cast<const RbfPotential&>(*result.model.model);
    EXPECT_LT((model.weights() - truth.weights()).cwiseAbs().maxCoeff(), 1e-8)
        << ToString(projection) << "\n"
        << result.report;
    EXPECT_EQ(result.model.hyperparameters["width_auto"], false);
    EXPECT_EQ(result.model.hyperparameters["centres"], 12);
  }
}

TEST(PotentialSolverTest, UnknownProjectionLeavesOutZeroActions) {
  SyntheticOptions options;
  options.samples = 200;
  Dataset data = MakeSyntheticData(test::QuadraticPotential, options);
  for (int n = 0; n < 7; ++n) data.u.row(n * 10).setZero();
  ProblemSpec spec = MinimalSpec(Method::kPotential, ProjectionMode::kUnknown);
  const SolveResult result =
      FitPotential(spec, data, ProjectionMode::kUnknown, RbfFitOptions());
  EXPECT_EQ(result.model.training["samples_left_out"], 7);
  EXPECT_NE(result.report.find("left out: 7"), std::string::npos)
      << result.report;
  data.u.setZero();
  EXPECT_THROW(
      FitPotential(spec, data, ProjectionMode::kUnknown, RbfFitOptions()),
      InputError);
}

// Degenerate input is an InputError, never a crash.
TEST(PotentialSolverTest, DegenerateInputIsAnInputError) {
  SyntheticOptions options;
  options.samples = 50;
  const Dataset data = MakeSyntheticData(test::QuadraticPotential, options);
  ProblemSpec spec = MinimalSpec(Method::kPotential, ProjectionMode::kKnown);
  spec.model.width = 1e-200;  // 1/σ² overflows
  EXPECT_THROW(
      FitPotential(spec, data, ProjectionMode::kKnown, RbfFitOptions()),
      InputError);
  Dataset huge = data;
  huge.x *= 1e300;
  spec.model.width.reset();
  EXPECT_THROW(
      FitPotential(spec, huge, ProjectionMode::kKnown, RbfFitOptions()),
      InputError);
  // Tiny data sets give a model or an InputError, nothing else.
  for (const std::vector<int64_t>& rows :
       {std::vector<int64_t>{0}, {0, 1}, {0, 1, 2}, {3, 3, 3, 3}}) {
    for (ProjectionMode mode :
         {ProjectionMode::kKnown, ProjectionMode::kUnknown}) {
      try {
        const SolveResult r =
            FitPotential(spec, data.Subset(rows), mode, RbfFitOptions());
        EXPECT_TRUE(r.model.model != nullptr);
      } catch (const InputError&) {
      }
    }
  }
  // No regularisation with more weights than the data determine.
  ProblemSpec unregularised = spec;
  unregularised.model.width = 0.5;
  unregularised.model.regularization = 0.0;
  RbfFitOptions forty;
  forty.centres.centres = RowMatrix::Random(40, 3);
  EXPECT_THROW(FitPotential(unregularised, data.Subset({0, 1, 2}),
                            ProjectionMode::kKnown, forty),
               InputError);
}

// An iteration limit hit is reported, not hidden.
TEST(PotentialSolverTest, NonConvergenceIsReported) {
  SyntheticOptions options;
  options.samples = 100;
  const Dataset data = MakeSyntheticData(test::QuadraticPotential, options);
  ProblemSpec spec = MinimalSpec(Method::kPotential, ProjectionMode::kKnown);
  spec.model.centres = 10;
  spec.solver.max_iterations = 0;
  RbfFitOptions from_zero;
  from_zero.ceres_from_zero = true;
  const SolveResult result =
      FitPotential(spec, data, ProjectionMode::kKnown, from_zero);
  EXPECT_FALSE(result.converged);
  EXPECT_NE(result.report.find("WARNING"), std::string::npos) << result.report;
  EXPECT_EQ(result.model.training["converged"], false);
  spec.solver.max_iterations = 100;
  EXPECT_TRUE(
      FitPotential(spec, data, ProjectionMode::kKnown, from_zero).converged);
}

// A loss scale far below the residuals: Huber's linear branch scales the
// data term by the loss scale. Never a silent near-zero model: either a fit
// close to the truth, or a reported non-convergence with a usable model.
TEST(PotentialSolverTest, TinyLossScaleIsNotASilentZeroModel) {
  SyntheticOptions options;
  options.samples = 200;
  const Dataset train = MakeSyntheticData(test::QuadraticPotential, options);
  options.seed = 5;
  const Dataset test = MakeSyntheticData(test::QuadraticPotential, options);
  for (double scale : {1e-300, 1e-14, 1e-6}) {
    for (LossKind loss : {LossKind::kHuber, LossKind::kCauchy}) {
      ProblemSpec spec =
          MinimalSpec(Method::kPotential, ProjectionMode::kKnown);
      spec.solver.loss = loss;
      spec.solver.loss_scale = scale;
      const SolveResult result =
          FitPotential(spec, train, ProjectionMode::kKnown, RbfFitOptions());
      const double nupe = TestNupe(result, test);
      EXPECT_LT(nupe, 0.1) << ToString(loss) << " " << scale << "\n"
                           << result.report;
      if (!result.converged) {
        EXPECT_NE(result.report.find("WARNING"), std::string::npos);
      }
    }
  }
}

struct AccuracyCase {
  const char* name;
  test::PotentialFunction potential;
  ProjectionMode projection;
  double threshold;
};

// Default `auto` settings on data the defaults were not tuned on: D = 2 and
// 4, a box of scale 3.
TEST(PotentialSolverTest, AutoSettingsAreAccurateOnSmoothPotentials) {
  const AccuracyCase cases[] = {
      {"quadratic known", test::QuadraticPotential, ProjectionMode::kKnown,
       2e-3},
      {"quadratic unknown", test::QuadraticPotential, ProjectionMode::kUnknown,
       5e-3},
      {"sinusoid known", test::SinusoidalPotential, ProjectionMode::kKnown,
       5e-3},
      {"sinusoid unknown", test::SinusoidalPotential, ProjectionMode::kUnknown,
       2e-2},
  };
  for (int dim : {2, 4}) {
    for (const AccuracyCase& c : cases) {
      SyntheticOptions train_options;
      train_options.samples = dim == 2 ? 400 : 800;
      train_options.dim = dim;
      train_options.seed = 3;
      SyntheticOptions test_options = train_options;
      test_options.samples = 500;
      test_options.seed = 99;
      const Dataset train = MakeSyntheticData(c.potential, train_options);
      const Dataset test = MakeSyntheticData(c.potential, test_options);
      const SolveResult result =
          FitPotential(MinimalSpec(Method::kPotential, c.projection), train,
                       c.projection, RbfFitOptions());
      const double nupe = TestNupe(result, test);
      EXPECT_LT(nupe, c.threshold) << c.name << " D=" << dim << "\n"
                                   << result.report;
      std::printf("[ accuracy ] %s D=%d nUPE %.3e\n", c.name, dim, nupe);
    }
  }
}

// Widths and ridges follow the data's scale: the same data in other units
// (x' = s·x, so u' = u/s and a' = a/s) give the same test error.
TEST(PotentialSolverTest, AutoSettingsAreScaleInvariant) {
  SyntheticOptions options;
  options.samples = 300;
  options.seed = 8;
  const Dataset train = MakeSyntheticData(test::SinusoidalPotential, options);
  options.seed = 9;
  const Dataset test = MakeSyntheticData(test::SinusoidalPotential, options);
  auto scaled = [](Dataset data, double s) {
    data.x *= s;
    data.u /= s;
    data.a /= s;
    return data;
  };
  const ProblemSpec spec =
      MinimalSpec(Method::kPotential, ProjectionMode::kKnown);
  const SolveResult base =
      FitPotential(spec, train, ProjectionMode::kKnown, RbfFitOptions());
  const double reference = TestNupe(base, test);
  const double width = base.model.hyperparameters["width"].get<double>();
  for (double s : {1e-2, 1e2}) {
    const SolveResult result = FitPotential(
        spec, scaled(train, s), ProjectionMode::kKnown, RbfFitOptions());
    const double nupe = TestNupe(result, scaled(test, s));
    EXPECT_LT(nupe, 1.5 * reference + 1e-12) << "scale " << s << "\n"
                                             << result.report;
    EXPECT_GT(nupe, reference / 1.5) << "scale " << s;
    EXPECT_NEAR(result.model.hyperparameters["width"].get<double>() / s, width,
                1e-9 * width);
  }
}

TEST(IntegrateTest, TrapezoidIsExactForQuadraticsUnderConstantConstraints) {
  TrajectoryOptions options;
  options.trajectories = 5;
  const Dataset data = MakeTrajectoryData(test::QuadraticPotential, options);
  const std::vector<TrajectoryRange> trajs = SplitTrajectories(data);
  ASSERT_EQ(trajs.size(), 5u);
  const VectorXd trapezoid =
      IntegrateAlongTrajectories(data, trajs, IntegrationRule::kTrapezoid);
  const VectorXd euler =
      IntegrateAlongTrajectories(data, trajs, IntegrationRule::kEuler);
  double euler_error = 0.0;
  for (const TrajectoryRange& t : trajs) {
    for (int64_t i = t.begin; i < t.end; ++i) {
      const double truth = data.phi(i) - data.phi(t.begin);
      EXPECT_NEAR(trapezoid(i), truth, 1e-12);
      euler_error = std::max(euler_error, std::abs(euler(i) - truth));
    }
  }
  EXPECT_GT(euler_error, 1e-4);  // Euler is only first order
}

TEST(IntegrateTest, TrajectoriesMustBeConsecutive) {
  TrajectoryOptions options;
  options.trajectories = 3;
  options.steps = 4;
  Dataset data = MakeTrajectoryData(test::QuadraticPotential, options);
  data.traj[11] = 0;
  EXPECT_THROW(SplitTrajectories(data), InputError);
  data.traj.clear();
  EXPECT_THROW(SplitTrajectories(data), InputError);
}

TEST(IntegrateTest, FitsQuadraticPotentialFromTrajectories) {
  TrajectoryOptions options;
  options.trajectories = 40;
  options.steps = 30;
  const Dataset train = MakeTrajectoryData(test::QuadraticPotential, options);
  SyntheticOptions test_options;
  test_options.samples = 400;
  test_options.seed = 77;
  test_options.box = 0.8;
  const Dataset test =
      MakeSyntheticData(test::QuadraticPotential, test_options);
  for (IntegrationRule rule :
       {IntegrationRule::kTrapezoid, IntegrationRule::kEuler}) {
    ProblemSpec spec = MinimalSpec(Method::kIntegrate, ProjectionMode::kAuto);
    spec.integration = rule;
    const SolveResult result = FitIntegrate(spec, train, RbfFitOptions());
    EXPECT_TRUE(result.converged) << result.report;
    const double nupe = TestNupe(result, test);
    std::printf("[ accuracy ] integrate %s nUPE %.3e\n", ToString(rule), nupe);
    EXPECT_LT(nupe, rule == IntegrationRule::kTrapezoid ? 2e-2 : 5e-2)
        << result.report;
  }
  // Ceres (offset blocks) and the normal equations (offsets eliminated)
  // solve the same problem.
  ProblemSpec spec = MinimalSpec(Method::kIntegrate, ProjectionMode::kAuto);
  spec.model.centres = 40;
  spec.model.width = 0.5;
  spec.model.regularization = 1e-6;
  RbfFitOptions from_zero;
  from_zero.ceres_from_zero = true;
  const SolveResult result = FitIntegrate(spec, train, from_zero);
  EXPECT_TRUE(result.converged) << result.report;
  EXPECT_LT(result.model.training["normal_equations_difference"].get<double>(),
            1e-8)
      << result.report;
}

}  // namespace
}  // namespace nullspace
