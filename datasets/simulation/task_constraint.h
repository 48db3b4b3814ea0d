// Task constraints: which task-space rows r(x) a controller holds or tracks,
// so that the null-space policy only acts in the null space of J = ∂r/∂x.
//
// A `TaskConstraint` is either a list of rows of a planar arm (the x or y
// coordinate of any `ArmPoint`, or the orientation of a link), or a constant
// matrix A (r = A x: the "random constraint vectors" of the toy data and of
// joint-space constraints), or empty ("none": N = I).
//
// Named constraints (`MakeConstraint`), for an arm of n links:
//   hand, wrist, elbow     position (x and y) of that point (planar_arm.h)
//   hand_x, hand_y         one coordinate of the hand
//   hand_orientation       orientation of the last link
//   hand_pose              hand position and orientation (3 rows)
//   point:K, point_x:K     position / x coordinate of joint point K (1…n)
//   none                   no constraint
//   A+B+…                  the rows of several arm constraints together,
//                          e.g. hand_x+elbow, wrist+hand_orientation
//   random, random:K       K (default 1) rows with entries ~ U[−1, 1], drawn
//                          anew every time the constraint is chosen; works
//                          without an arm
//
//   TaskConstraint c = MakeConstraint("hand", &arm, 3, &rng);
//   Eigen::MatrixXd J(c.rows(), 3);
//   c.Jacobian(&arm, &pose, &J);
#ifndef NULLSPACE_DATASETS_SIMULATION_TASK_CONSTRAINT_H_
#define NULLSPACE_DATASETS_SIMULATION_TASK_CONSTRAINT_H_

#include <Eigen/Core>
#include <string>
#include <vector>

#include <nullspace/base/random.h>
#include <nullspace/datasets/simulation/planar_arm.h>

namespace nullspace {

struct TaskRow {
  enum Component { kX, kY, kOrientation };
  Component component = kX;
  ArmPoint point;  // kOrientation uses point.link
};

class TaskConstraint {
 public:
  TaskConstraint() = default;  // "none" in 0 dimensions
  static TaskConstraint None(int dim);
  static TaskConstraint ArmRows(std::string name, std::vector<TaskRow> rows,
                                int dim);
  static TaskConstraint Matrix(std::string name, Eigen::MatrixXd matrix);

  const std::string& name() const { return name_; }
  int rows() const { return rows_; }
  int dim() const { return dim_; }
  bool uses_arm() const { return !arm_rows_.empty(); }
  const std::vector<TaskRow>& arm_rows() const { return arm_rows_; }

  // r(x) (rows() entries). `arm` and `pose` may be null unless uses_arm().
  void Position(const PlanarArm* arm, const ArmPose* pose,
                const Eigen::VectorXd& x, Eigen::VectorXd* r) const;
  // J = ∂r/∂x, rows()×dim() (resized).
  void Jacobian(const PlanarArm* arm, const ArmPose* pose,
                Eigen::MatrixXd* jacobian) const;
  // J̇ẋ: the task acceleration when ẍ = 0 (zero for constant matrices).
  void Bias(const PlanarArm* arm, const ArmPose* pose,
            const Eigen::VectorXd& xdot, Eigen::VectorXd* bias) const;

 private:
  std::string name_ = "none";
  int rows_ = 0;
  int dim_ = 0;
  std::vector<TaskRow> arm_rows_;
  Eigen::MatrixXd matrix_;
};

// Builds a named constraint (see above) for states of dimension `dim`;
// `arm` may be null when only matrix constraints are wanted. Throws
// InputError for an unknown name, a point the arm does not have, or an arm
// constraint without an arm.
TaskConstraint MakeConstraint(const std::string& name, const PlanarArm* arm,
                              int dim, Random* rng);

// Checks a list of names without building them (throws as MakeConstraint).
void CheckConstraintNames(const std::vector<std::string>& names,
                          const PlanarArm* arm, int dim);

}  // namespace nullspace

#endif  // NULLSPACE_DATASETS_SIMULATION_TASK_CONSTRAINT_H_
