// A serial robot read from a URDF file: the chain of joints from a base link
// to a tip link, its kinematics and (where the URDF has inertias) its
// dynamics, computed by Orocos KDL.
//
// urdfdom parses the file; the chain base→tip is built into a KDL::Chain
// (one KDL segment per URDF joint on the path, named after the joint's child
// link, exactly as kdl_parser converts a URDF: tests/robot/ checks both give
// the same kinematics). Revolute, continuous, prismatic and fixed joints;
// fixed joints add no degree of freedom. Link names may hold any characters
// ("/wam4", "panda_link8").
//
//   RobotModel robot = RobotModel::FromUrdfFile("panda.urdf");  // root → leaf
//   Eigen::VectorXd q = robot.MidConfiguration();
//   Eigen::MatrixXd J;
//   robot.Jacobian(q, robot.tip_index(), &J);   // 6×dof, base frame
//
// Conventions: `links()` lists the chain's links, links()[0] the base and
// links().back() the tip; a link index is a position in that list. The
// Jacobian of a link is 6×dof: rows 0–2 the linear velocity of the link
// frame's origin, rows 3–5 its angular velocity, both in the base frame.
// Joint positions q are in the chain's order (base to tip, fixed joints left
// out).
//
// Not thread-safe (KDL's solvers keep work space): give each thread its own
// copy (copies are cheap and independent).
#ifndef NULLSPACE_DATASETS_ROBOT_ROBOT_MODEL_H_
#define NULLSPACE_DATASETS_ROBOT_ROBOT_MODEL_H_

#include <Eigen/Core>
#include <memory>
#include <string>
#include <vector>

#include <nullspace/datasets/robot/robot_source.h>

namespace nullspace {

struct RobotJoint {
  enum Type { kRevolute, kContinuous, kPrismatic };
  std::string name;
  Type type = kRevolute;
  // Position limits (−∞, ∞ for continuous joints), velocity and effort
  // limits (∞ when the URDF gives none).
  double lower = 0, upper = 0, velocity = 0, effort = 0;
};

class RobotModel {
 public:
  // Reads the URDF file and builds the chain base → tip. Throws one
  // InputError naming the file for: a missing or unreadable file, text that
  // is not a URDF, a closed kinematic loop, a base or tip link that the
  // URDF lacks, a tip not below the base, a branching chain without a tip,
  // an unsupported joint type (floating, planar) on the chain, a zero joint
  // axis, non-finite origins, axes, limits or inertias.
  static RobotModel FromUrdfFile(const std::string& path,
                                 const std::string& base = "",
                                 const std::string& tip = "");
  static RobotModel FromSource(const RobotSource& source) {
    return FromUrdfFile(source.urdf, source.base, source.tip);
  }
  // The same from URDF text; `source` names it in messages.
  static RobotModel FromUrdfString(const std::string& xml,
                                   const std::string& source,
                                   const std::string& base = "",
                                   const std::string& tip = "");

  RobotModel(const RobotModel& other);
  RobotModel& operator=(const RobotModel& other);
  RobotModel(RobotModel&&) noexcept;
  RobotModel& operator=(RobotModel&&) noexcept;
  ~RobotModel();

  const std::string& source() const { return source_; }
  const std::string& name() const { return name_; }
  const std::string& base() const { return links_.front(); }
  const std::string& tip() const { return links_.back(); }
  // Degrees of freedom (moving joints on the chain).
  int dof() const { return static_cast<int>(joints_.size()); }
  const std::vector<RobotJoint>& joints() const { return joints_; }
  const std::vector<std::string>& links() const { return links_; }
  int tip_index() const { return static_cast<int>(links_.size()) - 1; }
  // Index of a link on the chain, or −1.
  int LinkIndex(const std::string& link) const;
  // True when some link below the base has a positive mass.
  bool has_inertia() const { return has_inertia_; }

  Eigen::VectorXd LowerLimits() const;
  Eigen::VectorXd UpperLimits() const;
  // The middle of each joint's range (0 for continuous joints).
  Eigen::VectorXd MidConfiguration() const;

  // Pose of link `link` in the base frame: position and rotation matrix.
  void LinkPose(const Eigen::VectorXd& q, int link, Eigen::Vector3d* position,
                Eigen::Matrix3d* rotation) const;
  // 6×dof Jacobian of link `link` (see the conventions above); resized.
  void Jacobian(const Eigen::VectorXd& q, int link,
                Eigen::MatrixXd* jacobian) const;
  // J̇(q, q̇) q̇ of link `link` (6: linear then angular): its acceleration
  // when q̈ = 0.
  Eigen::Matrix<double, 6, 1> JacobianDotTimesVelocity(
      const Eigen::VectorXd& q, const Eigen::VectorXd& qdot, int link) const;

  // Joint-space dynamics M(q) q̈ + C(q, q̇) q̇ + g(q) = τ (KDL ChainDynParam,
  // gravity (0, 0, −9.81) in the base frame unless set). Need has_inertia().
  Eigen::MatrixXd MassMatrix(const Eigen::VectorXd& q) const;
  Eigen::VectorXd CoriolisForces(const Eigen::VectorXd& q,
                                 const Eigen::VectorXd& qdot) const;  // C q̇
  Eigen::VectorXd GravityForces(const Eigen::VectorXd& q) const;      // g
  void SetGravity(const Eigen::Vector3d& gravity);

  // The underlying KDL::Chain, for code that calls KDL itself (an opaque
  // pointer here so that this header needs no KDL headers).
  const void* kdl_chain() const;

 private:
  struct Kdl;
  RobotModel();
  void CheckConfiguration(const Eigen::VectorXd& q) const;
  void CheckLink(int link) const;
  void CheckDynamics() const;

  std::string source_;
  std::string name_;
  std::vector<RobotJoint> joints_;
  std::vector<std::string> links_;
  // Chain segment count up to each link (KDL's seg_nr).
  std::vector<int> segments_up_to_;
  bool has_inertia_ = false;
  Eigen::Vector3d gravity_{0, 0, -9.81};
  std::unique_ptr<Kdl> kdl_;
};

}  // namespace nullspace

#endif  // NULLSPACE_DATASETS_ROBOT_ROBOT_MODEL_H_
