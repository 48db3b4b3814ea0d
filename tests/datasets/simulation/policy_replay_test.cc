// Replaying null-space policies on the seed experiment's arm
// (datasets/simulation/policy_replay.h): the task is met whatever the policy,
// the null-space motion climbs the potential, an accurate model reproduces the
// true policy's joint trajectory, and bad options are errors.
#include <gtest/gtest.h>

#include <Eigen/Dense>
#include <cmath>
#include <memory>

#include <nullspace/base/error.h>
#include <nullspace/datasets/simulation/generate_spec.h>
#include <nullspace/datasets/simulation/policy_replay.h>
#include <nullspace/datasets/simulation/presets.h>
#include <nullspace/models/rbf_potential.h>

namespace nullspace {
namespace {

std::unique_ptr<Policy> SeedPolicy(SeedPotential potential) {
  SeedExperimentOptions options;
  options.potential = potential;
  return MakePolicy(SeedExperimentSpec(options).policy, 3);
}

ReplayOptions DefaultOptions() {
  ReplayOptions options;
  options.start = Eigen::Vector3d(0.2, 0.9, 0.2);
  return options;
}

FunctionPolicy ZeroPolicy() {
  return FunctionPolicy(
      3, [](const double*, double* a) { a[0] = a[1] = a[2] = 0.0; }, {},
      "zero");
}

// An RBF potential fitted by least squares to ∇φ of `truth` on a grid of
// states over the seed box [-0.5, 1.5]³: the "learnt" model of a learner
// that got the potential right (up to the basis' approximation error).
RbfPotential FitExactPotential(const Policy& truth) {
  const int per_axis = 7;
  RowMatrix centres(per_axis * per_axis * per_axis, 3);
  int k = 0;
  for (int i = 0; i < per_axis; ++i) {
    for (int j = 0; j < per_axis; ++j) {
      for (int l = 0; l < per_axis; ++l, ++k) {
        centres.row(k) << -0.8 + 0.4 * i, -0.8 + 0.4 * j, -0.8 + 0.4 * l;
      }
    }
  }
  const GaussianRbf basis(centres, 0.45);
  const int samples_per_axis = 11;
  const int samples = samples_per_axis * samples_per_axis * samples_per_axis;
  Eigen::MatrixXd design(3 * samples, basis.size());
  Eigen::VectorXd target(3 * samples);
  std::vector<double> values(basis.size()), gradients(3 * basis.size());
  int row = 0;
  for (int i = 0; i < samples_per_axis; ++i) {
    for (int j = 0; j < samples_per_axis; ++j) {
      for (int l = 0; l < samples_per_axis; ++l) {
        const Eigen::Vector3d x(-0.5 + 0.2 * i, -0.5 + 0.2 * j, -0.5 + 0.2 * l);
        basis.ValuesAndGradients(x.data(), values.data(), gradients.data());
        const Eigen::VectorXd a = truth.Action(x);
        for (int d = 0; d < 3; ++d, ++row) {
          for (int c = 0; c < basis.size(); ++c) {
            design(row, c) = gradients[3 * c + d];
          }
          target(row) = a(d);
        }
      }
    }
  }
  // Ridge-regularised normal equations.
  Eigen::MatrixXd normal = design.transpose() * design;
  normal.diagonal().array() += 1e-8;
  const Eigen::VectorXd weights =
      normal.ldlt().solve(design.transpose() * target);
  return RbfPotential(basis, weights);
}

FunctionPolicy AsPolicy(const RbfPotential& model) {
  return FunctionPolicy(
      3, [&model](const double* x, double* a) { model.Evaluate(x, a); },
      [&model](const double* x) { return model.Potential(x); }, "fitted");
}

TEST(PolicyReplay, RmrcKeepsTheHandOnTheLineWhateverThePolicy) {
  const PlanarArm arm({1, 1, 1});
  const auto truth = SeedPolicy(SeedPotential::kQuadratic);
  const FunctionPolicy zero = ZeroPolicy();
  const ReplayOptions options = DefaultOptions();
  const ReplayTrajectory with_policy = ReplayRmrcTracking(arm, *truth, options);
  const ReplayTrajectory without = ReplayRmrcTracking(arm, zero, options);
  ASSERT_EQ(with_policy.t.size(), 201);
  EXPECT_LT(with_policy.task_error.maxCoeff(), 1e-6);
  EXPECT_LT(without.task_error.maxCoeff(), 1e-6);
  // The hand ends at the line's end, p(q0) + Δ.
  const Eigen::Vector2d start =
      with_policy.points.block<1, 2>(0, 6).transpose();
  const Eigen::Vector2d end =
      with_policy.points.block<1, 2>(with_policy.t.size() - 1, 6).transpose();
  EXPECT_LT((end - start - options.hand_displacement).norm(), 1e-6);
  // The null-space policy does change the motion (so comparing true and
  // learnt policies measures something): by more than 0.3 rad.
  const ReplayComparison effect = CompareReplays(with_policy, without);
  EXPECT_GT(effect.max_joint_difference, 0.3);
  // The same policy twice: identical.
  const ReplayComparison same =
      CompareReplays(with_policy, ReplayRmrcTracking(arm, *truth, options));
  EXPECT_EQ(same.max_joint_difference, 0.0);
}

TEST(PolicyReplay, HeldTaskNullSpaceMotionClimbsThePotential) {
  // With the hand held still, q̇ = N∇φ and dφ/dt = ∇φᵀN∇φ ≥ 0 (N orthogonal):
  // φ never decreases and the hand does not move.
  const PlanarArm arm({1, 1, 1});
  for (SeedPotential potential :
       {SeedPotential::kQuadratic, SeedPotential::kSinusoidal}) {
    const auto truth = SeedPolicy(potential);
    ReplayOptions options = DefaultOptions();
    options.hand_displacement.setZero();
    const ReplayTrajectory r = ReplayRmrcTracking(arm, *truth, options);
    EXPECT_LT(r.task_error.maxCoeff(), 1e-9);
    double previous = -1e300;
    for (int k = 0; k < r.t.size(); ++k) {
      const double phi = truth->Potential(r.q.row(k).transpose());
      EXPECT_GE(phi, previous - 1e-12) << "t = " << r.t(k);
      previous = phi;
    }
    EXPECT_GT(previous, truth->Potential(options.start) + 1e-5);
  }
}

TEST(PolicyReplay, ForceControlKeepsTheHandOnTheLine) {
  const PlanarArm arm({1, 1, 1});
  const auto truth = SeedPolicy(SeedPotential::kQuadratic);
  for (ForceWeighting weighting :
       {ForceWeighting::kRac, ForceWeighting::kOperationalSpace}) {
    ReplayOptions options = DefaultOptions();
    options.force.weighting = weighting;
    const ReplayTrajectory r = ReplayForceTracking(arm, *truth, options);
    EXPECT_LT(r.task_error.maxCoeff(), 1e-6) << ForceWeightingName(weighting);
    const FunctionPolicy zero = ZeroPolicy();
    const ReplayComparison effect =
        CompareReplays(r, ReplayForceTracking(arm, zero, options));
    EXPECT_GT(effect.max_joint_difference, 0.1)
        << ForceWeightingName(weighting);
  }
}

TEST(PolicyReplay, ExactlyFittedPotentialReproducesTheTruePolicysMotion) {
  // A model whose gradient matches ∇φ to ~1e-3 must move the arm like the
  // true policy: joint trajectories within 1e-2 rad, hand on the line.
  const PlanarArm arm({1, 1, 1});
  const auto truth = SeedPolicy(SeedPotential::kQuadratic);
  const RbfPotential model = FitExactPotential(*truth);
  const FunctionPolicy learnt = AsPolicy(model);
  const ReplayOptions options = DefaultOptions();
  for (bool force : {false, true}) {
    auto replay = force ? ReplayForceTracking : ReplayRmrcTracking;
    const ReplayComparison c = CompareReplays(replay(arm, *truth, options),
                                              replay(arm, learnt, options));
    EXPECT_LT(c.max_task_error_learnt, 1e-6) << force;
    EXPECT_LT(c.max_joint_difference, 1e-2) << force;
    EXPECT_LE(c.rms_joint_difference, c.max_joint_difference);
  }
}

TEST(PolicyReplay, BadOptionsAndUnreachableLinesAreInputErrors) {
  const PlanarArm arm({1, 1, 1});
  const auto truth = SeedPolicy(SeedPotential::kQuadratic);
  ReplayOptions options = DefaultOptions();
  options.start = Eigen::Vector2d(0.1, 0.2);
  EXPECT_THROW(ReplayRmrcTracking(arm, *truth, options), InputError);
  options = DefaultOptions();
  options.time_step = 0;
  EXPECT_THROW(ReplayForceTracking(arm, *truth, options), InputError);
  options = DefaultOptions();
  options.hand_displacement = Eigen::Vector2d(5.0, 5.0);  // out of reach
  EXPECT_THROW(ReplayRmrcTracking(arm, *truth, options), InputError);
  EXPECT_THROW(ReplayForceTracking(arm, *truth, options), InputError);
  const FunctionPolicy two_d(
      2, [](const double*, double* a) { a[0] = a[1] = 0; }, {}, "2-D");
  EXPECT_THROW(ReplayRmrcTracking(arm, two_d, DefaultOptions()), InputError);
}

}  // namespace
}  // namespace nullspace
