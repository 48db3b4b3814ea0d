// Robot task constraints: names, the planar URDF against the built-in
// planar arm, and N's invariants on every shipped robot.
#include <gtest/gtest.h>

#include "tests/robot/robot_test_util.h"
#include <nullspace/base/error.h>
#include <nullspace/base/random.h>
#include <nullspace/datasets/robot/robot_constraint.h>
#include <nullspace/datasets/simulation/null_space_projection.h>
#include <nullspace/datasets/simulation/planar_arm.h>
#include <nullspace/datasets/simulation/task_constraint.h>

namespace nullspace {
namespace {

using test::RandomConfiguration;
using test::ShippedRobot;
using test::ShippedRobots;

TEST(RobotConstraint, NamesGiveTheirRows) {
  const RobotModel robot = RobotModel::FromUrdfFile(ShippedRobot("panda.urdf"));
  const Eigen::VectorXd q = robot.MidConfiguration();
  Eigen::MatrixXd full, j;
  robot.Jacobian(q, robot.tip_index(), &full);
  struct Case {
    const char* name;
    std::vector<int> rows;
  };
  for (const Case& c : std::vector<Case>{{"hand", {0, 1, 2}},
                                         {"hand_x", {0}},
                                         {"hand_y", {1}},
                                         {"hand_z", {2}},
                                         {"hand_orientation", {3, 4, 5}},
                                         {"hand_pose", {0, 1, 2, 3, 4, 5}},
                                         {"none", {}},
                                         {"hand_z+none+hand_x", {2, 0}}}) {
    const RobotConstraint constraint = RobotConstraint::Parse(c.name, robot);
    ASSERT_EQ(constraint.rows(), static_cast<int>(c.rows.size())) << c.name;
    constraint.Jacobian(robot, q, &j);
    for (size_t r = 0; r < c.rows.size(); ++r) {
      EXPECT_EQ(j.row(r), full.row(c.rows[r])) << c.name;
    }
  }
  // link:NAME and unions.
  Eigen::MatrixXd link4;
  robot.Jacobian(q, robot.LinkIndex("panda_link4"), &link4);
  const RobotConstraint both =
      RobotConstraint::Parse("hand+link:panda_link4", robot);
  both.Jacobian(robot, q, &j);
  ASSERT_EQ(j.rows(), 6);
  EXPECT_EQ(j.topRows(3), full.topRows(3));
  EXPECT_EQ(j.bottomRows(3), link4.topRows(3));
  EXPECT_EQ(RobotProjection(robot, RobotConstraint::Parse("none", robot), q),
            Eigen::MatrixXd::Identity(7, 7));
}

TEST(RobotConstraint, UnknownNamesAndLinksAreInputErrors) {
  const RobotModel robot = RobotModel::FromUrdfFile(ShippedRobot("panda.urdf"));
  for (const char* name :
       {"elbow", "hand+", "link:", "link:panda_hand", "HAND", "hand+wrist"}) {
    try {
      RobotConstraint::Parse(name, robot);
      FAIL() << name;
    } catch (const InputError& e) {
      const std::string message = e.what();
      EXPECT_EQ(message.rfind(robot.source() + ": ", 0), 0u) << message;
      EXPECT_NE(message.find(name), std::string::npos) << message;
    }
  }
}

// The URDF of the seed's three-link arm gives the built-in arm's N (hand,
// wrist, elbow, hand orientation, their unions; W = I and W ≠ I).
TEST(RobotConstraint, PlanarUrdfGivesTheBuiltInArmsProjection) {
  const RobotModel robot =
      RobotModel::FromUrdfFile(ShippedRobot("planar3.urdf"));
  const PlanarArm arm({1.0, 1.0, 1.0});
  const std::vector<std::pair<std::string, std::string>> pairs = {
      {"hand", "hand"},
      {"wrist", "link:link3"},
      {"elbow", "link:link2"},
      {"hand_x", "hand_x"},
      {"hand_y", "hand_y"},
      {"hand_orientation", "hand_orientation"},
      {"hand_pose", "hand_pose"},
      {"elbow+hand_orientation", "link:link2+hand_orientation"},
      {"none", "none"}};
  Random rng(3);
  Eigen::MatrixXd w = rng.NormalVector(9).reshaped(3, 3);
  w = w * w.transpose() + Eigen::MatrixXd::Identity(3, 3);
  double worst = 0;
  for (int trial = 0; trial < 50; ++trial) {
    const Eigen::VectorXd q = RandomConfiguration(robot, &rng);
    const ArmPose pose = arm.Compute(q);
    for (const auto& [planar_name, robot_name] : pairs) {
      const TaskConstraint planar = MakeConstraint(planar_name, &arm, 3, &rng);
      Eigen::MatrixXd j;
      planar.Jacobian(&arm, &pose, &j);
      const RobotConstraint c = RobotConstraint::Parse(robot_name, robot);
      for (const bool weighted : {false, true}) {
        NullSpaceProjection p;
        if (weighted) {
          p.ComputeWeighted(j, w);
        } else {
          p.Compute(j);
        }
        const Eigen::MatrixXd n =
            RobotProjection(robot, c, q, weighted ? w : Eigen::MatrixXd());
        const double error = (n - p.projection()).cwiseAbs().maxCoeff();
        worst = std::max(worst, error);
        EXPECT_LT(error, 1e-12) << planar_name << (weighted ? " (W)" : "");
      }
    }
  }
  RecordProperty("worst_difference", std::to_string(worst));
}

TEST(RobotConstraint, ProjectionAnnihilatesTheTaskAndIsIdempotent) {
  for (const std::string& path : ShippedRobots()) {
    const RobotModel robot = RobotModel::FromUrdfFile(path);
    const std::string middle =
        "link:" + robot.links()[robot.links().size() / 2];
    Random rng(5);
    Eigen::MatrixXd w = rng.NormalVector(robot.dof() * robot.dof())
                            .reshaped(robot.dof(), robot.dof());
    w = w * w.transpose() + Eigen::MatrixXd::Identity(robot.dof(), robot.dof());
    for (const std::string& name :
         {std::string("hand"), std::string("hand_z"),
          std::string("hand_orientation"), std::string("hand_pose"), middle,
          "hand_x+" + middle}) {
      const RobotConstraint c = RobotConstraint::Parse(name, robot);
      for (int trial = 0; trial < 20; ++trial) {
        const Eigen::VectorXd q = RandomConfiguration(robot, &rng);
        Eigen::MatrixXd j;
        c.Jacobian(robot, q, &j);
        for (const bool weighted : {false, true}) {
          const Eigen::MatrixXd n =
              RobotProjection(robot, c, q, weighted ? w : Eigen::MatrixXd());
          EXPECT_LT((j * n).cwiseAbs().maxCoeff(), 1e-10) << path << name;
          EXPECT_LT((n * n - n).cwiseAbs().maxCoeff(), 1e-10) << path << name;
          if (!weighted) {
            EXPECT_LT((n - n.transpose()).cwiseAbs().maxCoeff(), 1e-12);
          }
        }
      }
    }
  }
}

TEST(RobotConstraint, BiasIsTheTaskAccelerationAtZeroJointAcceleration) {
  const RobotModel robot =
      RobotModel::FromUrdfFile(ShippedRobot("iiwa14.urdf"));
  const RobotConstraint c =
      RobotConstraint::Parse("hand+hand_orientation", robot);
  Random rng(6);
  const Eigen::VectorXd q = RandomConfiguration(robot, &rng);
  const Eigen::VectorXd qdot = rng.NormalVector(7);
  // r(q(t)) for q(t) = q + t q̇: r̈(0) = J̇q̇ on the position rows.
  const double h = 1e-4;
  Eigen::VectorXd rp, r0, rm, bias;
  c.Position(robot, q + h * qdot, &rp);
  c.Position(robot, q, &r0);
  c.Position(robot, q - h * qdot, &rm);
  c.Bias(robot, q, qdot, &bias);
  const Eigen::VectorXd numeric = (rp - 2 * r0 + rm) / (h * h);
  EXPECT_LT((bias.head(3) - numeric.head(3)).cwiseAbs().maxCoeff(), 1e-5);
}

}  // namespace
}  // namespace nullspace
