// Replays on a URDF robot (datasets/robot/robot_replay.h, `simulate
// --robot`): the tip stays on its minimum-jerk line in velocity and in force
// control whatever the null-space policy does, the policy changes the joint
// motion, the two replays of the same policy agree where the policy is
// zero, and `simulate` writes both controllers' replays and metrics.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>

#include "tests/robot/robot_test_util.h"
#include "tests/test_util.h"
#include <nullspace/base/error.h>
#include <nullspace/datasets/robot/robot_replay.h>
#include <nullspace/datasets/simulation/generate_spec.h>

namespace nullspace {
namespace {

using test::ShippedRobot;

// A start away from the middle of the ranges (where the iiwa stands
// straight up, a singularity of the hand) and from the limits.
Eigen::VectorXd Start(const RobotModel& robot) {
  Eigen::VectorXd offset(7);
  offset << 0.3, 0.5, -0.3, -0.6, 0.3, 0.8, 0.2;
  return robot.MidConfiguration() + offset;
}

// The quadratic potential's gradient policy a = −(q − c), c away from the
// start, so that it acts.
JointPolicy Quadratic(const RobotModel& robot) {
  const Eigen::VectorXd centre =
      Start(robot) + Eigen::VectorXd::Constant(robot.dof(), 0.3);
  return [centre](const Eigen::VectorXd& q) {
    return Eigen::VectorXd(-(q - centre));
  };
}

JointPolicy Zero(int dof) {
  return [dof](const Eigen::VectorXd&) {
    return Eigen::VectorXd(Eigen::VectorXd::Zero(dof));
  };
}

double MaxJointDifference(const RobotReplay& a, const RobotReplay& b) {
  return (a.q - b.q).rowwise().norm().maxCoeff();
}

TEST(RobotReplay, TipFollowsTheLineInVelocityAndForceControl) {
  for (const std::string file : {"panda.urdf", "iiwa14.urdf"}) {
    const RobotModel robot = RobotModel::FromUrdfFile(ShippedRobot(file));
    RobotReplayOptions options;
    options.start = Start(robot);
    options.duration = 1.0;
    options.time_step = 0.01;
    for (const ForceWeighting weighting :
         {ForceWeighting::kRac, ForceWeighting::kOperationalSpace}) {
      options.weighting = weighting;
      const RobotReplay force =
          ReplayForceOnRobot(robot, Quadratic(robot), options);
      const RobotReplay still = ReplayForceOnRobot(robot, Zero(7), options);
      ASSERT_EQ(force.t.size(), 101);
      // The feed-forward p̈* and J̇q̇ make the tracking exact up to RK4's
      // error: a wrong term leaves an error of order p̈*/K_p ≈ 1e-3 m.
      EXPECT_LT(force.task_error.maxCoeff(), 1e-6)
          << file << " " << ForceWeightingName(weighting);
      EXPECT_LT(still.task_error.maxCoeff(), 1e-6) << file;
      // The tip ends where the line does.
      const Eigen::Vector3d end = force.target.bottomRows(1).transpose();
      const Eigen::Vector3d begin = force.target.topRows(1).transpose();
      EXPECT_LT((end - begin - options.hand_move).norm(), 1e-12);
      // The null-space torque moves the joints.
      EXPECT_GT(MaxJointDifference(force, still), 1e-2) << file;
    }
    const RobotReplay rmrc = ReplayOnRobot(robot, Quadratic(robot), options);
    const RobotReplay rmrc_still = ReplayOnRobot(robot, Zero(7), options);
    EXPECT_LT(rmrc.task_error.maxCoeff(), 1e-6) << file;
    EXPECT_GT(MaxJointDifference(rmrc, rmrc_still), 1e-2) << file;
  }
}

TEST(RobotReplay, ForceControlWithoutMotionOrPolicyStaysAtRest) {
  // No task motion, no policy, no gravity: the arm must not move at all.
  const RobotModel robot = RobotModel::FromUrdfFile(ShippedRobot("panda.urdf"));
  RobotReplayOptions options;
  options.hand_move.setZero();
  options.duration = 0.5;
  const RobotReplay replay = ReplayForceOnRobot(robot, Zero(7), options);
  for (Eigen::Index k = 0; k < replay.q.rows(); ++k) {
    EXPECT_LT((replay.q.row(k) - replay.q.row(0)).norm(), 1e-12);
  }
  // With gravity the controller holds the tip but the null space sags.
  options.gravity = 9.81;
  const RobotReplay sagging = ReplayForceOnRobot(robot, Zero(7), options);
  EXPECT_LT(sagging.task_error.maxCoeff(), 1e-5);
  EXPECT_GT((sagging.q.bottomRows(1) - sagging.q.topRows(1)).norm(), 1e-3);
}

TEST(RobotReplay, BadOptionsAndMasslessRobots) {
  const RobotModel robot = RobotModel::FromUrdfFile(ShippedRobot("panda.urdf"));
  RobotReplayOptions options;
  options.stiffness = -1;
  EXPECT_THROW(ReplayForceOnRobot(robot, Zero(7), options), InputError);
  options = {};
  options.start = Eigen::VectorXd::Zero(3);
  EXPECT_THROW(ReplayForceOnRobot(robot, Zero(7), options), InputError);
  options = {};
  const auto bad = [](const Eigen::VectorXd& q) {
    return Eigen::VectorXd(Eigen::VectorXd::Constant(q.size(), NAN));
  };
  EXPECT_THROW(ReplayForceOnRobot(robot, bad, options), InputError);
  const RobotModel massless = RobotModel::FromUrdfString(
      R"(<robot name="two">
  <link name="base"/><link name="a"/><link name="b"/>
  <joint name="j1" type="continuous"><parent link="base"/><child link="a"/>
    <axis xyz="0 0 1"/></joint>
  <joint name="j2" type="continuous"><parent link="a"/><child link="b"/>
    <origin xyz="1 0 0"/><axis xyz="0 0 1"/></joint>
</robot>)",
      "massless.urdf");
  try {
    ReplayForceOnRobot(massless, Zero(2), {});
    ADD_FAILURE() << "no error";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("massless.urdf"), std::string::npos);
  }
}

