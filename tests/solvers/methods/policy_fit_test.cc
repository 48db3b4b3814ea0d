// The policy fits themselves: exact recovery of a policy in the model class
// from noise-free data (known and unknown projections, both model types),
// the norm weighting of the inconsistency residual, robust losses against
// outliers, and the local linear model's evaluation and file format.
#include "solvers/methods/policy_fit.h"

#include <gtest/gtest.h>

#include <cmath>

#include "solvers/methods/policy_residuals.h"
#include "tests/policy/policy_test_data.h"
#include <nullspace/base/error.h>
#include <nullspace/base/random.h>
#include <nullspace/datasets/metrics.h>
#include <nullspace/datasets/simulation/presets.h>
#include <nullspace/models/local_linear_policy.h>
#include <nullspace/models/model_file.h>

namespace nullspace {

using internal::FitPolicy;
using internal::InconsistencyResiduals;
using internal::InconsistencyWeighting;
using internal::KnownProjectionResiduals;
using internal::PolicyFit;
using internal::PolicyFitOptions;
using internal::PolicyResiduals;

namespace {

using test::RandomProjection;

// An affine policy a = M x + b in D = 4 under random constraints of rank
// 1…3, noise-free.
Dataset AffineData(int n, unsigned seed, MatrixXd* m_out = nullptr) {
  Random rng(seed);
  const int dim = 4;
  MatrixXd m(dim, dim);
  VectorXd b(dim);
  Random fixed(99);
  for (int i = 0; i < dim; ++i) {
    b(i) = fixed.Uniform(-1.0, 1.0);
    for (int j = 0; j < dim; ++j) m(i, j) = fixed.Uniform(-1.0, 1.0);
  }
  if (m_out) *m_out = m;
  Dataset data;
  data.path = "affine.csv";
  data.dim = dim;
  data.x.resize(n, dim);
  data.u.resize(n, dim);
  data.a.resize(n, dim);
  data.projection.resize(n, dim * dim);
  for (int i = 0; i < n; ++i) {
    VectorXd x(dim);
    for (int d = 0; d < dim; ++d) x(d) = rng.Uniform(-1.0, 1.0);
    const VectorXd a = m * x + b;
    const RowMatrix proj =
        RandomProjection(dim, 1 + static_cast<int>(rng.UniformInt(3)), rng);
    data.x.row(i) = x.transpose();
    data.a.row(i) = a.transpose();
    data.u.row(i) = (proj * a).transpose();
    data.projection.row(i) =
        Eigen::Map<const Eigen::RowVectorXd>(proj.data(), dim * dim);
  }
  return data;
}

TEST(PolicyFit, OneLocalLinearModelRecoversAnAffinePolicyExactly) {
  const Dataset train = AffineData(300, 1);
  const Dataset test = AffineData(200, 2);
  PolicyFitOptions options;
  options.type = ModelType::kLocalLinear;
  options.centres = 1;
  options.regularization = 0.0;
  for (bool known : {true, false}) {
    SCOPED_TRACE(known ? "known projection" : "unknown projection");
    const PolicyResiduals r =
        known ? KnownProjectionResiduals(train) : InconsistencyResiduals(train);
    const PolicyFit fit = FitPolicy(r, options);
    EXPECT_LT(Nupe(test.a, fit.model->EvaluateRows(test.x)), 1e-18);
    EXPECT_LT(fit.training_rms, 1e-10);
  }
}

TEST(PolicyFit, RbfPolicyFitsAnAffinePolicyClosely) {
  const Dataset train = AffineData(400, 3);
  const Dataset test = AffineData(200, 4);
  for (bool known : {true, false}) {
    SCOPED_TRACE(known ? "known projection" : "unknown projection");
    const PolicyResiduals r =
        known ? KnownProjectionResiduals(train) : InconsistencyResiduals(train);
    const PolicyFit fit = FitPolicy(r, PolicyFitOptions{});
    const double nupe = Nupe(test.a, fit.model->EvaluateRows(test.x));
    std::printf("[ policy fit ] D = 4 affine, %s: test nUPE %.2e\n",
                known ? "known N" : "unknown N", nupe);
    EXPECT_LT(nupe, 1e-3);
  }
}

TEST(PolicyFit, InconsistencyResidualWeightingAndZeroActions) {
  Dataset data;
  data.path = "w.csv";
  data.dim = 2;
  data.x = RowMatrix::Zero(3, 2);
  data.u = (RowMatrix(3, 2) << 3, 4, 0, 0, 0.6, 0.8).finished();
  const PolicyResiduals weighted = InconsistencyResiduals(data);
  ASSERT_EQ(weighted.size(), 2);
  EXPECT_EQ(weighted.left_out, 1);
  EXPECT_EQ(weighted.source, (std::vector<int64_t>{0, 2}));
  // c = ‖u‖ / max ‖u‖: rows c·û, targets c·‖u‖.
  EXPECT_NEAR(weighted.targets(0), 5.0, 1e-15);
  EXPECT_NEAR(weighted.targets(1), 0.2, 1e-15);
  EXPECT_NEAR(weighted.rows(1, 0), 0.2 * 0.6, 1e-15);
  const PolicyResiduals uniform =
      InconsistencyResiduals(data, InconsistencyWeighting::kUniform);
  EXPECT_NEAR(uniform.targets(1), 1.0, 1e-15);
  EXPECT_NEAR(uniform.rows(1, 1), 0.8, 1e-15);
  data.u.setZero();
  EXPECT_THROW(FitPolicy(InconsistencyResiduals(data), PolicyFitOptions{}),
               InputError);
}

TEST(PolicyFit, HuberLossResistsOutliers) {
  ToyOptions toy;
  toy.policy = ToyPolicy::kLimitCycle;
  toy.seed = 21;
  Dataset train = GenerateToy(toy);
  toy.seed = 22;
  const Dataset test = GenerateToy(toy);
  // 5% of the observations replaced by large random actions.
  Random rng(5);
  for (int64_t n = 0; n < train.size(); n += 20) {
    train.u.row(n) << 3.0 * rng.Normal(), 3.0 * rng.Normal();
  }
  PolicyFitOptions options;
  options.centres = 50;
  options.width = 2.0;
  options.regularization = 1e-8;
  const PolicyResiduals r = InconsistencyResiduals(train);
  const PolicyFit plain = FitPolicy(r, options);
  options.solver.loss = LossKind::kHuber;
  options.solver.loss_scale = 0.02;
  const PolicyFit huber = FitPolicy(r, options);
  const double e_plain = Nupe(test.a, plain.model->EvaluateRows(test.x));
  const double e_huber = Nupe(test.a, huber.model->EvaluateRows(test.x));
  std::printf(
      "[ policy fit ] limit cycle, 5%% outliers: nUPE none %.3e, "
      "huber %.3e\n",
      e_plain, e_huber);
  EXPECT_TRUE(huber.converged);
  EXPECT_LT(e_huber, 0.5 * e_plain);
  // The local linear model's robust path as well.
  options.type = ModelType::kLocalLinear;
  options.centres = 20;
  options.width = 0.3;
  const PolicyFit local = FitPolicy(r, options);
  options.solver.loss = LossKind::kNone;
  const PolicyFit local_plain = FitPolicy(r, options);
  EXPECT_LT(Nupe(test.a, local.model->EvaluateRows(test.x)),
            Nupe(test.a, local_plain.model->EvaluateRows(test.x)));
}

TEST(LocalLinearPolicy, EvaluatesTheBlendAndSerialisesExactly) {
  RowMatrix centres(2, 1);
  centres << 0.0, 1.0;
  RowMatrix weights(4, 1);
  weights << 2.0, 1.0,  // model 0: a = 2(x − 0) + 1
      -1.0, 0.5;        // model 1: a = −(x − 1) + 0.5
  const LocalLinearPolicy model(centres, 0.5, weights);
  auto expected = [&](double x) {
    const double w0 = std::exp(-x * x / 0.5),
                 w1 = std::exp(-(x - 1) * (x - 1) / 0.5);
    return (w0 * (2 * x + 1) + w1 * (-(x - 1) + 0.5)) / (w0 + w1);
  };
  for (double x : {-0.5, 0.0, 0.3, 1.0, 2.0}) {
    double a = 0.0;
    model.Evaluate(&x, &a);
    EXPECT_NEAR(a, expected(x), 1e-14) << x;
  }
  // Far away: the nearest model, no 0/0.
  double far = 1e6, a = 0.0;
  model.Evaluate(&far, &a);
  EXPECT_NEAR(a, -(1e6 - 1) + 0.5, 1e-6);
  const auto copy = PolicyModelFromJson(
      nlohmann::json::parse(model.ToJson().dump()), "m.json");
  for (double x : {-0.5, 0.3, 2.0}) {
    double b = 0.0, c = 0.0;
    model.Evaluate(&x, &b);
    copy->Evaluate(&x, &c);
    EXPECT_EQ(b, c);
  }
  nlohmann::json bad = model.ToJson();
  bad["width"] = -1.0;
  EXPECT_THROW(PolicyModelFromJson(bad, "m.json"), InputError);
  bad = model.ToJson();
  bad["weights"] = nlohmann::json::array({nlohmann::json::array({1.0})});
  EXPECT_THROW(PolicyModelFromJson(bad, "m.json"), InputError);
}

}  // namespace
}  // namespace nullspace
