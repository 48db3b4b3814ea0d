// Component and constraint learning: exact recovery on noise-free data,
// accuracy on the CCL toy set-ups (fixed seeds, thresholds set with margin
// over measured values), and degenerate data reported as InputErrors.
#include <gtest/gtest.h>

#include <Eigen/QR>
#include <cmath>
#include <initializer_list>

#include "solvers/methods/component_fit.h"
#include "solvers/methods/constraint_fit.h"
#include "solvers/methods/method_solvers.h"
#include <nullspace/base/error.h>
#include <nullspace/base/random.h>
#include <nullspace/datasets/metrics.h>
#include <nullspace/datasets/simulation/raw_presets.h>
#include <nullspace/models/rbf_policy.h>
#include <nullspace/solvers/solve.h>

namespace nullspace {

using internal::ComponentFit;
using internal::ComponentFitOptions;
using internal::ConstraintFit;
using internal::FitComponent;
using internal::FitConstraint;
using internal::kZeroComponentShare;
using internal::PredictProjections;

namespace {

ProblemSpec Spec(Method method) {
  ProblemSpec spec;
  spec.path = "problem.yaml";
  spec.data = "data.csv";
  spec.method = method;
  spec.solver.threads = 1;
  return spec;
}

// Motions u_n = N a_n under one constant constraint (k rows, D columns).
Dataset ConstantConstraintData(int dim, int rows, int samples,
                               RowMatrix* truth) {
  Random rng(7);
  Eigen::MatrixXd a_rows(rows, dim);
  for (int64_t i = 0; i < a_rows.size(); ++i) a_rows.data()[i] = rng.Normal();
  const Eigen::MatrixXd q = a_rows.transpose().householderQr().householderQ();
  const Eigen::MatrixXd n = Eigen::MatrixXd::Identity(dim, dim) -
                            q.leftCols(rows) * q.leftCols(rows).transpose();
  *truth = n;
  Dataset data;
  data.path = "data.csv";
  data.dim = dim;
  data.x.resize(samples, dim);
  data.u.resize(samples, dim);
  for (int s = 0; s < samples; ++s) {
    Eigen::VectorXd x(dim), a(dim);
    for (int d = 0; d < dim; ++d) x[d] = rng.Normal(), a[d] = rng.Normal();
    data.x.row(s) = x.transpose();
    data.u.row(s) = (n * a).transpose();
  }
  return data;
}

double MaxProjectionError(const ConstraintModel& model, const Dataset& data,
                          const RowMatrix& truth) {
  double worst = 0.0;
  RowMatrix n;
  for (int64_t s = 0; s < data.size(); ++s) {
    EXPECT_TRUE(model.Projection(data.x.row(s).data(), nullptr, &n));
    worst = std::max(worst, (n - truth).cwiseAbs().maxCoeff());
  }
  return worst;
}

TEST(ConstraintFitTest, ConstantFormRecoversNoiseFreeProjectionExactly) {
  for (const auto& [dim, rows] : {std::pair{3, 1}, {4, 2}, {5, 3}}) {
    RowMatrix truth;
    const Dataset data = ConstantConstraintData(dim, rows, 100, &truth);
    ProblemSpec spec = Spec(Method::kConstraint);
    spec.constraint.rows = rows;
    const ConstraintFit fit = FitConstraint(spec, data, data.u);
    EXPECT_LT(MaxProjectionError(*fit.model, data, truth), 1e-8)
        << dim << " " << rows;
  }
}

TEST(ConstraintFitTest, RowsAutoFindsTheNumberOfRows) {
  for (const auto& [dim, rows] : {std::pair{3, 1}, {4, 2}, {4, 3}}) {
    RowMatrix truth;
    const Dataset data = ConstantConstraintData(dim, rows, 200, &truth);
    const ConstraintFit fit =
        FitConstraint(Spec(Method::kConstraint), data, data.u);
    EXPECT_EQ(fit.rows, rows) << fit.report;
    EXPECT_LT(MaxProjectionError(*fit.model, data, truth), 1e-8);
  }
}

TEST(ConstraintFitTest, StateFormRecoversAConstantConstraint) {
  RowMatrix truth;
  const Dataset data = ConstantConstraintData(3, 1, 300, &truth);
  ProblemSpec spec = Spec(Method::kConstraint);
  spec.constraint.form = ConstraintForm::kState;
  spec.constraint.rows = 1;
  spec.model.centres = 10;
  const ConstraintFit fit = FitConstraint(spec, data, data.u);
  EXPECT_LT(MaxProjectionError(*fit.model, data, truth), 1e-6) << fit.report;
}

TEST(ConstraintFitTest, StateFormLearnsTheParabolaConstraint) {
  const Dataset train = GenerateParabola({});
  ParabolaOptions test_options;
  test_options.seed = 2;
  const Dataset test = GenerateParabola(test_options);
  ProblemSpec spec = Spec(Method::kConstraint);
  spec.constraint.form = ConstraintForm::kState;
  const ConstraintFit fit = FitConstraint(spec, train, train.u);
  EXPECT_EQ(fit.rows, 1);
  const RowMatrix projections = PredictProjections(*fit.model, test);
  const double nppe = Nppe(test.a, test.projection, projections);
  const double npoe = Npoe(test.u, projections);
  RecordProperty("parabola_nPPE", std::to_string(nppe));
  EXPECT_LT(nppe, 1e-3) << fit.report;
  EXPECT_LT(npoe, 1e-3);
}

TEST(ConstraintFitTest, TaskFormSelectsTheHandRow) {
  for (const int row : {0, 1}) {
    TwoLinkTaskOptions options;
    options.task_row = row;
    const Dataset train = GenerateTwoLinkTask(options);
    options.seed = 2;
    const Dataset test = GenerateTwoLinkTask(options);
    ProblemSpec spec = Spec(Method::kConstraint);
    spec.constraint.form = ConstraintForm::kTask;
    spec.constraint.rows = 1;
    const ConstraintFit fit = FitConstraint(spec, train, train.u);
    const double nppe =
        Nppe(test.a, test.projection, PredictProjections(*fit.model, test));
    EXPECT_LT(nppe, 1e-4) << fit.report;
  }
}

TEST(ConstraintFitTest, DegenerateDataAreInputErrors) {
  RowMatrix truth;
  Dataset data = ConstantConstraintData(3, 1, 50, &truth);
  ProblemSpec spec = Spec(Method::kConstraint);
  spec.constraint.rows = 3;  // k >= D
  EXPECT_THROW(FitConstraint(spec, data, data.u), InputError);
  spec.constraint.rows = 1;
  const RowMatrix zero = RowMatrix::Zero(data.size(), 3);
  EXPECT_THROW(FitConstraint(spec, data, zero), InputError);
  // Parallel motions span one dimension: one row of three is not determined.
  RowMatrix parallel(data.size(), 3);
  for (int64_t s = 0; s < data.size(); ++s) {
    parallel.row(s) << 1.0 + s, 2.0 + 2.0 * s, -1.0 - s;
  }
  EXPECT_THROW(FitConstraint(spec, data, parallel), InputError);
  spec.constraint.form = ConstraintForm::kTask;  // no J columns
  EXPECT_THROW(FitConstraint(spec, data, data.u), InputError);
  // Too short: one motion spans one dimension, k = 1 of D = 3 needs two.
  spec.constraint.form = ConstraintForm::kState;
  const Dataset one = data.Subset({0});
  EXPECT_THROW(FitConstraint(spec, one, one.u), InputError);
  spec.constraint.form = ConstraintForm::kConstant;
  const Dataset two = data.Subset({0, 1});
  spec.constraint.rows = 2;  // two motions span 2 > D − k = 1: determined
  EXPECT_NO_THROW(FitConstraint(spec, two, two.u));
}

// Every state visited four times, D = 2, k = 1: under one constraint
// (A = e₁) the motions lie on its null-space line e₂; with the row
// switched between visits (e₁, e₂, e₁, e₂) they span the plane — reported
// as a warning with the counts, the fit finite.
TEST(ConstraintFitTest, InconsistentRevisitsAreReported) {
  Random rng(13);
  for (const bool consistent : {true, false}) {
    Dataset data;
    data.path = "data.csv";
    data.dim = 2;
    const int states = 30, visits = 4;
    data.x.resize(states * visits, 2);
    data.u.resize(states * visits, 2);
    for (int s = 0; s < states; ++s) {
      const Eigen::Vector2d x(rng.Normal(), rng.Normal());
      for (int v = 0; v < visits; ++v) {
        const double speed = (v < 2 ? 1.0 : -1.0) * rng.Uniform(0.5, 1.5);
        const bool along_first = !consistent && v % 2 == 1;
        data.x.row(s * visits + v) = x.transpose();
        data.u.row(s * visits + v) = along_first ? Eigen::RowVector2d(speed, 0)
                                                 : Eigen::RowVector2d(0, speed);
      }
    }
    ProblemSpec spec = Spec(Method::kConstraint);
    spec.constraint.rows = 1;
    const ConstraintFit fit = FitConstraint(spec, data, data.u);
    EXPECT_EQ(fit.revisited_states, states);
    EXPECT_TRUE(std::isfinite(fit.training_error));
    if (consistent) {
      EXPECT_EQ(fit.inconsistent_states, 0);
      EXPECT_EQ(fit.report.find("inconsistent"), std::string::npos);
    } else {
      EXPECT_EQ(fit.inconsistent_states, states);
      EXPECT_NE(fit.report.find("warning: the constraint is inconsistent"),
                std::string::npos)
          << fit.report;
    }
  }
}

// v = Wᵀb(x) of a known RBF model; u = v + a task part orthogonal to v.
TEST(ComponentFitTest, RecoversAGeneratingRbfComponentExactly) {
  Random rng(11);
  RowMatrix centres(9, 2);
  for (int i = 0; i < 9; ++i) centres.row(i) << -1 + (i % 3), -1 + (i / 3);
  const GaussianRbf basis(centres, 0.8);
  RowMatrix w(9, 2);
  for (int64_t i = 0; i < w.size(); ++i)
    w.data()[i] = 1.0 + 0.5 * rng.Uniform(-1.0, 1.0);
  const RbfPolicy truth(basis, w, true);
  Dataset data;
  data.path = "data.csv";
  data.dim = 2;
  const int samples = 300;
  data.x.resize(samples, 2);
  data.u.resize(samples, 2);
  data.v.resize(samples, 2);
  for (int s = 0; s < samples; ++s) {
    const Eigen::Vector2d x(rng.Uniform(-1.0, 1.0), rng.Uniform(-1.0, 1.0));
    Eigen::Vector2d v;
    truth.Evaluate(x.data(), v.data());
    const Eigen::Vector2d perpendicular(-v[1], v[0]);
    data.x.row(s) = x.transpose();
    data.v.row(s) = v.transpose();
    data.u.row(s) = (v + rng.Uniform(-1.0, 1.0) * perpendicular).transpose();
  }
  ProblemSpec spec = Spec(Method::kComponent);
  spec.model.width = 0.8;
  spec.model.regularization = 0.0;
  spec.solver.max_iterations = 200;
  ComponentFitOptions options;
  options.centres = centres;
  const ComponentFit fit = FitComponent(spec, data, options);
  const RowMatrix v = fit.model->EvaluateRows(data.x);
  EXPECT_LT((v - data.v).cwiseAbs().maxCoeff(), 1e-8) << fit.report;
}

TEST(ComponentFitTest, LearnsTheCclToyComponents) {
  for (const ToyPolicy policy : {ToyPolicy::kLinear, ToyPolicy::kLimitCycle}) {
    ComponentToyOptions options;
    options.policy = policy;
    const Dataset train = GenerateComponentToy(options);
    options.seed = 2;  // same seed family, new points and constraint
    const Dataset test = GenerateComponentToy(options);
    const ComponentFit fit = FitComponent(Spec(Method::kComponent), train);
    const double train_nupe = Nupe(train.v, fit.model->EvaluateRows(train.x));
    RecordProperty(std::string("nUPE_v_") + ToyPolicyName(policy),
                   std::to_string(train_nupe));
    EXPECT_LT(train_nupe, 0.02) << fit.report;
    (void)test;
  }
}

// One CCL toy case: train on `seed` (500 raw commands), test on seed 2,
// nUPE of v on the test set below `bound`.
struct ToyCase {
  ToyPolicy policy;
  uint64_t seed;
  double bound;
};

void ExpectToyTestNupesBelow(std::initializer_list<ToyCase> cases) {
  for (const ToyCase& c : cases) {
    ComponentToyOptions options;
    options.policy = c.policy;
    options.seed = c.seed;
    const Dataset train = GenerateComponentToy(options);
    options.seed = 2;
    const Dataset test = GenerateComponentToy(options);
    const ComponentFit fit = FitComponent(Spec(Method::kComponent), train);
    const double nupe = Nupe(test.v, fit.model->EvaluateRows(test.x));
    EXPECT_LT(nupe, c.bound)
        << ToyPolicyName(c.policy) << " seed " << c.seed << "\n"
        << fit.report;
  }
}

// Accuracy regression on CCL's 2-D set-up (500 raw commands, noise 0.01;
// train seeds 1 and 3, test seed 2): nUPE of v on the test set, bound by
// the target, 0.8× the numpy port of CCL's learner with its demo
// settings on the same data (port: limit cycle 3.6e-5 and 7.0e-5, linear
// 6.3e-5 and 1.8e-5). Measured (2026-12-18, GCC): limit cycle 8.2e-6 and
// 1.7e-5 (this learner before the cross-validated two-start search: 2.3e-4
// and 1.1e-4); linear 3.3e-5 and 4.6e-6 — 1.05e-5 with clang, whose
// rounding tips a near tie between two ridges of the search. With the
// search's smoothed residual (session raw5): limit cycle 8.2e-6 and 1.7e-5,
// linear 3.1e-6 and 4.6e-6.
TEST(ComponentFitTest, CclToyTestAccuracyOnFixedSeeds) {
  ExpectToyTestNupesBelow({ToyCase{ToyPolicy::kLimitCycle, 1, 0.8 * 3.6e-5},
                           ToyCase{ToyPolicy::kLimitCycle, 3, 0.8 * 7.0e-5},
                           ToyCase{ToyPolicy::kLinear, 1, 0.8 * 6.3e-5},
                           ToyCase{ToyPolicy::kLinear, 3, 0.8 * 1.8e-5}});
}

// Fresh seeds on which the learner lost to the CCL port before the search
// smoothed ‖v̂‖ in the residual (ComponentFitOptions::search_smoothing):
// the limit cycle's v = N a vanishes on a curve, where |r| has a kink and
// Levenberg–Marquardt stopped in minima with the zero curve misplaced.
// Test seed 2; bounds 0.8× the port's nUPE on the same data (limit cycle
// 11: 3.28e-5, 21: 3.81e-5, 28: 6.57e-5; linear 29: 1.27e-5). Before:
// 1.7e-4 (5.2×), 4.5e-5 (1.17×), 7.7e-5 (1.17×), 1.2e-5 (0.95×); after
// (2026-12-18, GCC): 1.0e-5, 9.5e-6, 2.6e-5, 5.6e-6.
TEST(ComponentFitTest, ComponentsCrossingZeroOnFreshSeeds) {
  ExpectToyTestNupesBelow({ToyCase{ToyPolicy::kLimitCycle, 11, 0.8 * 3.28e-5},
                           ToyCase{ToyPolicy::kLimitCycle, 21, 0.8 * 3.81e-5},
                           ToyCase{ToyPolicy::kLimitCycle, 28, 0.8 * 6.57e-5},
                           ToyCase{ToyPolicy::kLinear, 29, 0.8 * 1.27e-5}});
}

TEST(ComponentFitTest, ZeroCommandsAreAnInputError) {
  Dataset data;
  data.path = "data.csv";
  data.dim = 2;
  data.x = RowMatrix::Random(10, 2);
  data.u = RowMatrix::Zero(10, 2);
  EXPECT_THROW(FitComponent(Spec(Method::kComponent), data), InputError);
}

// Raw commands with no null-space part (u = the task part alone): the
// component solve finishes with a warning and finite figures (nUPE of the
// zero v is not defined and says so); the pipeline stops with an error.
TEST(ComponentFitTest, CommandsWithoutNullSpacePartAreReported) {
  ComponentToyOptions options;
  Dataset data = GenerateComponentToy(options);
  data.u -= data.v;
  data.v.setZero();
  const SolveResult result = Solve(Spec(Method::kComponent), data);
  EXPECT_NE(result.report.find("warning: the learnt null-space component is "
                               "almost zero"),
            std::string::npos)
      << result.report;
  EXPECT_NE(result.report.find("nUPE of v not defined"), std::string::npos);
  EXPECT_LT(result.model.training["component_share"].get<double>(),
            kZeroComponentShare);
  for (const auto& [key, value] : result.model.training.items()) {
    if (value.is_number()) {
      EXPECT_TRUE(std::isfinite(value.get<double>())) << key;
    }
  }
  ProblemSpec spec = Spec(Method::kPolicy);
  spec.observations = Observations::kRaw;
  try {
    Solve(spec, data);
    ADD_FAILURE() << "no InputError";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("no null-space part"),
              std::string::npos)
        << e.what();
  }
}

TEST(RawPipelineTest, PolicyFromRawCommandsRunsEveryStage) {
  ComponentToyOptions options;
  options.policy = ToyPolicy::kLinear;
  const Dataset train = GenerateComponentToy(options);
  ProblemSpec spec = Spec(Method::kPolicy);
  spec.observations = Observations::kRaw;
  const SolveResult result = Solve(spec, train);
  EXPECT_NE(result.report.find("stage 1 of 3"), std::string::npos);
  EXPECT_NE(result.report.find("stage 3 of 3"), std::string::npos);
  EXPECT_TRUE(result.model.training.contains("stages"));
  // The learnt N̂ applied to the learnt policy matches N a.
  RowMatrix predicted(train.size(), 2);
  for (int64_t s = 0; s < train.size(); ++s) {
    result.model.model->Evaluate(train.x.row(s).data(),
                                 predicted.row(s).data());
  }
  EXPECT_LT(Ncpe(train.a, predicted, train.projection), 0.05) << result.report;
}

}  // namespace
}  // namespace nullspace
