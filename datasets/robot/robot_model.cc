#include "datasets/robot/robot_model.h"

#include <console_bridge/console.h>
#include <glog/logging.h>
#include <urdf_parser/urdf_parser.h>

#include <cmath>
#include <deque>
#include <fstream>
#include <kdl/chain.hpp>
#include <kdl/chaindynparam.hpp>
#include <kdl/chainfksolverpos_recursive.hpp>
#include <kdl/chainjnttojacdotsolver.hpp>
#include <kdl/chainjnttojacsolver.hpp>
#include <limits>
#include <map>
#include <sstream>

#include <nullspace/base/error.h>

namespace nullspace {

struct RobotModel::Kdl {
  explicit Kdl(const KDL::Chain& c, const Eigen::Vector3d& gravity)
      : chain(c),
        fk(chain),
        jacobian(chain),
        jacobian_dot(chain),
        dynamics(chain, KDL::Vector(gravity.x(), gravity.y(), gravity.z())),
        q(chain.getNrOfJoints()),
        qdot(chain.getNrOfJoints()),
        jac(chain.getNrOfJoints()) {}
  KDL::Chain chain;
  KDL::ChainFkSolverPos_recursive fk;
  KDL::ChainJntToJacSolver jacobian;
  KDL::ChainJntToJacDotSolver jacobian_dot;
  KDL::ChainDynParam dynamics;
  // Work space.
  KDL::JntArray q, qdot;
  KDL::Jacobian jac;
};

namespace {

constexpr double kInfinity = std::numeric_limits<double>::infinity();

// Collects urdfdom's console_bridge messages while it parses, so that the
// reason for a rejected file ends up in one error line instead of stderr.
class MessageCollector : public console_bridge::OutputHandler {
 public:
  MessageCollector() { console_bridge::useOutputHandler(this); }
  ~MessageCollector() override {
    console_bridge::restorePreviousOutputHandler();
  }
  void log(const std::string& text, console_bridge::LogLevel level, const char*,
           int) override {
    if (level >= console_bridge::CONSOLE_BRIDGE_LOG_ERROR && first_.empty()) {
      first_ = text;
    }
  }
  const std::string& first_error() const { return first_; }

