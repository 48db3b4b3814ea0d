// The URDF robot model: forward kinematics against the manufacturers' DH
// tables, Jacobians and J̇q̇ against finite differences, the conversion
// against kdl_parser (the ROS reference), and every bad input.
#include <gtest/gtest.h>

#include <Eigen/Eigenvalues>
#include <Eigen/Geometry>
#include <cmath>
#include <kdl/chain.hpp>
#include <kdl/chaindynparam.hpp>
#include <kdl/chainfksolverpos_recursive.hpp>
#include <kdl/chainjnttojacsolver.hpp>
#include <kdl/tree.hpp>
#include <kdl_parser/kdl_parser.hpp>

#include "tests/robot/robot_test_util.h"
#include "tests/test_util.h"
#include <nullspace/base/error.h>
#include <nullspace/base/random.h>
#include <nullspace/datasets/robot/robot_model.h>

namespace nullspace {
namespace {

using test::RandomConfiguration;
using test::ShippedRobot;
using test::ShippedRobots;

Eigen::Matrix4d RotX(double a) {
  Eigen::Matrix4d t = Eigen::Matrix4d::Identity();
  t.block<3, 3>(0, 0) = Eigen::AngleAxisd(a, Eigen::Vector3d::UnitX()).matrix();
  return t;
}
Eigen::Matrix4d RotZ(double a) {
  Eigen::Matrix4d t = Eigen::Matrix4d::Identity();
  t.block<3, 3>(0, 0) = Eigen::AngleAxisd(a, Eigen::Vector3d::UnitZ()).matrix();
  return t;
}
Eigen::Matrix4d Trans(double x, double y, double z) {
  Eigen::Matrix4d t = Eigen::Matrix4d::Identity();
  t.block<3, 1>(0, 3) = Eigen::Vector3d(x, y, z);
  return t;
}

// Modified (Craig) DH: T_i = RotX(α_{i−1}) TransX(a_{i−1}) RotZ(θ_i)
// TransZ(d_i); frame i after joint i, then the flange TransZ(d_flange).
std::vector<Eigen::Matrix4d> ModifiedDh(const std::vector<double>& a,
                                        const std::vector<double>& d,
                                        const std::vector<double>& alpha,
                                        double flange,
                                        const Eigen::VectorXd& q) {
  std::vector<Eigen::Matrix4d> frames;
  Eigen::Matrix4d t = Eigen::Matrix4d::Identity();
  for (size_t i = 0; i < a.size(); ++i) {
    t = t * RotX(alpha[i]) * Trans(a[i], 0, 0) * RotZ(q[i]) * Trans(0, 0, d[i]);
    frames.push_back(t);
  }
  frames.push_back(t * Trans(0, 0, flange));
  return frames;
}

Eigen::Matrix4d Pose(const RobotModel& robot, const Eigen::VectorXd& q,
                     int link) {
  Eigen::Vector3d p;
  Eigen::Matrix3d r;
  robot.LinkPose(q, link, &p, &r);
  Eigen::Matrix4d t = Eigen::Matrix4d::Identity();
  t.block<3, 3>(0, 0) = r;
  t.block<3, 1>(0, 3) = p;
  return t;
}

TEST(RobotModel, PandaEqualsFrankasModifiedDhTable) {
  const RobotModel robot = RobotModel::FromUrdfFile(ShippedRobot("panda.urdf"));
  ASSERT_EQ(robot.dof(), 7);
  EXPECT_EQ(robot.base(), "panda_link0");
  EXPECT_EQ(robot.tip(), "panda_link8");
  const double h = M_PI / 2;
  Random rng(7);
  for (int trial = 0; trial < 50; ++trial) {
    const Eigen::VectorXd q = RandomConfiguration(robot, &rng);
    const auto dh = ModifiedDh({0, 0, 0, 0.0825, -0.0825, 0, 0.088},
                               {0.333, 0, 0.316, 0, 0.384, 0, 0},
                               {0, -h, h, h, -h, h, h}, 0.107, q);
    // Every link frame panda_link1…7 is DH frame 1…7; panda_link8 the flange.
    for (int link = 1; link <= 8; ++link) {
      EXPECT_LT((Pose(robot, q, link) - dh[link - 1]).cwiseAbs().maxCoeff(),
                1e-9)
          << "link " << robot.links()[link];
    }
  }
}

TEST(RobotModel, Iiwa14EqualsKukasDhTable) {
  const RobotModel robot =
      RobotModel::FromUrdfFile(ShippedRobot("iiwa14.urdf"));
  ASSERT_EQ(robot.dof(), 7);
  EXPECT_EQ(robot.tip(), "iiwa_link_ee");
  const double h = M_PI / 2;
  Random rng(8);
  for (int trial = 0; trial < 50; ++trial) {
    const Eigen::VectorXd q = RandomConfiguration(robot, &rng);
    // KUKA's table: d = 0.36, 0, 0.42, 0, 0.4, 0, 0.126, a = 0 (the last d
    // reaches the flange), in the modified convention; the URDF's
    // iiwa_link_7 sits 0.045 before the flange.
    const auto dh =
        ModifiedDh({0, 0, 0, 0, 0, 0, 0}, {0.36, 0, 0.42, 0, 0.4, 0, 0.126},
                   {0, -h, h, h, -h, -h, h}, 0, q);
    EXPECT_LT((Pose(robot, q, robot.tip_index()) - dh[7]).cwiseAbs().maxCoeff(),
              1e-9);
    // The joints' centres: joint 2 at d1, joint 4 at d1 + d3, 6 at d1+d3+d5.
    for (int k : {2, 4, 6}) {
      const Eigen::Vector3d urdf = Pose(robot, q, k).block<3, 1>(0, 3);
      const Eigen::Vector3d table = dh[k - 1].block<3, 1>(0, 3);
      EXPECT_LT((urdf - table).norm(), 1e-9) << "link " << k;
    }
  }
}

TEST(RobotModel, JointLimitsAndNames) {
  const RobotModel robot = RobotModel::FromUrdfFile(ShippedRobot("panda.urdf"));
  EXPECT_EQ(robot.joints()[3].name, "panda_joint4");
  EXPECT_DOUBLE_EQ(robot.joints()[3].lower, -3.0718);
  EXPECT_DOUBLE_EQ(robot.joints()[3].upper, -0.0698);
  EXPECT_DOUBLE_EQ(robot.joints()[5].upper, 3.7525);
  EXPECT_DOUBLE_EQ(robot.joints()[6].velocity, 2.61);
  EXPECT_EQ(robot.links().size(), 9u);
  EXPECT_EQ(robot.LinkIndex("panda_link4"), 4);
  EXPECT_EQ(robot.LinkIndex("nothing"), -1);
  const RobotModel planar =
      RobotModel::FromUrdfFile(ShippedRobot("planar3.urdf"));
  EXPECT_EQ(planar.joints()[0].type, RobotJoint::kContinuous);
  EXPECT_TRUE(std::isinf(planar.joints()[0].lower));
}

// Central differences of the link pose: linear rows from the position, the
// angular rows from R(q + h e_i) R(q − h e_i)ᵀ ≈ exp(2h [ω_i]×).
Eigen::MatrixXd NumericJacobian(const RobotModel& robot,
                                const Eigen::VectorXd& q, int link) {
  const double h = 1e-6;
  Eigen::MatrixXd j(6, robot.dof());
  for (int i = 0; i < robot.dof(); ++i) {
    Eigen::VectorXd plus = q, minus = q;
    plus[i] += h;
    minus[i] -= h;
    Eigen::Vector3d pp, pm;
    Eigen::Matrix3d rp, rm;
    robot.LinkPose(plus, link, &pp, &rp);
    robot.LinkPose(minus, link, &pm, &rm);
    j.block<3, 1>(0, i) = (pp - pm) / (2 * h);
    const Eigen::AngleAxisd turn(rp * rm.transpose());
    j.block<3, 1>(3, i) = turn.angle() * turn.axis() / (2 * h);
  }
  return j;
}

TEST(RobotModel, JacobiansEqualCentralDifferencesForEveryShippedRobot) {
  for (const std::string& path : ShippedRobots()) {
    const RobotModel robot = RobotModel::FromUrdfFile(path);
    Random rng(11);
    for (int trial = 0; trial < 20; ++trial) {
      const Eigen::VectorXd q = RandomConfiguration(robot, &rng);
      for (int link = 1; link <= robot.tip_index(); ++link) {
        Eigen::MatrixXd j;
        robot.Jacobian(q, link, &j);
        ASSERT_EQ(j.rows(), 6);
        ASSERT_EQ(j.cols(), robot.dof());
        EXPECT_LT((j - NumericJacobian(robot, q, link)).cwiseAbs().maxCoeff(),
                  1e-7)
            << path << " link " << robot.links()[link];
      }
    }
  }
}

TEST(RobotModel, JacobianDotTimesVelocityEqualsCentralDifferences) {
  for (const std::string& path : ShippedRobots()) {
    const RobotModel robot = RobotModel::FromUrdfFile(path);
    Random rng(12);
    for (int trial = 0; trial < 10; ++trial) {
      const Eigen::VectorXd q = RandomConfiguration(robot, &rng);
      const Eigen::VectorXd qdot = rng.NormalVector(robot.dof());
      const double h = 1e-6;
      Eigen::MatrixXd jp, jm;
      robot.Jacobian(q + h * qdot, robot.tip_index(), &jp);
      robot.Jacobian(q - h * qdot, robot.tip_index(), &jm);
      const Eigen::VectorXd numeric = (jp - jm) / (2 * h) * qdot;
      const Eigen::VectorXd bias =
          robot.JacobianDotTimesVelocity(q, qdot, robot.tip_index());
      EXPECT_LT((bias - numeric).cwiseAbs().maxCoeff(), 1e-6) << path;
    }
  }
}

// The library converts URDF → KDL itself; kdl_parser (ROS's converter) must
// give the same chain: poses, Jacobians and the dynamics.
TEST(RobotModel, ConversionEqualsKdlParser) {
  for (const std::string& path : ShippedRobots()) {
    const RobotModel robot = RobotModel::FromUrdfFile(path);
    KDL::Tree tree;
    ASSERT_TRUE(kdl_parser::treeFromFile(path, tree)) << path;
    KDL::Chain chain;
    ASSERT_TRUE(tree.getChain(robot.base(), robot.tip(), chain));
    ASSERT_EQ(static_cast<int>(chain.getNrOfJoints()), robot.dof());
    KDL::ChainFkSolverPos_recursive fk(chain);
    KDL::ChainJntToJacSolver jac_solver(chain);
    KDL::ChainDynParam dyn(chain, KDL::Vector(0, 0, -9.81));
    Random rng(13);
    for (int trial = 0; trial < 10; ++trial) {
      const Eigen::VectorXd q = RandomConfiguration(robot, &rng);
      KDL::JntArray kq(robot.dof());
      kq.data = q;
      KDL::Frame frame;
      fk.JntToCart(kq, frame);
      const Eigen::Matrix4d pose = Pose(robot, q, robot.tip_index());
      for (int r = 0; r < 3; ++r) {
        EXPECT_NEAR(pose(r, 3), frame.p(r), 1e-12);
        for (int c = 0; c < 3; ++c)
          EXPECT_NEAR(pose(r, c), frame.M(r, c), 1e-12);
      }
      KDL::Jacobian kj(robot.dof());
      jac_solver.JntToJac(kq, kj);
      Eigen::MatrixXd j;
      robot.Jacobian(q, robot.tip_index(), &j);
      EXPECT_LT((j - kj.data).cwiseAbs().maxCoeff(), 1e-12);
      if (robot.has_inertia()) {
        KDL::JntSpaceInertiaMatrix m(robot.dof());
        dyn.JntToMass(kq, m);
        EXPECT_LT((robot.MassMatrix(q) - m.data).cwiseAbs().maxCoeff(), 1e-10)
            << path;
        KDL::JntArray g(robot.dof());
        dyn.JntToGravity(kq, g);
        EXPECT_LT((robot.GravityForces(q) - g.data).cwiseAbs().maxCoeff(),
                  1e-9);
      }
    }
  }
}

TEST(RobotModel, DynamicsAreConsistent) {
  const RobotModel robot =
      RobotModel::FromUrdfFile(ShippedRobot("iiwa14.urdf"));
  ASSERT_TRUE(robot.has_inertia());
  Random rng(14);
  const Eigen::VectorXd q = RandomConfiguration(robot, &rng);
  const Eigen::MatrixXd m = robot.MassMatrix(q);
  EXPECT_LT((m - m.transpose()).cwiseAbs().maxCoeff(), 1e-12);
  EXPECT_GT(Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd>(m)
                .eigenvalues()
                .minCoeff(),
            0);
  // Kinetic energy ½ q̇ᵀ M q̇ changes at the rate q̇ᵀ(Ṁ/2) q̇ = q̇ᵀ C q̇ only
  // through C's energy part: q̇ᵀ(Ṁ − 2C)q̇ = 0, i.e. q̇ᵀ C q̇ = ½ q̇ᵀ Ṁ q̇.
  const Eigen::VectorXd qdot = rng.NormalVector(robot.dof());
  const double h = 1e-6;
  const Eigen::MatrixXd mdot =
      (robot.MassMatrix(q + h * qdot) - robot.MassMatrix(q - h * qdot)) /
      (2 * h);
  EXPECT_NEAR(qdot.dot(robot.CoriolisForces(q, qdot)),
              0.5 * qdot.dot(mdot * qdot), 1e-6);
  // No inertias: the dynamics are an input error.
  const RobotModel bare = RobotModel::FromUrdfString(
      "<robot name='r'><link name='a'/><link name='b'/>"
      "<joint name='j' type='continuous'><parent link='a'/><child link='b'/>"
      "<axis xyz='0 0 1'/></joint></robot>",
      "bare.urdf");
  EXPECT_FALSE(bare.has_inertia());
  EXPECT_THROW(bare.MassMatrix(Eigen::VectorXd::Zero(1)), InputError);
}

TEST(RobotModel, NamesWithSlashesBaseAndTipAndPrismaticJoints) {
  const std::string xml =
      "<robot name='wam'><link name='/world'/><link name='/wam/base'/>"
      "<link name='/wam4'/><link name='/wam/tool'/><link name='/wam/other'/>"
      "<joint name='fix' type='fixed'><parent link='/world'/>"
      "<child link='/wam/base'/><origin xyz='0 0 1'/></joint>"
      "<joint name='j1' type='revolute'><parent link='/wam/base'/>"
      "<child link='/wam4'/><axis xyz='0 1 0'/>"
      "<limit lower='-1' upper='1' effort='1' velocity='1'/></joint>"
      "<joint name='slide' type='prismatic'><parent link='/wam4'/>"
      "<child link='/wam/tool'/><origin xyz='0.5 0 0'/><axis xyz='1 0 0'/>"
      "<limit lower='0' upper='0.3' effort='1' velocity='1'/></joint>"
      "<joint name='side' type='fixed'><parent link='/wam4'/>"
      "<child link='/wam/other'/></joint></robot>";
  // Branching below /wam4: the tip must be named.
  try {
    RobotModel::FromUrdfString(xml, "wam.urdf");
    FAIL() << "no error";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("wam.urdf: the robot branches at link "
                                         "'/wam4'"),
              std::string::npos)
        << e.what();
  }
  const RobotModel robot =
      RobotModel::FromUrdfString(xml, "wam.urdf", "/wam/base", "/wam/tool");
  ASSERT_EQ(robot.dof(), 2);
  EXPECT_EQ(robot.joints()[1].type, RobotJoint::kPrismatic);
  Eigen::Vector3d p;
  Eigen::Matrix3d r;
  robot.LinkPose(Eigen::Vector2d(0, 0.2), robot.tip_index(), &p, &r);
  EXPECT_LT((p - Eigen::Vector3d(0.7, 0, 0)).norm(), 1e-15);
  Eigen::MatrixXd j;
  robot.Jacobian(Eigen::Vector2d(0.3, 0.2), robot.tip_index(), &j);
  EXPECT_LT(
      (j - NumericJacobian(robot, Eigen::Vector2d(0.3, 0.2), robot.tip_index()))
          .cwiseAbs()
          .maxCoeff(),
      1e-7);
  // The root as base: the fixed joint adds a link but no joint.
  const RobotModel from_root =
      RobotModel::FromUrdfString(xml, "wam.urdf", "", "/wam/tool");
  EXPECT_EQ(from_root.base(), "/world");
  EXPECT_EQ(from_root.dof(), 2);
}

// Every bad robot input is one InputError that names the file.
void ExpectRobotError(const std::string& xml, const std::string& base,
                      const std::string& tip, const std::string& fragment) {
  const std::string path = test::WriteTempFile("bad.urdf", xml);
  try {
    RobotModel::FromUrdfFile(path, base, tip);
    FAIL() << "no error for " << fragment;
  } catch (const InputError& e) {
    const std::string message = e.what();
    EXPECT_EQ(message.rfind(path + ": ", 0), 0u) << message;
    EXPECT_NE(message.find(fragment), std::string::npos) << message;
    EXPECT_EQ(message.find('\n'), std::string::npos) << message;
  }
}

std::string TwoLinks(const std::string& joint_body,
                     const std::string& type = "revolute") {
  return "<robot name='r'><link name='a'/><link name='b'/>"
         "<joint name='j' type='" +
         type + "'><parent link='a'/><child link='b'/>" + joint_body +
         "</joint></robot>";
}

TEST(RobotModel, BadInputIsOneErrorNamingTheFile) {
  const std::string limit =
      "<limit lower='-1' upper='1' effort='1' velocity='1'/>";
  try {
    RobotModel::FromUrdfFile("/nonexistent/robot.urdf");
    FAIL();
  } catch (const InputError& e) {
    EXPECT_EQ(std::string(e.what()),
              "/nonexistent/robot.urdf: cannot open the URDF file");
  }
  ExpectRobotError("this is not XML", "", "", "not a valid URDF");
  ExpectRobotError("", "", "", "empty");
  ExpectRobotError("<robot name='r'><link name='a'/>", "", "",
                   "not a valid URDF");
  ExpectRobotError(TwoLinks("<axis xyz='0 0 0'/>" + limit), "", "",
                   "joint 'j' has a zero axis");
  ExpectRobotError(TwoLinks("<origin xyz='nan 0 0'/>" + limit), "", "",
                   "not a valid URDF");
  ExpectRobotError(TwoLinks("<origin xyz='0 0 0' rpy='0 1e999 0'/>" + limit),
                   "", "", "not a valid URDF");
  ExpectRobotError(TwoLinks("", "floating"), "", "", "joint 'j' is of a type");
  ExpectRobotError(TwoLinks(limit), "", "c", "the URDF has no link 'c' (tip)");
  ExpectRobotError(TwoLinks(limit), "c", "", "the URDF has no link 'c' (base)");
  ExpectRobotError(TwoLinks(limit), "b", "a",
                   "the tip link 'a' is not below the base link 'b'");
  ExpectRobotError(TwoLinks(limit), "b", "", "has no links below it");
  ExpectRobotError(TwoLinks("", "fixed"), "", "", "has no moving joints");
  // Closed loop a → b → c → b.
  ExpectRobotError(
      "<robot name='r'><link name='a'/><link name='b'/><link name='c'/>"
      "<joint name='j' type='fixed'><parent link='a'/><child link='b'/>"
      "</joint><joint name='k' type='fixed'><parent link='b'/>"
      "<child link='c'/></joint><joint name='l' type='fixed'>"
      "<parent link='c'/><child link='b'/></joint></robot>",
      "", "", "closed kinematic loop");
  // Two parents of one link: urdfdom finds two roots.
  ExpectRobotError(
      "<robot name='r'><link name='a'/><link name='b'/><link name='c'/>"
      "<joint name='j' type='fixed'><parent link='a'/><child link='b'/>"
      "</joint><joint name='k' type='fixed'><parent link='c'/>"
      "<child link='b'/></joint></robot>",
      "", "", "not a valid URDF: Failed to find root link: Two root links");
  // Siblings: the tip on another branch.
  ExpectRobotError(
      "<robot name='r'><link name='a'/><link name='b'/><link name='c'/>"
      "<joint name='j' type='continuous'><parent link='a'/><child link='b'/>"
      "</joint><joint name='k' type='continuous'><parent link='a'/>"
      "<child link='c'/></joint></robot>",
      "b", "c", "is not below the base");
  ExpectRobotError(
      "<robot name='r'><link name='a'/><link name='b'/><link name='c'/>"
      "<joint name='j' type='continuous'><parent link='a'/><child link='b'/>"
      "</joint><joint name='k' type='continuous'><parent link='a'/>"
      "<child link='c'/></joint></robot>",
      "", "", "branches at link 'a'");
}

}  // namespace
}  // namespace nullspace
