#include <gtest/gtest.h>

#include <Eigen/Cholesky>
#include <Eigen/LU>
#include <cmath>

#include "tests/solve_test_util.h"
#include <nullspace/base/error.h>
#include <nullspace/base/random.h>
#include <nullspace/datasets/simulation/arm_dynamics.h>
#include <nullspace/datasets/simulation/force_control.h>
#include <nullspace/datasets/simulation/generate_spec.h>
#include <nullspace/datasets/simulation/rmrc_simulation.h>
#include <nullspace/datasets/simulation/task_constraint.h>

namespace nullspace {

using test::RandomMatrix;
namespace {

const PlanarArm& TestArm() {
  static const PlanarArm arm({1.0, 0.8, 0.6});
  return arm;
}

ArmMassModel TestMasses(double gravity, double damping) {
  return {{1.0, 0.7, 0.5}, gravity, damping};
}

TEST(ArmDynamicsTest, KineticEnergyOfTheRods) {
  // ½q̇ᵀMq̇ = Σ ½m|ċ|² + ½Iθ̇², with ċ from finite differences.
  const ArmDynamics dynamics(TestArm(), TestMasses(0, 0));
  Random rng(1);
  const double h = 1e-6;
  for (int trial = 0; trial < 10; ++trial) {
    const Eigen::VectorXd q = RandomMatrix(3, 1, &rng) * 3;
    const Eigen::VectorXd qd = RandomMatrix(3, 1, &rng) * 2;
    const PlanarArm& arm = TestArm();
    const ArmPose plus = arm.Compute(q + h * qd),
                  minus = arm.Compute(q - h * qd);
    double expected = 0;
    const double masses[3] = {1.0, 0.7, 0.5};
    double rate = 0;
    for (int k = 1; k <= 3; ++k) {
      const ArmPoint centre{k, 0.5};
      const Eigen::Vector2d v =
          (arm.Position(plus, centre) - arm.Position(minus, centre)) / (2 * h);
      rate += qd[k - 1];
      const double l = arm.length(k);
      expected += 0.5 * masses[k - 1] * v.squaredNorm() +
                  0.5 * masses[k - 1] * l * l / 12 * rate * rate;
    }
    const Eigen::MatrixXd m = dynamics.MassMatrix(arm.Compute(q));
    EXPECT_NEAR(0.5 * qd.dot(m * qd), expected, 1e-8);
    EXPECT_LT((m - m.transpose()).cwiseAbs().maxCoeff(), 1e-15);
    EXPECT_EQ(Eigen::LLT<Eigen::MatrixXd>(m).info(), Eigen::Success);
  }
}

TEST(ArmDynamicsTest, CoriolisAndGravityFollowFromTheLagrangian) {
  // h = Ṁq̇ − ½ ∂(q̇ᵀMq̇)/∂q and g = ∂V/∂q, by finite differences.
  const ArmDynamics dynamics(TestArm(), TestMasses(9.81, 0));
  const PlanarArm& arm = TestArm();
  Random rng(2);
  const double h = 1e-6;
  for (int trial = 0; trial < 10; ++trial) {
    const Eigen::VectorXd q = RandomMatrix(3, 1, &rng) * 3;
    const Eigen::VectorXd qd = RandomMatrix(3, 1, &rng) * 2;
    const Eigen::MatrixXd mdot =
        (dynamics.MassMatrix(arm.Compute(q + h * qd)) -
         dynamics.MassMatrix(arm.Compute(q - h * qd))) /
        (2 * h);
    Eigen::VectorXd expected = mdot * qd;
    Eigen::VectorXd gravity(3);
    const Eigen::VectorXd zero = Eigen::VectorXd::Zero(3);
    for (int j = 0; j < 3; ++j) {
      Eigen::VectorXd plus = q, minus = q;
      plus[j] += h;
      minus[j] -= h;
      const double kinetic_plus =
          qd.dot(dynamics.MassMatrix(arm.Compute(plus)) * qd);
      const double kinetic_minus =
          qd.dot(dynamics.MassMatrix(arm.Compute(minus)) * qd);
      expected[j] -= 0.25 * (kinetic_plus - kinetic_minus) / (2 * h) * 2;
      gravity[j] =
          (dynamics.Energy(plus, zero) - dynamics.Energy(minus, zero)) /
          (2 * h);
    }
    const ArmPose pose = arm.Compute(q);
    EXPECT_LT((dynamics.Coriolis(pose, qd) - expected).cwiseAbs().maxCoeff(),
              1e-7);
    EXPECT_LT((dynamics.Gravity(pose) - gravity).cwiseAbs().maxCoeff(), 1e-7);
  }
}

// Largest energy error while integrating the unactuated, frictionless arm
// for 1 s.
double EnergyError(double h) {
  const ArmDynamics dynamics(TestArm(), TestMasses(9.81, 0));
  Eigen::VectorXd q(3), qd(3);
  q << 0.3, -0.8, 1.1;
  qd << 1.0, -0.5, 0.8;
  const double e0 = dynamics.Energy(q, qd);
  const Eigen::VectorXd tau = Eigen::VectorXd::Zero(3);
  const ArmDynamics::AccelerationFunction free_fall =
      [&](double, const Eigen::VectorXd& a, const Eigen::VectorXd& b) {
        return dynamics.Acceleration(a, b, tau);
      };
  const int steps = static_cast<int>(std::lround(1.0 / h));
  double worst = 0;
  for (int s = 0; s < steps; ++s) {
    ArmDynamics::Rk4Step(free_fall, s * h, h, &q, &qd);
    worst = std::max(worst, std::abs(dynamics.Energy(q, qd) - e0));
  }
  return worst;
}

TEST(ArmDynamicsTest, UnactuatedArmConservesEnergyToFourthOrder) {
  const double e1 = EnergyError(0.01);
  const double e2 = EnergyError(0.005);
  const double e3 = EnergyError(0.0025);
  // RK4: halving h divides the error by 2⁴ = 16.
  EXPECT_GT(e1 / e2, 11.0) << e1 << " " << e2;
  EXPECT_LT(e1 / e2, 22.0) << e1 << " " << e2;
  EXPECT_GT(e2 / e3, 11.0) << e2 << " " << e3;
  EXPECT_LT(e2 / e3, 22.0) << e2 << " " << e3;
  EXPECT_LT(e3, 1e-6);
}

TEST(ArmDynamicsTest, FrictionDissipatesEnergy) {
  const ArmDynamics dynamics(TestArm(), TestMasses(9.81, 0.5));
  Eigen::VectorXd q(3), qd(3);
  q << 0.3, -0.8, 1.1;
  qd << 1.0, -0.5, 0.8;
  const Eigen::VectorXd tau = Eigen::VectorXd::Zero(3);
  const ArmDynamics::AccelerationFunction f =
      [&](double, const Eigen::VectorXd& a, const Eigen::VectorXd& b) {
        return dynamics.Acceleration(a, b, tau);
      };
  double energy = dynamics.Energy(q, qd);
  for (int s = 0; s < 100; ++s) {
    ArmDynamics::Rk4Step(f, s * 0.005, 0.005, &q, &qd);
    const double next = dynamics.Energy(q, qd);
    ASSERT_LT(next, energy);
    energy = next;
  }
}

TEST(ForceCommandTest, SatisfiesTheConstraintAndSeparatesTheNullSpace) {
  Random rng(3);
  for (ForceWeighting weighting :
       {ForceWeighting::kRac, ForceWeighting::kOperationalSpace}) {
    for (int trial = 0; trial < 10; ++trial) {
      const Eigen::MatrixXd b = RandomMatrix(4, 4, &rng);
      const Eigen::MatrixXd m =
          b * b.transpose() + 0.3 * Eigen::MatrixXd::Identity(4, 4);
      const Eigen::VectorXd f = RandomMatrix(4, 1, &rng);
      const Eigen::MatrixXd a = RandomMatrix(2, 4, &rng);
      const Eigen::VectorXd target = RandomMatrix(2, 1, &rng);
      const Eigen::VectorXd policy = RandomMatrix(4, 1, &rng);
      const ForceCommand c = ComputeForceCommand(m, f, a, target, weighting);
      EXPECT_EQ(c.rank, 2);
      const Eigen::MatrixXd minv = m.inverse();
      const Eigen::VectorXd qdd =
          minv * (c.task_torque + c.projection * policy + f);
      EXPECT_LT((a * qdd - target).cwiseAbs().maxCoeff(), 1e-10);
      EXPECT_LT((a * minv * c.projection).cwiseAbs().maxCoeff(), 1e-10);
      const Eigen::MatrixXd& n = c.projection;
      EXPECT_LT((n * n - n).cwiseAbs().maxCoeff(), 1e-10 * n.norm());
      const Eigen::MatrixXd id = Eigen::MatrixXd::Identity(4, 4);
      Eigen::MatrixXd expected;
      if (weighting == ForceWeighting::kRac) {
        const Eigen::MatrixXd pinv =
            a.transpose() * (a * a.transpose()).inverse();
        expected = m * (id - pinv * a) * minv;
      } else {
        expected = id - a.transpose() * (a * minv * a.transpose()).inverse() *
                            a * minv;
      }
      EXPECT_LT((n - expected).cwiseAbs().maxCoeff(), 1e-9);
    }
  }
}

TEST(ForceCommandTest, RankDeficientConstraint) {
  Random rng(4);
  const Eigen::MatrixXd b = RandomMatrix(3, 3, &rng);
  const Eigen::MatrixXd m =
      b * b.transpose() + 0.3 * Eigen::MatrixXd::Identity(3, 3);
  Eigen::MatrixXd a(2, 3);
  a.row(0) = RandomMatrix(1, 3, &rng);
  a.row(1) = 2 * a.row(0);
  const Eigen::VectorXd target = a * RandomMatrix(3, 1, &rng);  // consistent
  const Eigen::VectorXd f = RandomMatrix(3, 1, &rng);
  for (ForceWeighting w :
       {ForceWeighting::kRac, ForceWeighting::kOperationalSpace}) {
    const ForceCommand c = ComputeForceCommand(m, f, a, target, w);
    EXPECT_EQ(c.rank, 1);
    const Eigen::VectorXd qdd = m.inverse() * (c.task_torque + f);
    EXPECT_LT((a * qdd - target).cwiseAbs().maxCoeff(), 1e-10);
    EXPECT_LT((a * m.inverse() * c.projection).cwiseAbs().maxCoeff(), 1e-10);
    EXPECT_NEAR(c.projection.trace(), 2.0, 1e-10);
  }
}

RmrcOptions ForceShared() {
  RmrcOptions o;
  o.trajectories = 4;
  o.steps = 40;
  o.dt = 0.05;
  o.start_low = Eigen::Vector3d(0.2, 0.6, 0.6);
  o.start_high = Eigen::Vector3d(0.8, 1.2, 1.2);
  o.singularity_damping = 0;
  return o;
}

void ExpectForceSamples(const Dataset& data, const ArmDynamics& dynamics,
                        const std::string& constraint) {
  Random rng(0);
  const TaskConstraint c =
      MakeConstraint(constraint, &dynamics.arm(), dynamics.dim(), &rng);
  for (int64_t n = 0; n < data.size(); ++n) {
    const Eigen::MatrixXd p = data.Projection(n);
    const Eigen::VectorXd a = data.a.row(n).transpose();
    ASSERT_LT((p * a - data.u.row(n).transpose()).cwiseAbs().maxCoeff(), 1e-14);
    const Eigen::VectorXd q = data.x.row(n).transpose();
    const ArmPose pose = dynamics.arm().Compute(q);
    Eigen::MatrixXd j;
    c.Jacobian(&dynamics.arm(), &pose, &j);
    const Eigen::MatrixXd minv = dynamics.MassMatrix(pose).inverse();
    ASSERT_LT((j * minv * p).cwiseAbs().maxCoeff(), 1e-10);
    ASSERT_LT((p * p - p).cwiseAbs().maxCoeff(), 1e-10 * p.norm());
  }
}

TEST(ForceControlSimulationTest, HeldTaskStaysPut) {
  const QuadraticPotential policy(Eigen::Vector3d::Zero(),
                                  Eigen::Vector3d::Constant(2.0));
  for (ForceWeighting w :
       {ForceWeighting::kRac, ForceWeighting::kOperationalSpace}) {
    RmrcOptions o = ForceShared();
    o.schedule.constraints = {"hand"};
    ForceControlOptions f;
    f.weighting = w;
    f.mass_model = TestMasses(9.81, 0.5);
    ForceTrace trace;
    const Dataset data = SimulateForceControl(TestArm(), policy, o, f, &trace);
    ExpectForceSamples(data, ArmDynamics(TestArm(), f.mass_model), "hand");
    double moved = 0;
    for (int64_t n = 0; n < data.size(); ++n) {
      ASSERT_LT(trace.task_error[n], 1e-6);
      ASSERT_LT(trace.constraint_residual[n], 1e-9);
      moved = std::max(moved, trace.qdot.row(n).norm());
    }
    EXPECT_GT(moved, 0.1);  // the null-space policy moved the arm
  }
}

TEST(ForceControlSimulationTest, TrackingConvergesToTheMovingTarget) {
  const QuadraticPotential policy(Eigen::Vector3d::Zero(),
                                  Eigen::Vector3d::Ones());
  RmrcOptions o = ForceShared();
  o.schedule.constraints = {"hand"};
  o.tracking = true;
  o.target_speed = 0.2;
  ForceControlOptions f;
  f.mass_model = TestMasses(0, 1.0);
  ForceTrace trace;
  const Dataset data = SimulateForceControl(TestArm(), policy, o, f, &trace);
  ExpectForceSamples(data, ArmDynamics(TestArm(), f.mass_model), "hand");
  // Starting at rest behind a target moving at 0.2, the critically damped
  // task error (K_p = 25, K_d = 10) peaks near 0.2/(5e) ≈ 0.015 and decays.
  double peak = 0;
  for (int64_t n = 0; n < data.size(); ++n) {
    peak = std::max(peak, trace.task_error[n]);
    ASSERT_LT(trace.constraint_residual[n], 1e-9);
    if (n % o.steps == o.steps - 1) {
      ASSERT_LT(trace.task_error[n], 1e-3);
    }
  }
  EXPECT_GT(peak, 0.005);
  EXPECT_LT(peak, 0.02);
}

TEST(ForceControlSimulationTest, SwitchingSevenLinkArmStaysFinite) {
  GenerateSpec spec;
  spec.link_lengths.assign(7, 0.5);
  spec.control = ControlKind::kForce;
  spec.policy.kind = PolicyKind::kSinusoidal;
  spec.rmrc.trajectories = 5;
  spec.rmrc.schedule.kind = ScheduleKind::kSwitching;
  spec.rmrc.tracking = true;
  const Dataset data = GenerateFromSpec(spec);
  EXPECT_EQ(data.size(), 5 * 40);
  data.Validate();
}

TEST(ForceControlSimulationTest, InvalidOptions) {
  const QuadraticPotential policy(Eigen::Vector3d::Zero(),
                                  Eigen::Vector3d::Ones());
  RmrcOptions o = ForceShared();
  ForceControlOptions f;
  f.substeps = 0;
  EXPECT_THROW(SimulateForceControl(TestArm(), policy, o, f), InputError);
  f = ForceControlOptions();
  f.mass_model.masses = {1.0, 2.0};
  EXPECT_THROW(SimulateForceControl(TestArm(), policy, o, f), InputError);
  f.mass_model.masses = {1.0, -2.0, 1.0};
  EXPECT_THROW(SimulateForceControl(TestArm(), policy, o, f), InputError);
  EXPECT_THROW(ParseForceWeighting("lqr"), InputError);
}

}  // namespace
}  // namespace nullspace

namespace nullspace {
namespace {

TEST(ArmDynamicsTest, OnePassTermsMatchTheSeparateOnes) {
  const ArmDynamics dynamics(TestArm(), TestMasses(9.81, 0.3));
  Random rng(6);
  const Eigen::VectorXd q = RandomMatrix(3, 1, &rng) * 3;
  const Eigen::VectorXd qd = RandomMatrix(3, 1, &rng) * 2;
  const ArmPose pose = TestArm().Compute(q);
  Eigen::MatrixXd mass;
  Eigen::VectorXd passive;
  dynamics.MassAndPassiveForces(pose, qd, &mass, &passive);
  EXPECT_LT((mass - dynamics.MassMatrix(pose)).cwiseAbs().maxCoeff(), 1e-14);
  EXPECT_LT((passive - dynamics.PassiveForces(pose, qd)).cwiseAbs().maxCoeff(),
            1e-13);
}

}  // namespace
}  // namespace nullspace