 private:
  std::string first_;
};

bool Finite(const urdf::Vector3& v) {
  return std::isfinite(v.x) && std::isfinite(v.y) && std::isfinite(v.z);
}

bool Finite(const urdf::Pose& p) {
  return Finite(p.position) && std::isfinite(p.rotation.x) &&
         std::isfinite(p.rotation.y) && std::isfinite(p.rotation.z) &&
         std::isfinite(p.rotation.w);
}

KDL::Frame ToKdl(const urdf::Pose& p) {
  return KDL::Frame(KDL::Rotation::Quaternion(p.rotation.x, p.rotation.y,
                                              p.rotation.z, p.rotation.w),
                    KDL::Vector(p.position.x, p.position.y, p.position.z));
}

// The link's inertia about its frame's origin, as kdl_parser converts it:
// URDF gives the inertia about the centre of mass in the inertial frame.
KDL::RigidBodyInertia ToKdl(const urdf::Inertial& i) {
  const KDL::Frame origin = ToKdl(i.origin);
  const KDL::RigidBodyInertia rotated =
      origin.M *
      KDL::RigidBodyInertia(
          0, KDL::Vector::Zero(),
          KDL::RotationalInertia(i.ixx, i.iyy, i.izz, i.ixy, i.ixz, i.iyz));
  return KDL::RigidBodyInertia(i.mass, origin.p,
                               rotated.getRotationalInertia());
}

std::string Quoted(const std::string& name) { return "'" + name + "'"; }

}  // namespace

RobotModel::RobotModel() = default;
RobotModel::~RobotModel() = default;
RobotModel::RobotModel(RobotModel&&) noexcept = default;
RobotModel& RobotModel::operator=(RobotModel&&) noexcept = default;

RobotModel::RobotModel(const RobotModel& other)
    : source_(other.source_),
      name_(other.name_),
      joints_(other.joints_),
      links_(other.links_),
      segments_up_to_(other.segments_up_to_),
      has_inertia_(other.has_inertia_),
      gravity_(other.gravity_),
      kdl_(std::make_unique<Kdl>(other.kdl_->chain, other.gravity_)) {}

RobotModel& RobotModel::operator=(const RobotModel& other) {
  if (this != &other) *this = RobotModel(other);
  return *this;
}

RobotModel RobotModel::FromUrdfFile(const std::string& path,
                                    const std::string& base,
                                    const std::string& tip) {
  std::ifstream file(path, std::ios::binary);
  if (!file) ThrowInputError(path, "cannot open the URDF file");
  std::stringstream text;
  text << file.rdbuf();
  if (file.bad()) ThrowInputError(path, "cannot read the URDF file");
  return FromUrdfString(text.str(), path, base, tip);
}

RobotModel RobotModel::FromUrdfString(const std::string& xml,
                                      const std::string& source,
                                      const std::string& base_name,
                                      const std::string& tip_name) {
  const auto fail = [&](const std::string& message) {
    ThrowInputError(source, message);
  };
  if (xml.find_first_not_of(" \t\r\n") == std::string::npos) {
    fail("the URDF file is empty");
  }
  urdf::ModelInterfaceSharedPtr model;
  {
    MessageCollector messages;
    model = urdf::parseURDF(xml);
    if (!model) {
      fail("not a valid URDF" + (messages.first_error().empty()
                                     ? std::string()
                                     : ": " + messages.first_error()));
    }
  }
  // urdfdom accepts a link that is the child of two joints (a closed loop):
  // the later joint silently wins. Find those first.
  std::map<std::string, std::string> parent_joint_of;
  for (const auto& [name, joint] : model->joints_) {
    const auto [it, inserted] =
        parent_joint_of.emplace(joint->child_link_name, name);
    if (!inserted) {
      fail("a closed kinematic loop: link " + Quoted(joint->child_link_name) +
           " is the child of joints " + Quoted(it->second) + " and " +
           Quoted(name) + " (a URDF describes a tree)");
    }
  }
  const urdf::LinkConstSharedPtr root = model->getRoot();
  if (!root) fail("the URDF has no root link");
  const std::string base = base_name.empty() ? root->name : base_name;
  urdf::LinkConstSharedPtr base_link = model->getLink(base);
  if (!base_link) fail("the URDF has no link " + Quoted(base) + " (base)");
  urdf::LinkConstSharedPtr tip_link;
  if (tip_name.empty()) {
    // The chain's only leaf below the base.
    tip_link = base_link;
    while (!tip_link->child_links.empty()) {
      if (tip_link->child_links.size() > 1) {
        std::string names;
        for (const auto& child : tip_link->child_links) {
          names += (names.empty() ? "" : ", ") + Quoted(child->name);
        }
        fail("the robot branches at link " + Quoted(tip_link->name) + " (" +
             names + "): name the chain's tip (robot: tip: LINK)");
      }
      tip_link = tip_link->child_links.front();
    }
    if (tip_link == base_link) {
      fail("link " + Quoted(base) + " has no links below it (no chain)");
    }
  } else {
    tip_link = model->getLink(tip_name);
    if (!tip_link) fail("the URDF has no link " + Quoted(tip_name) + " (tip)");
  }
  // The joints from the tip up to the base.
  std::deque<urdf::JointConstSharedPtr> path;
  for (urdf::LinkConstSharedPtr link = tip_link; link->name != base;) {
    if (!link->parent_joint) {
      fail("the tip link " + Quoted(tip_link->name) +
           " is not below the base link " + Quoted(base));
    }
    path.push_front(link->parent_joint);
    link = model->getLink(link->parent_joint->parent_link_name);
    if (!link) fail("a joint names a parent link the URDF lacks");
  }
  if (path.empty()) fail("the tip and the base are the same link");

  RobotModel robot;
  robot.source_ = source;
  robot.name_ = model->getName();
  robot.links_.push_back(base);
  robot.segments_up_to_.push_back(0);
  KDL::Chain chain;
  for (const urdf::JointConstSharedPtr& joint : path) {
    const std::string what = "joint " + Quoted(joint->name);
    if (!Finite(joint->parent_to_joint_origin_transform)) {
      fail(what + " has a non-finite origin");
    }
    const KDL::Frame origin = ToKdl(joint->parent_to_joint_origin_transform);
    KDL::Joint kdl_joint(joint->name, KDL::Joint::Fixed);
    if (joint->type != urdf::Joint::FIXED) {
      RobotJoint j;
      j.name = joint->name;
      switch (joint->type) {
        case urdf::Joint::REVOLUTE:
          j.type = RobotJoint::kRevolute;
          break;
        case urdf::Joint::CONTINUOUS:
          j.type = RobotJoint::kContinuous;
          break;
        case urdf::Joint::PRISMATIC:
          j.type = RobotJoint::kPrismatic;
          break;
        default:
          fail(what +
               " is of a type the chain cannot hold (floating, planar or "
               "unknown; revolute, continuous, prismatic and fixed are "
               "supported)");
      }
      if (!Finite(joint->axis)) fail(what + " has a non-finite axis");
      const KDL::Vector axis(joint->axis.x, joint->axis.y, joint->axis.z);
      if (axis.Norm() < 1e-12) fail(what + " has a zero axis");
      j.lower = -kInfinity;
      j.upper = kInfinity;
      j.velocity = kInfinity;
      j.effort = kInfinity;
      if (joint->limits) {
        const urdf::JointLimits& l = *joint->limits;
        if (!std::isfinite(l.lower) || !std::isfinite(l.upper) ||
            !std::isfinite(l.velocity) || !std::isfinite(l.effort)) {
          fail(what + " has non-finite limits");
        }
        if (j.type != RobotJoint::kContinuous) {
          if (l.lower > l.upper) fail(what + " has lower limit > upper limit");
          // URDF's default for both is 0: equal limits mean none were given.
          if (l.lower < l.upper) {
            j.lower = l.lower;
            j.upper = l.upper;
          }
        }
        if (l.velocity > 0) j.velocity = l.velocity;
        if (l.effort > 0) j.effort = l.effort;
      }
      kdl_joint =
          KDL::Joint(joint->name, origin.p, origin.M * (axis / axis.Norm()),
                     j.type == RobotJoint::kPrismatic ? KDL::Joint::TransAxis
                                                      : KDL::Joint::RotAxis);
      robot.joints_.push_back(j);
    }
    const urdf::LinkConstSharedPtr child =
        model->getLink(joint->child_link_name);
    KDL::RigidBodyInertia inertia = KDL::RigidBodyInertia::Zero();
    if (child->inertial) {
      const urdf::Inertial& i = *child->inertial;
      if (!Finite(i.origin) || !std::isfinite(i.mass) ||
          !std::isfinite(i.ixx) || !std::isfinite(i.iyy) ||
          !std::isfinite(i.izz) || !std::isfinite(i.ixy) ||
          !std::isfinite(i.ixz) || !std::isfinite(i.iyz)) {
        fail("link " + Quoted(child->name) + " has a non-finite inertia");
      }
      if (i.mass < 0)
        fail("link " + Quoted(child->name) + " has a negative mass");
      inertia = ToKdl(i);
      if (i.mass > 0) robot.has_inertia_ = true;
    }
    chain.addSegment(KDL::Segment(child->name, kdl_joint, origin, inertia));
    robot.links_.push_back(child->name);
    robot.segments_up_to_.push_back(static_cast<int>(chain.getNrOfSegments()));
  }
  if (robot.joints_.empty()) {
    fail("the chain from " + Quoted(base) + " to " + Quoted(robot.tip()) +
         " has no moving joints");
  }
  robot.kdl_ = std::make_unique<Kdl>(chain, robot.gravity_);
  return robot;
}

int RobotModel::LinkIndex(const std::string& link) const {
  for (size_t i = 0; i < links_.size(); ++i) {
    if (links_[i] == link) return static_cast<int>(i);
  }
  return -1;
}

Eigen::VectorXd RobotModel::LowerLimits() const {
  Eigen::VectorXd v(dof());
  for (int i = 0; i < dof(); ++i) v[i] = joints_[i].lower;
  return v;
}

Eigen::VectorXd RobotModel::UpperLimits() const {
  Eigen::VectorXd v(dof());
  for (int i = 0; i < dof(); ++i) v[i] = joints_[i].upper;
  return v;
}

Eigen::VectorXd RobotModel::MidConfiguration() const {
  Eigen::VectorXd v(dof());
  for (int i = 0; i < dof(); ++i) {
    const RobotJoint& j = joints_[i];
    v[i] = std::isfinite(j.lower) ? 0.5 * (j.lower + j.upper) : 0.0;
  }
  return v;
}

void RobotModel::CheckConfiguration(const Eigen::VectorXd& q) const {
  CHECK_EQ(q.size(), dof()) << "configuration of the wrong size";
}

void RobotModel::CheckLink(int link) const {
  CHECK(link >= 0 && link < static_cast<int>(links_.size()))
      << "link index " << link << " is not on the chain";
}

void RobotModel::CheckDynamics() const {
  if (!has_inertia_) {
    ThrowInputError(source_,
                    "the robot's links have no inertias (the dynamics need "
                    "<inertial> elements)");
  }
}

void RobotModel::LinkPose(const Eigen::VectorXd& q, int link,
                          Eigen::Vector3d* position,
                          Eigen::Matrix3d* rotation) const {
  CheckConfiguration(q);
  CheckLink(link);
  kdl_->q.data = q;
  KDL::Frame frame;
  kdl_->fk.JntToCart(kdl_->q, frame, segments_up_to_[link]);
  *position = Eigen::Vector3d(frame.p.x(), frame.p.y(), frame.p.z());
  for (int r = 0; r < 3; ++r) {
    for (int c = 0; c < 3; ++c) (*rotation)(r, c) = frame.M(r, c);
  }
}

void RobotModel::Jacobian(const Eigen::VectorXd& q, int link,
                          Eigen::MatrixXd* jacobian) const {
  CheckConfiguration(q);
  CheckLink(link);
  kdl_->q.data = q;
  if (segments_up_to_[link] == 0) {
    jacobian->setZero(6, dof());
    return;
  }
  kdl_->jacobian.JntToJac(kdl_->q, kdl_->jac, segments_up_to_[link]);
  *jacobian = kdl_->jac.data;
}

Eigen::Matrix<double, 6, 1> RobotModel::JacobianDotTimesVelocity(
    const Eigen::VectorXd& q, const Eigen::VectorXd& qdot, int link) const {
  CheckConfiguration(q);
  CheckConfiguration(qdot);
  CheckLink(link);
  Eigen::Matrix<double, 6, 1> bias = Eigen::Matrix<double, 6, 1>::Zero();
  if (segments_up_to_[link] == 0) return bias;
  KDL::JntArrayVel state(dof());
  state.q.data = q;
  state.qdot.data = qdot;
  KDL::Twist twist;
  kdl_->jacobian_dot.JntToJacDot(state, twist, segments_up_to_[link]);
  for (int i = 0; i < 6; ++i) bias[i] = twist[i];
  return bias;
}

Eigen::MatrixXd RobotModel::MassMatrix(const Eigen::VectorXd& q) const {
  CheckConfiguration(q);
  CheckDynamics();
  kdl_->q.data = q;
  KDL::JntSpaceInertiaMatrix mass(dof());
  kdl_->dynamics.JntToMass(kdl_->q, mass);
  return mass.data;
}

Eigen::VectorXd RobotModel::CoriolisForces(const Eigen::VectorXd& q,
                                           const Eigen::VectorXd& qdot) const {
  CheckConfiguration(q);
  CheckConfiguration(qdot);
  CheckDynamics();
  kdl_->q.data = q;
  kdl_->qdot.data = qdot;
  KDL::JntArray coriolis(dof());
  kdl_->dynamics.JntToCoriolis(kdl_->q, kdl_->qdot, coriolis);
  return coriolis.data;
}

Eigen::VectorXd RobotModel::GravityForces(const Eigen::VectorXd& q) const {
  CheckConfiguration(q);
  CheckDynamics();
  kdl_->q.data = q;
  KDL::JntArray gravity(dof());
  kdl_->dynamics.JntToGravity(kdl_->q, gravity);
  return gravity.data;
}

void RobotModel::SetGravity(const Eigen::Vector3d& gravity) {
  gravity_ = gravity;
  kdl_ = std::make_unique<Kdl>(kdl_->chain, gravity_);
}

const void* RobotModel::kdl_chain() const { return &kdl_->chain; }

}  // namespace nullspace
