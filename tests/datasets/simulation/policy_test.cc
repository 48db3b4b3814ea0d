#include <gtest/gtest.h>

#include <cmath>
#include <memory>
#include <vector>

#include <nullspace/base/error.h>
#include <nullspace/base/random.h>
#include <nullspace/datasets/simulation/generate_spec.h>
#include <nullspace/datasets/simulation/policy.h>

namespace nullspace {
namespace {

Eigen::VectorXd NumericGradient(const Policy& p, const Eigen::VectorXd& x) {
  const double h = 1e-6;
  Eigen::VectorXd g(x.size());
  for (int i = 0; i < x.size(); ++i) {
    Eigen::VectorXd plus = x, minus = x;
    plus[i] += h;
    minus[i] -= h;
    g[i] = (p.Potential(plus) - p.Potential(minus)) / (2 * h);
  }
  return g;
}

// ∂a_i/∂x_j by central differences.
Eigen::MatrixXd NumericJacobian(const Policy& p, const Eigen::VectorXd& x) {
  const double h = 1e-6;
  Eigen::MatrixXd j(x.size(), x.size());
  for (int c = 0; c < x.size(); ++c) {
    Eigen::VectorXd plus = x, minus = x;
    plus[c] += h;
    minus[c] -= h;
    j.col(c) = (p.Action(plus) - p.Action(minus)) / (2 * h);
  }
  return j;
}

TEST(PolicyTest, PotentialsHaveTheirActionsAsGradients) {
  Random rng(1);
  std::vector<std::unique_ptr<Policy>> policies;
  policies.push_back(std::make_unique<QuadraticPotential>(
      Eigen::Vector3d(0.5, -0.2, 1.0), Eigen::Vector3d(1.0, 2.0, 0.5)));
  policies.push_back(std::make_unique<SinusoidalPotential>(
      Eigen::Vector3d(0.1, 0.2, 0.3), 0.5, 2.0));
  policies.push_back(std::make_unique<SinusoidalPotential>(
      Eigen::VectorXd::Zero(1), 1.0, 3.0));
  policies.push_back(std::make_unique<SinusoidalPotential>(
      Eigen::VectorXd::Zero(7), 0.7, 1.5));
  Eigen::Matrix2d sym;
  sym << -1, 0.5, 0.5, -2;
  policies.push_back(std::make_unique<LinearField>(sym, Eigen::Vector2d(1, 2)));
  policies.push_back(MakeToyPolicy(ToyPolicy::kSinusoid));
  for (const auto& p : policies) {
    ASSERT_TRUE(p->has_potential()) << p->Describe();
    for (int trial = 0; trial < 20; ++trial) {
      Eigen::VectorXd x(p->dim());
      for (int i = 0; i < x.size(); ++i) x[i] = rng.Uniform(-2.0, 2.0);
      EXPECT_LT((p->Action(x) - NumericGradient(*p, x)).cwiseAbs().maxCoeff(),
                1e-7)
          << p->Describe();
    }
  }
}

TEST(PolicyTest, QuadraticPeaksAtItsCentre) {
  const QuadraticPotential p(Eigen::Vector2d(0.3, -0.4), Eigen::Vector2d(1, 3));
  EXPECT_EQ(p.Potential(Eigen::Vector2d(0.3, -0.4)), 0.0);
  EXPECT_EQ(p.Action(Eigen::Vector2d(0.3, -0.4)).norm(), 0.0);
  EXPECT_NEAR(p.Potential(Eigen::Vector2d(1.3, 0.6)), -0.5 * (1 + 3), 1e-15);
}

TEST(PolicyTest, NonConservativeFieldsHaveCurl) {
  Random rng(2);
  std::vector<std::unique_ptr<Policy>> policies;
  policies.push_back(MakeToyPolicy(ToyPolicy::kLinear));
  policies.push_back(MakeToyPolicy(ToyPolicy::kLimitCycle));
  policies.push_back(
      std::make_unique<RotationalField>(Eigen::VectorXd::Zero(4), 1.0, 0.1));
  policies.push_back(
      std::make_unique<LimitCycle>(Eigen::VectorXd::Zero(3), 1.0, 2.0, 0.5));
  for (const auto& p : policies) {
    EXPECT_FALSE(p->has_potential());
    Eigen::VectorXd x(p->dim());
    for (int i = 0; i < x.size(); ++i) x[i] = rng.Uniform(-1.0, 1.0);
    const Eigen::MatrixXd j = NumericJacobian(*p, x);
    // A gradient field has a symmetric Jacobian; these do not.
    EXPECT_GT((j - j.transpose()).cwiseAbs().maxCoeff(), 0.1) << p->Describe();
  }
}

TEST(PolicyTest, ToyPoliciesMatchTheCclDefinitions) {
  const auto linear = MakeToyPolicy(ToyPolicy::kLinear);
  // CCL: a = ([x; 1]ᵀ w)ᵀ with w = [1 2; 3 4; −1 0].
  const Eigen::Vector2d x(0.3, -0.7);
  EXPECT_NEAR(linear->Action(x)[0], 0.3 - 2.1 - 1.0, 1e-15);
  EXPECT_NEAR(linear->Action(x)[1], 0.6 - 2.8, 1e-15);
  // Limit cycle: on ‖x‖² = 0.75 the motion is purely rotational, unit rate.
  const auto cycle = MakeToyPolicy(ToyPolicy::kLimitCycle);
  const double r = std::sqrt(0.75);
  for (double angle : {0.0, 1.0, 2.5}) {
    const Eigen::Vector2d on(r * std::cos(angle), r * std::sin(angle));
    const Eigen::Vector2d a = cycle->Action(on);
    EXPECT_NEAR(a.dot(on), 0.0, 1e-14);
    EXPECT_NEAR(a.norm(), r, 1e-14);
  }
  // Inside the circle it pushes outwards, outside inwards (attracting).
  EXPECT_GT(cycle->Action(Eigen::Vector2d(0.2, 0)).dot(Eigen::Vector2d(1, 0)),
            0);
  EXPECT_LT(cycle->Action(Eigen::Vector2d(1.0, 0)).dot(Eigen::Vector2d(1, 0)),
            0);
  EXPECT_EQ(ParseToyPolicy("limit_cycle"), ToyPolicy::kLimitCycle);
  EXPECT_THROW(ParseToyPolicy("spiral"), InputError);
}

TEST(PolicyTest, MakePolicyChecksSizes) {
  PolicySpec spec;
  spec.centre = Eigen::Vector2d(1, 2);
  EXPECT_THROW(MakePolicy(spec, 3), InputError);
  spec.centre.resize(0);
  spec.kind = PolicyKind::kLimitCycle;
  EXPECT_THROW(MakePolicy(spec, 1), InputError);
  spec.kind = PolicyKind::kLinear;
  spec.matrix = Eigen::MatrixXd::Identity(2, 2);
  EXPECT_THROW(MakePolicy(spec, 3), InputError);
  EXPECT_EQ(MakePolicy(spec, 2)->dim(), 2);
  EXPECT_THROW(ParsePolicyKind("cubic"), InputError);
}

}  // namespace
}  // namespace nullspace
