// Accuracy regression on the CCL 2-D toy (500 training and 500 test points,
// noise 0.01, unknown constraints): the `policy` method with default
// settings against the CCL library's own method on the same data in the
// same run — 100 normalised Gaussian RBFs on a 10×10 grid over
// [−1.1, 1.1]², σ² = 1.0 (0.5 for the sinusoid), the closed-form
// unknown-constraint fit with an eigen pseudo-inverse (eigenvalues above
// 1e-6), no ridge and no guard for u = 0 (CCL's learn_ccl_pi).
#include <gtest/gtest.h>

#include <Eigen/Eigenvalues>
#include <cmath>
#include <cstdio>

#include "solvers/methods/method_solvers.h"
#include "solvers/methods/policy_fit.h"
#include "tests/policy/policy_test_data.h"
#include <nullspace/datasets/metrics.h>
#include <nullspace/datasets/simulation/presets.h>
#include <nullspace/models/local_linear_policy.h>

namespace nullspace {

using internal::FitPolicy;
using internal::InconsistencyResiduals;
using internal::InconsistencyWeighting;
using internal::PolicyFit;
using internal::PolicyFitOptions;
using internal::SolvePolicy;

namespace {

// The CCL peer: returns its predictions at `test`.
RowMatrix CclPolicyPrediction(const Dataset& train,
                              const ConstRowMatrixRef& test,
                              double sigma_squared) {
  const int grid = 10, k = grid * grid, dim = 2;
  RowMatrix centres(k, 2);
  for (int i = 0; i < grid; ++i) {
    for (int j = 0; j < grid; ++j) {
      centres.row(i * grid + j) << -1.1 + 2.2 * i / (grid - 1),
          -1.1 + 2.2 * j / (grid - 1);
    }
  }
  auto features = [&](const Eigen::RowVector2d& x) {
    VectorXd phi(k);
    for (int c = 0; c < k; ++c) {
      phi(c) =
          std::exp(-0.5 * (x - centres.row(c)).squaredNorm() / sigma_squared);
    }
    return VectorXd(phi / phi.sum());
  };
  // θ = vec(W) with W K×D, a = Wᵀφ; v_n = kron(φ_n, û_n).
  const int p = k * dim;
  MatrixXd h = MatrixXd::Zero(p, p);
  VectorXd g = VectorXd::Zero(p);
  for (int64_t n = 0; n < train.size(); ++n) {
    const VectorXd phi = features(train.x.row(n));
    const Eigen::Vector2d u = train.u.row(n).transpose();
    const Eigen::Vector2d u_hat = u / u.norm();
    VectorXd v(p), y(p);
    for (int c = 0; c < k; ++c) {
      v.segment(c * dim, dim) = phi(c) * u_hat;
      y.segment(c * dim, dim) = phi(c) * u;
    }
    h += v * v.transpose();
    g += y;
  }
  Eigen::SelfAdjointEigenSolver<MatrixXd> eigen(h);
  VectorXd inverse = VectorXd::Zero(p);
  for (int i = 0; i < p; ++i) {
    if (eigen.eigenvalues()(i) > 1e-6)
      inverse(i) = 1.0 / eigen.eigenvalues()(i);
  }
  const VectorXd theta = eigen.eigenvectors() * inverse.asDiagonal() *
                         (eigen.eigenvectors().transpose() * g);
  const RowMatrix w = Eigen::Map<const RowMatrix>(theta.data(), k, dim);
  RowMatrix out(test.rows(), dim);
  for (Eigen::Index n = 0; n < test.rows(); ++n) {
    out.row(n) = (w.transpose() * features(test.row(n))).transpose();
  }
  return out;
}

struct ToyCase {
  ToyPolicy policy;
  double ccl_sigma_squared;
};

class CclToy : public ::testing::TestWithParam<ToyCase> {};

TEST_P(CclToy, DefaultPolicyBeatsCclByTwentyPercentInTestNupe) {
  const ToyCase c = GetParam();
  ToyOptions options;  // 500 points, noise 0.01
  options.policy = c.policy;
  options.seed = 11;
  const Dataset train = GenerateToy(options);
  options.seed = 12;
  const Dataset test = GenerateToy(options);

  ProblemSpec spec;  // default settings, unknown constraints
  spec.path = "toy.yaml";
  spec.method = Method::kPolicy;
  spec.projection = ProjectionMode::kUnknown;
  const SolveResult ours = SolvePolicy(spec, train, ProjectionMode::kUnknown);
  const double nupe_ours = Nupe(test.a, ours.model.model->EvaluateRows(test.x));
  const double nupe_ccl =
      Nupe(test.a, CclPolicyPrediction(train, test.x, c.ccl_sigma_squared));

  spec.model.type = ModelType::kLocalLinear;
  const SolveResult local = SolvePolicy(spec, train, ProjectionMode::kUnknown);
  const double nupe_local =
      Nupe(test.a, local.model.model->EvaluateRows(test.x));

  // For the record: the same fit without the norm weighting (CCL's
  // residual weighting, our model selection).
  const PolicyFit uniform =
      FitPolicy(InconsistencyResiduals(train, InconsistencyWeighting::kUniform),
                PolicyFitOptions{});
  const double nupe_uniform = Nupe(test.a, uniform.model->EvaluateRows(test.x));

  std::printf(
      "[ toy %-11s ] test nUPE: ours rbf %.3e, ours local_linear "
      "%.3e, ours rbf unweighted %.3e, CCL %.3e (ratio rbf/CCL "
      "%.3f)\n",
      ToyPolicyName(c.policy), nupe_ours, nupe_local, nupe_uniform, nupe_ccl,
      nupe_ours / nupe_ccl);
  std::printf("%s%s", ours.report.c_str(), local.report.c_str());
  EXPECT_LT(nupe_ours, 0.8 * nupe_ccl);
  EXPECT_LT(nupe_local, nupe_ccl);
}

INSTANTIATE_TEST_SUITE_P(Policies, CclToy,
                         ::testing::Values(ToyCase{ToyPolicy::kLinear, 1.0},
                                           ToyCase{ToyPolicy::kLimitCycle, 1.0},
                                           ToyCase{ToyPolicy::kSinusoid, 0.5}),
                         [](const ::testing::TestParamInfo<ToyCase>& info) {
                           return std::string(ToyPolicyName(info.param.policy));
                         });

}  // namespace
}  // namespace nullspace
