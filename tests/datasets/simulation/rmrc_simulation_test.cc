#include <gtest/gtest.h>

#include <set>
#include <string>

#include <nullspace/base/error.h>
#include <nullspace/datasets/simulation/null_space_projection.h>
#include <nullspace/datasets/simulation/presets.h>
#include <nullspace/datasets/simulation/rmrc_simulation.h>
#include <nullspace/datasets/simulation/task_constraint.h>

namespace nullspace {
namespace {

RmrcOptions ThreeLinkOptions() {
  RmrcOptions o;
  o.trajectories = 12;
  o.steps = 30;
  o.start_low = Eigen::Vector3d::Constant(-1.0);
  o.start_high = Eigen::Vector3d::Constant(1.0);
  return o;
}

// u = N a, N² = N, every row consistent with the dimension.
void ExpectNullSpaceSamples(const Dataset& data, double tolerance) {
  for (int64_t n = 0; n < data.size(); ++n) {
    const Eigen::MatrixXd p = data.Projection(n);
    const Eigen::VectorXd a = data.a.row(n).transpose();
    const Eigen::VectorXd u = data.u.row(n).transpose();
    ASSERT_LT((p * a - u).cwiseAbs().maxCoeff(), tolerance) << "sample " << n;
    ASSERT_LT((p * p - p).cwiseAbs().maxCoeff(),
              1e-10 * std::max(1.0, p.norm()))
        << "sample " << n;
  }
}

TEST(RmrcSimulationTest, SeedExperimentFollowsEquationEight) {
  SeedExperimentOptions options;
  const Dataset data = GenerateSeedExperiment(options);
  ASSERT_EQ(data.size(), 40 * 40);
  ASSERT_EQ(data.dim, 3);
  ASSERT_TRUE(data.has_phi());
  data.Validate();
  ExpectNullSpaceSamples(data, 1e-15);
  std::set<int> ranks;
  for (int64_t n = 0; n < data.size(); ++n) {
    const Eigen::MatrixXd p = data.Projection(n);
    // W = I: symmetric projections.
    ASSERT_LT((p - p.transpose()).cwiseAbs().maxCoeff(), 1e-12);
    ranks.insert(static_cast<int>(std::lround(3 - p.trace())));
    // q_{t+1} = q_t + dt N ∇φ(q_t) within a trajectory.
    if (n + 1 < data.size() && data.traj[n + 1] == data.traj[n]) {
      const Eigen::VectorXd step =
          data.x.row(n + 1).transpose() - data.x.row(n).transpose();
      ASSERT_LT(
          (step - options.dt * data.u.row(n).transpose()).cwiseAbs().maxCoeff(),
          1e-14);
      ASSERT_NEAR(data.t[n + 1] - data.t[n], options.dt, 1e-14);
    }
    // a = ∇φ of the quadratic: −(q − 0.5).
    ASSERT_LT(
        (data.a.row(n).array() + data.x.row(n).array() - 0.5).abs().maxCoeff(),
        1e-15);
  }
  // Constraints of rank 0 (none), 1 (elbow) and 2 (hand, wrist) all occur.
  EXPECT_EQ(ranks, (std::set<int>{0, 1, 2}));
  // The quadratic potential increases along every trajectory.
  for (int64_t n = 0; n + 1 < data.size(); ++n) {
    if (data.traj[n + 1] == data.traj[n]) {
      ASSERT_GE(data.phi[n + 1], data.phi[n] - 1e-12);
    }
  }
}

TEST(RmrcSimulationTest, EveryConstraintOfThePoolHoldsItsTask) {
  const PlanarArm arm({1.0, 0.8, 0.6});
  const QuadraticPotential policy(Eigen::Vector3d::Zero(),
                                  Eigen::Vector3d::Ones());
  for (const std::string name :
       {"hand", "hand_x", "wrist", "elbow", "hand_orientation", "random:2"}) {
    RmrcOptions o = ThreeLinkOptions();
    o.schedule.constraints = {name};
    o.dt = 0.002;
    o.steps = 50;
    RmrcTrace trace;
    const Dataset data = SimulateRmrc(&arm, 3, policy, o, &trace);
    ExpectNullSpaceSamples(data, 1e-14);
    // Held task: r(q) changes only by the Euler error, O(dt²) per step.
    Random rng(0);
    for (int64_t n = 0; n + 1 < data.size(); ++n) {
      if (data.traj[n + 1] != data.traj[n]) continue;
      if (name.rfind("random", 0) == 0) break;  // drawn per trajectory
      const TaskConstraint c = MakeConstraint(name, &arm, 3, &rng);
      const Eigen::VectorXd q0 = data.x.row(n).transpose();
      const Eigen::VectorXd q1 = data.x.row(n + 1).transpose();
      const ArmPose p0 = arm.Compute(q0), p1 = arm.Compute(q1);
      Eigen::VectorXd r0, r1;
      c.Position(&arm, &p0, q0, &r0);
      c.Position(&arm, &p1, q1, &r1);
      // |r(q + Δq) − r(q) − JΔq| ≤ ½ Σ_i l_i |Δθ_i|² ≤ ½·2.4·3·‖Δq‖².
      const double dq = (q1 - q0).norm();
      ASSERT_LT((r1 - r0).norm(), 3.6 * dq * dq + 1e-14) << name;
    }
  }
}

TEST(RmrcSimulationTest, TrackingFollowsTheTargetAndRecordsOnlyTheNullPart) {
  const PlanarArm arm({1.0, 1.0, 1.0});
  const QuadraticPotential policy(Eigen::Vector3d(0.5, 0.5, 0.5),
                                  Eigen::Vector3d::Ones());
  RmrcOptions o;
  o.trajectories = 10;
  o.steps = 100;
  o.dt = 0.005;
  // Bent configurations, away from the singularities.
  o.start_low = Eigen::Vector3d(0.2, 0.6, 0.6);
  o.start_high = Eigen::Vector3d(0.8, 1.2, 1.2);
  o.schedule.constraints = {"hand", "wrist"};
  o.tracking = true;
  o.target_speed = 0.2;
  o.tracking_gain = 10.0;
  o.singularity_damping = 0;
  RmrcTrace trace;
  const Dataset data = SimulateRmrc(&arm, 3, policy, o, &trace);
  ExpectNullSpaceSamples(data, 1e-14);
  double worst = 0;
  double motion = 0;
  for (int64_t n = 0; n < data.size(); ++n) {
    worst = std::max(worst, trace.task_error[n]);
    motion = std::max(motion, trace.u_task.row(n).norm());
    // The task part and the null-space part are complementary: N u_task
    // = 0 for W = I (u_task lies in the row space of J).
    const Eigen::MatrixXd p = data.Projection(n);
    ASSERT_LT((p * trace.u_task.row(n).transpose()).norm(), 1e-12);
  }
  // The target moves 0.1 over a trajectory; the task point stays within
  // 1e-4 of it (Euler error only).
  EXPECT_GT(motion, 0.1);
  EXPECT_LT(worst, 1e-4);
}

TEST(RmrcSimulationTest, SwitchingConstraintsChangeWithinTrajectories) {
  const PlanarArm arm({1.0, 1.0, 1.0});
  const QuadraticPotential policy(Eigen::Vector3d::Zero(),
                                  Eigen::Vector3d::Ones());
  RmrcOptions o = ThreeLinkOptions();
  o.schedule.kind = ScheduleKind::kSwitching;
  o.schedule.switch_rate = 2.0;
  RmrcTrace trace;
  const Dataset data = SimulateRmrc(&arm, 3, policy, o, &trace);
  ExpectNullSpaceSamples(data, 1e-14);
  int switches = 0;
  for (int64_t n = 0; n + 1 < data.size(); ++n) {
    if (data.traj[n + 1] == data.traj[n] &&
        trace.constraint[n + 1] != trace.constraint[n]) {
      ++switches;
    }
  }
  // 12 trajectories × 1.5 time units × rate 2 ≈ 36 switches, 3/4 of which
  // change the constraint.
  EXPECT_GT(switches, 10);
  // Fixed: never.
  o.schedule.kind = ScheduleKind::kFixed;
  SimulateRmrc(&arm, 3, policy, o, &trace);
  for (int64_t n = 0; n + 1 < data.size(); ++n) {
    if (data.traj[n + 1] == data.traj[n]) {
      ASSERT_EQ(trace.constraint[n + 1], trace.constraint[n]);
    }
  }
}

TEST(RmrcSimulationTest, ContinuousConstraintsTurnTheTaskRow) {
  // Free point in R³ under a turning combination of two random rows.
  const QuadraticPotential policy(Eigen::Vector3d::Zero(),
                                  Eigen::Vector3d::Ones());
  RmrcOptions o = ThreeLinkOptions();
  o.schedule.constraints = {"random:2"};
  o.schedule.kind = ScheduleKind::kContinuous;
  o.schedule.rotation_rate = 2.0;
  RmrcTrace trace;
  const Dataset data = SimulateRmrc(nullptr, 3, policy, o, &trace);
  ExpectNullSpaceSamples(data, 1e-14);
  for (int64_t n = 0; n + 1 < data.size(); ++n) {
    ASSERT_EQ(trace.rank[n], 1);
    if (data.traj[n + 1] == data.traj[n]) {
      // Same state-independent rows, but N turns.
      ASSERT_GT((data.Projection(n + 1) - data.Projection(n)).norm(), 1e-3);
    }
  }
}

TEST(RmrcSimulationTest, WeightedPseudoInverseGivesObliqueProjections) {
  const PlanarArm arm({1.0, 1.0, 1.0});
  const QuadraticPotential policy(Eigen::Vector3d::Zero(),
                                  Eigen::Vector3d::Ones());
  RmrcOptions o = ThreeLinkOptions();
  o.schedule.constraints = {"hand"};
  o.weight = Eigen::Vector3d(1.0, 4.0, 9.0).asDiagonal();
  const Dataset data = SimulateRmrc(&arm, 3, policy, o);
  ExpectNullSpaceSamples(data, 1e-14);
  Random rng(0);
  const TaskConstraint hand = MakeConstraint("hand", &arm, 3, &rng);
  double asymmetry = 0;
  for (int64_t n = 0; n < data.size(); ++n) {
    const Eigen::MatrixXd p = data.Projection(n);
    const Eigen::VectorXd q = data.x.row(n).transpose();
    const ArmPose pose = arm.Compute(q);
    Eigen::MatrixXd j;
    hand.Jacobian(&arm, &pose, &j);
    ASSERT_LT((j * p).cwiseAbs().maxCoeff(), 1e-10);
    asymmetry = std::max(asymmetry, (p - p.transpose()).norm());
  }
  EXPECT_GT(asymmetry, 0.1);
}

TEST(RmrcSimulationTest, NoiseOnlyChangesTheRecordedActions) {
  SeedExperimentOptions clean, noisy;
  noisy.noise = 0.05;
  const Dataset a = GenerateSeedExperiment(clean);
  const Dataset b = GenerateSeedExperiment(noisy);
  EXPECT_TRUE(a.x == b.x);
  EXPECT_TRUE(a.projection == b.projection);
  const double rms = std::sqrt((a.u - b.u).squaredNorm() / a.u.size());
  EXPECT_NEAR(rms, 0.05, 0.005);
}

TEST(RmrcSimulationTest, SeedsGiveDifferentButReproducibleData) {
  SeedExperimentOptions one, two;
  two.seed = 2;
  EXPECT_TRUE(GenerateSeedExperiment(one).x == GenerateSeedExperiment(one).x);
  EXPECT_FALSE(GenerateSeedExperiment(one).x == GenerateSeedExperiment(two).x);
}

TEST(RmrcSimulationTest, ToyPreset) {
  for (ToyPolicy policy :
       {ToyPolicy::kLinear, ToyPolicy::kLimitCycle, ToyPolicy::kSinusoid}) {
    ToyOptions options;
    options.policy = policy;
    options.noise = 0;
    const Dataset data = GenerateToy(options);
    ASSERT_EQ(data.size(), 500);
    EXPECT_EQ(data.has_phi(), policy == ToyPolicy::kSinusoid);
    EXPECT_FALSE(data.has_traj());
    ExpectNullSpaceSamples(data, 1e-15);
    for (int64_t n = 0; n < data.size(); ++n) {
      const Eigen::MatrixXd p = data.Projection(n);
      ASSERT_NEAR(p.trace(), 1.0, 1e-12);  // one constraint row
      ASSERT_LE(data.x.row(n).cwiseAbs().maxCoeff(), 1.0);
      // A ~ U[0,1]²: the removed direction is in the positive quadrant, so
      // the kept one has components of opposite signs (or a zero).
      ASSERT_LE(p(0, 1), 1e-15);
    }
  }
}

TEST(RmrcSimulationTest, InvalidOptionsAreInputErrors) {
  const PlanarArm arm({1.0, 1.0, 1.0});
  const QuadraticPotential policy(Eigen::Vector3d::Zero(),
                                  Eigen::Vector3d::Ones());
  RmrcOptions o = ThreeLinkOptions();
  o.dt = 0;
  EXPECT_THROW(SimulateRmrc(&arm, 3, policy, o), InputError);
  o = ThreeLinkOptions();
  o.schedule.constraints = {"shoulder"};
  EXPECT_THROW(SimulateRmrc(&arm, 3, policy, o), InputError);
  o = ThreeLinkOptions();
  o.schedule.constraints = {"hand"};
  EXPECT_THROW(SimulateRmrc(nullptr, 3, policy, o), InputError);
  o = ThreeLinkOptions();
  o.weight = -Eigen::Matrix3d::Identity();
  EXPECT_THROW(SimulateRmrc(&arm, 3, policy, o), InputError);
  o = ThreeLinkOptions();
  o.start_low = Eigen::Vector2d::Zero();
  EXPECT_THROW(SimulateRmrc(&arm, 3, policy, o), InputError);
  o = ThreeLinkOptions();
  o.schedule.constraints = {"random:3"};
  EXPECT_THROW(SimulateRmrc(nullptr, 3, policy, o), InputError);
}

}  // namespace
}  // namespace nullspace
