// Task constraints of a URDF robot (docs/interface.md): which rows of which
// link's 6×dof Jacobian (robot_model.h) a controller holds, in the base
// link's frame.
//
//   hand              the tip link's origin (x, y, z: 3 rows)
//   hand_x|y|z        one coordinate of the tip's origin
//   hand_orientation  the tip's orientation (3 angular-velocity rows)
//   hand_pose         position and orientation of the tip (6 rows)
//   link:NAME         the origin of link NAME on the chain (3 rows)
//   none              no constraint (N = I)
//   A+B+…             the rows of several constraints together
//
//   RobotConstraint c = RobotConstraint::Parse("hand+link:panda_link4", robot);
//   Eigen::MatrixXd J;
//   c.Jacobian(robot, q, &J);              // c.rows() × robot.dof()
//   Eigen::MatrixXd N = RobotProjection(robot, c, q);
//
// N = I − J⁺J with J⁺ = W⁻¹Jᵀ(JW⁻¹Jᵀ)⁻¹ (W = I unless given), computed
// rank-revealingly (datasets/simulation/null_space_projection.h).
#ifndef NULLSPACE_DATASETS_ROBOT_ROBOT_CONSTRAINT_H_
#define NULLSPACE_DATASETS_ROBOT_ROBOT_CONSTRAINT_H_

#include <Eigen/Core>
#include <string>
#include <vector>

#include <nullspace/datasets/robot/robot_model.h>

namespace nullspace {

class RobotConstraint {
 public:
  // Rows `rows` (0–2 linear, 3–5 angular) of link `link`'s Jacobian.
  struct Part {
    int link = 0;
    std::vector<int> rows;
  };

  // Throws InputError (naming the robot's URDF) for an unknown name or a
  // link the chain lacks.
  static RobotConstraint Parse(const std::string& name,
                               const RobotModel& robot);

  const std::string& name() const { return name_; }
  int rows() const { return rows_; }
  const std::vector<Part>& parts() const { return parts_; }

  // J (rows() × dof), resized.
  void Jacobian(const RobotModel& robot, const Eigen::VectorXd& q,
                Eigen::MatrixXd* jacobian) const;
  // J̇q̇ (rows()): the task acceleration when q̈ = 0.
  void Bias(const RobotModel& robot, const Eigen::VectorXd& q,
            const Eigen::VectorXd& qdot, Eigen::VectorXd* bias) const;
  // The position rows' values (orientation rows: 0; a tracking controller
  // uses the rotation error instead).
  void Position(const RobotModel& robot, const Eigen::VectorXd& q,
                Eigen::VectorXd* position) const;

 private:
  std::string name_;
  int rows_ = 0;
  std::vector<Part> parts_;
};

// The constraints of a list of names (the problem's `constraints:`).
std::vector<RobotConstraint> ParseRobotConstraints(
    const std::vector<std::string>& names, const RobotModel& robot);

// N at q for constraint c, W = I (or `weight`, symmetric positive definite,
// when not empty).
Eigen::MatrixXd RobotProjection(const RobotModel& robot,
                                const RobotConstraint& c,
                                const Eigen::VectorXd& q,
                                const Eigen::MatrixXd& weight = {});

}  // namespace nullspace

#endif  // NULLSPACE_DATASETS_ROBOT_ROBOT_CONSTRAINT_H_