// simulate --robot end to end: a quickly fitted Panda model, both
// controllers' replays and metrics.
TEST(RobotReplay, SimulateWritesRmrcAndForceReplays) {
  const std::string dir = test::TempDir();
  std::ofstream(dir + "/spec.yaml")
      << "robot: {urdf: " << ShippedRobot("panda.urdf")
      << "}\nseed: 1\ntrajectories: 10\nsteps: 10\n"
         "constraints: {pool: [hand, 'link:panda_link4', none]}\n";
  ASSERT_EQ(test::RunApp("generate --spec " + dir + "/spec.yaml --output " +
                         dir + "/train.csv")
                .status,
            0);
  std::ofstream(dir + "/problem.yaml")
      << "data: train.csv\nmethod: potential\nprojection: robot\n"
         "robot: {urdf: "
      << ShippedRobot("panda.urdf")
      << "}\nconstraints: [hand, 'link:panda_link4', none]\n"
         "model: {centres: 20, width: 2.0, regularization: 1e-8}\n"
         "output: model.json\n";
  const auto solve = test::RunApp("solve " + dir + "/problem.yaml");
  ASSERT_EQ(solve.status, 0) << solve.err;
  const auto run =
      test::RunApp("simulate --model " + dir + "/model.json --output " + dir +
                   "/sim --grid_points 0 --duration 0.5 --start "
                   "0.3,0.2,0.1,-1.5,0.2,1.8,0.5");
  ASSERT_EQ(run.status, 0) << run.err;
  EXPECT_TRUE(test::FileExists(dir + "/sim/rmrc.csv"));
  EXPECT_TRUE(test::FileExists(dir + "/sim/force.csv"));
  for (const std::string key :
       {"rmrc_max_task_error_learnt", "force_max_task_error_learnt",
        "force_max_joint_difference", "force_policy_effect_max"}) {
    EXPECT_NE(run.out.find(key), std::string::npos) << key << "\n" << run.out;
  }
  EXPECT_NE(run.out.find("rmrc_task_met 1"), std::string::npos) << run.out;
  EXPECT_NE(run.out.find("force_task_met 1"), std::string::npos) << run.out;
  // An explicit force task on a robot without inertias: one error line.
  const std::string massless = test::WriteTempFile("massless.urdf", R"(
<robot name="seven">
  <link name="l0"/><link name="l1"/><link name="l2"/><link name="l3"/>
  <link name="l4"/><link name="l5"/><link name="l6"/><link name="l7"/>
  <joint name="j1" type="revolute"><parent link="l0"/><child link="l1"/>
    <axis xyz="0 0 1"/><limit lower="-3" upper="3" effort="1" velocity="1"/></joint>
  <joint name="j2" type="revolute"><parent link="l1"/><child link="l2"/>
    <origin xyz="0 0 0.3"/><axis xyz="0 1 0"/><limit lower="-3" upper="3" effort="1" velocity="1"/></joint>
  <joint name="j3" type="revolute"><parent link="l2"/><child link="l3"/>
    <origin xyz="0 0 0.3"/><axis xyz="0 0 1"/><limit lower="-3" upper="3" effort="1" velocity="1"/></joint>
  <joint name="j4" type="revolute"><parent link="l3"/><child link="l4"/>
    <origin xyz="0 0 0.3"/><axis xyz="0 1 0"/><limit lower="-3" upper="3" effort="1" velocity="1"/></joint>
  <joint name="j5" type="revolute"><parent link="l4"/><child link="l5"/>
    <origin xyz="0 0 0.3"/><axis xyz="0 0 1"/><limit lower="-3" upper="3" effort="1" velocity="1"/></joint>
  <joint name="j6" type="revolute"><parent link="l5"/><child link="l6"/>
    <origin xyz="0 0 0.3"/><axis xyz="0 1 0"/><limit lower="-3" upper="3" effort="1" velocity="1"/></joint>
  <joint name="j7" type="revolute"><parent link="l6"/><child link="l7"/>
    <origin xyz="0 0 0.3"/><axis xyz="0 0 1"/><limit lower="-3" upper="3" effort="1" velocity="1"/></joint>
</robot>)");
  const auto refused =
      test::RunApp("simulate --model " + dir + "/model.json --robot " +
                   massless + " --tasks force --output " + dir + "/sim2");
  EXPECT_EQ(refused.status, 1);
  EXPECT_EQ(refused.err.rfind("error: ", 0), 0u) << refused.err;
  EXPECT_NE(refused.err.find("massless.urdf"), std::string::npos)
      << refused.err;
  EXPECT_FALSE(test::FileExists(dir + "/sim2/force.csv"));
  // Outputs are checked before the work, as on the planar arm: a symbolic
  // link in the folder is refused, and the file it points to is untouched.
  std::filesystem::create_directories(dir + "/sim3");
  std::filesystem::create_symlink(dir + "/train.csv", dir + "/sim3/rmrc.csv");
  const std::string train = test::ReadFile(dir + "/train.csv");
  const auto linked =
      test::RunApp("simulate --model " + dir + "/model.json --output " + dir +
                   "/sim3 --grid_points 0 --duration 0.5 --start "
                   "0.3,0.2,0.1,-1.5,0.2,1.8,0.5");
  EXPECT_EQ(linked.status, 1) << linked.err;
  EXPECT_NE(linked.err.find("sim3/rmrc.csv"), std::string::npos) << linked.err;
  EXPECT_EQ(test::ReadFile(dir + "/train.csv"), train);
  EXPECT_FALSE(test::FileExists(dir + "/sim3/force.csv"));
  // A run that fails leaves no folder it made behind.
  const auto failed =
      test::RunApp("simulate --model " + dir + "/model.json --output " + dir +
                   "/sim4 --robot_grid_joints 1,1");
  EXPECT_EQ(failed.status, 1) << failed.err;
  EXPECT_FALSE(std::filesystem::exists(dir + "/sim4"));
}

}  // namespace
}  // namespace nullspace
