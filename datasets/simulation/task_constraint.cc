#include "datasets/simulation/task_constraint.h"

#include <glog/logging.h>

#include <nullspace/base/error.h>

namespace nullspace {

TaskConstraint TaskConstraint::None(int dim) {
  TaskConstraint c;
  c.dim_ = dim;
  return c;
}

TaskConstraint TaskConstraint::ArmRows(std::string name,
                                       std::vector<TaskRow> rows, int dim) {
  TaskConstraint c;
  c.name_ = std::move(name);
  c.rows_ = static_cast<int>(rows.size());
  c.dim_ = dim;
  c.arm_rows_ = std::move(rows);
  return c;
}

TaskConstraint TaskConstraint::Matrix(std::string name,
                                      Eigen::MatrixXd matrix) {
  TaskConstraint c;
  c.name_ = std::move(name);
  c.rows_ = static_cast<int>(matrix.rows());
  c.dim_ = static_cast<int>(matrix.cols());
  c.matrix_ = std::move(matrix);
  return c;
}

void TaskConstraint::Position(const PlanarArm* arm, const ArmPose* pose,
                              const Eigen::VectorXd& x,
                              Eigen::VectorXd* r) const {
  r->resize(rows_);
  if (!uses_arm()) {
    if (rows_ > 0) *r = matrix_ * x;
    return;
  }
  CHECK(arm != nullptr && pose != nullptr);
  for (int i = 0; i < rows_; ++i) {
    const TaskRow& row = arm_rows_[i];
    if (row.component == TaskRow::kOrientation) {
      (*r)[i] = arm->Orientation(*pose, row.point.link);
    } else {
      (*r)[i] = arm->Position(*pose, row.point)[row.component];
    }
  }
}

void TaskConstraint::Jacobian(const PlanarArm* arm, const ArmPose* pose,
                              Eigen::MatrixXd* jacobian) const {
  if (!uses_arm()) {
    if (rows_ > 0) {
      *jacobian = matrix_;
    } else {
      jacobian->resize(0, dim_);
    }
    return;
  }
  CHECK(arm != nullptr && pose != nullptr);
  jacobian->resize(rows_, dim_);
  Eigen::MatrixXd point_jacobian(2, dim_);
  for (int i = 0; i < rows_; ++i) {
    const TaskRow& row = arm_rows_[i];
    if (row.component == TaskRow::kOrientation) {
      jacobian->row(i) = arm->OrientationJacobian(row.point.link);
    } else {
      arm->PositionJacobian(*pose, row.point, &point_jacobian);
      jacobian->row(i) = point_jacobian.row(row.component);
    }
  }
}

void TaskConstraint::Bias(const PlanarArm* arm, const ArmPose* pose,
                          const Eigen::VectorXd& xdot,
                          Eigen::VectorXd* bias) const {
  bias->setZero(rows_);
  if (!uses_arm()) return;
  CHECK(arm != nullptr && pose != nullptr);
  for (int i = 0; i < rows_; ++i) {
    const TaskRow& row = arm_rows_[i];
    // Orientation rows are linear in q: no bias.
    if (row.component != TaskRow::kOrientation) {
      (*bias)[i] = arm->PositionBias(*pose, row.point, xdot)[row.component];
    }
  }
}

namespace {

bool ParseCount(const std::string& text, int* value) {
  if (text.empty() || text.size() > 6) return false;
  int v = 0;
  for (char c : text) {
    if (c < '0' || c > '9') return false;
    v = v * 10 + (c - '0');
  }
  *value = v;
  return true;
}

std::vector<TaskRow> PositionRows(const ArmPoint& p) {
  return {{TaskRow::kX, p}, {TaskRow::kY, p}};
}

}  // namespace

TaskConstraint MakeConstraint(const std::string& name, const PlanarArm* arm,
                              int dim, Random* rng) {
  if (name.find('+') != std::string::npos) {
    // A union of arm rows: "hand_x+elbow".
    std::vector<TaskRow> rows;
    size_t begin = 0;
    while (true) {
      const size_t plus = name.find('+', begin);
      const std::string part = name.substr(begin, plus - begin);
      const TaskConstraint c = MakeConstraint(part, arm, dim, rng);
      if (!c.uses_arm()) {
        throw InputError("constraint '" + name +
                         "': only arm rows can be "
                         "combined with '+', not '" +
                         part + "'");
      }
      rows.insert(rows.end(), c.arm_rows().begin(), c.arm_rows().end());
      if (plus == std::string::npos) break;
      begin = plus + 1;
    }
    return TaskConstraint::ArmRows(name, std::move(rows), dim);
  }
  const size_t colon = name.find(':');
  const std::string stem = name.substr(0, colon);
  const std::string arg =
      colon == std::string::npos ? "" : name.substr(colon + 1);
  if (stem == "none" && colon == std::string::npos) {
    return TaskConstraint::None(dim);
  }
  if (stem == "random") {
    int rows = 1;
    if (colon != std::string::npos && (!ParseCount(arg, &rows) || rows < 1)) {
      throw InputError("constraint '" + name +
                       "': random:K needs a row count K ≥ 1");
    }
    if (rows >= dim) {
      throw InputError("constraint '" + name + "' has " + std::to_string(rows) +
                       " rows but the state has only " + std::to_string(dim) +
                       " dimensions: nothing would be left for the policy");
    }
    Eigen::MatrixXd matrix(rows, dim);
    for (int r = 0; r < rows; ++r) {
      for (int c = 0; c < dim; ++c) matrix(r, c) = rng->Uniform(-1.0, 1.0);
    }
    return TaskConstraint::Matrix(name, matrix);
  }
  if (arm == nullptr) {
    throw InputError("constraint '" + name +
                     "' needs an arm; without one only 'none' and "
                     "'random[:K]' are available");
  }
  CHECK_EQ(arm->links(), dim);
  const int n = arm->links();
  std::vector<TaskRow> rows;
  if (stem == "point" || stem == "point_x" || stem == "point_y") {
    int k = 0;
    if (!ParseCount(arg, &k) || k < 1 || k > n) {
      throw InputError("constraint '" + name +
                       "': the arm has joint points 1…" + std::to_string(n));
    }
    const ArmPoint p = arm->JointPoint(k);
    if (stem == "point") rows = PositionRows(p);
    if (stem == "point_x") rows = {{TaskRow::kX, p}};
    if (stem == "point_y") rows = {{TaskRow::kY, p}};
  } else if (colon != std::string::npos) {
    // no other name takes an argument
  } else if (name == "hand") {
    rows = PositionRows(arm->Hand());
  } else if (name == "hand_x") {
    rows = {{TaskRow::kX, arm->Hand()}};
  } else if (name == "hand_y") {
    rows = {{TaskRow::kY, arm->Hand()}};
  } else if (name == "hand_orientation") {
    rows = {{TaskRow::kOrientation, arm->Hand()}};
  } else if (name == "hand_pose") {
    rows = PositionRows(arm->Hand());
    rows.push_back({TaskRow::kOrientation, arm->Hand()});
  } else if (name == "wrist" && n >= 2) {
    rows = PositionRows(arm->Wrist());
  } else if (name == "elbow" && n >= 2) {
    rows = PositionRows(arm->Elbow());
  } else if (name == "wrist" || name == "elbow") {
    throw InputError("constraint '" + name +
                     "' needs an arm of 2 or more links");
  }
  if (rows.empty()) {
    throw InputError("unknown constraint '" + name +
                     "' (expected hand, hand_x, hand_y, hand_orientation, "
                     "hand_pose, wrist, elbow, point:K, point_x:K, point_y:K, "
                     "random, random:K or none)");
  }
  return TaskConstraint::ArmRows(name, std::move(rows), dim);
}

void CheckConstraintNames(const std::vector<std::string>& names,
                          const PlanarArm* arm, int dim) {
  Random rng(0);
  if (names.empty()) throw InputError("the list of constraints is empty");
  for (const std::string& name : names) MakeConstraint(name, arm, dim, &rng);
}

}  // namespace nullspace
