#include "datasets/robot/robot_constraint.h"

#include <nullspace/base/error.h>
#include <nullspace/datasets/simulation/null_space_projection.h>

namespace nullspace {
namespace {

// One term of a union (no '+').
RobotConstraint::Part ParseTerm(const std::string& term,
                                const std::string& whole,
                                const RobotModel& robot, bool* none) {
  RobotConstraint::Part part;
  part.link = robot.tip_index();
  *none = false;
  if (term == "hand") {
    part.rows = {0, 1, 2};
  } else if (term == "hand_x") {
    part.rows = {0};
  } else if (term == "hand_y") {
    part.rows = {1};
  } else if (term == "hand_z") {
    part.rows = {2};
  } else if (term == "hand_orientation") {
    part.rows = {3, 4, 5};
  } else if (term == "hand_pose") {
    part.rows = {0, 1, 2, 3, 4, 5};
  } else if (term == "none") {
    *none = true;
  } else if (term.rfind("link:", 0) == 0) {
    const std::string link = term.substr(5);
    part.link = robot.LinkIndex(link);
    if (part.link < 0) {
      std::string links;
      for (const std::string& l : robot.links()) {
        links += (links.empty() ? "" : ", ") + l;
      }
      ThrowInputError(robot.source(), "constraint '" + whole + "': the chain " +
                                          robot.base() + " → " + robot.tip() +
                                          " has no link '" + link +
                                          "' (its links: " + links + ")");
    }
    part.rows = {0, 1, 2};
  } else {
    ThrowInputError(robot.source(),
                    "unknown robot constraint '" + whole +
                        "' (expected hand, hand_x, hand_y, hand_z, "
                        "hand_orientation, hand_pose, link:NAME, none, or "
                        "unions A+B)");
  }
  return part;
}

}  // namespace

RobotConstraint RobotConstraint::Parse(const std::string& name,
                                       const RobotModel& robot) {
  RobotConstraint c;
  c.name_ = name;
  size_t start = 0;
  while (true) {
    const size_t plus = name.find('+', start);
    const std::string term = name.substr(
        start, plus == std::string::npos ? std::string::npos : plus - start);
    bool none = false;
    Part part = ParseTerm(term, name, robot, &none);
    if (!none) {
      c.rows_ += static_cast<int>(part.rows.size());
      c.parts_.push_back(std::move(part));
    }
    if (plus == std::string::npos) break;
    start = plus + 1;
  }
  return c;
}

void RobotConstraint::Jacobian(const RobotModel& robot,
                               const Eigen::VectorXd& q,
                               Eigen::MatrixXd* jacobian) const {
  jacobian->resize(rows_, robot.dof());
  // Reused: this runs once per sample of a data set (RobotProjector).
  thread_local Eigen::MatrixXd full;
  int row = 0;
  for (const Part& part : parts_) {
    robot.Jacobian(q, part.link, &full);
    for (const int r : part.rows) jacobian->row(row++) = full.row(r);
  }
}

void RobotConstraint::Bias(const RobotModel& robot, const Eigen::VectorXd& q,
                           const Eigen::VectorXd& qdot,
                           Eigen::VectorXd* bias) const {
  bias->resize(rows_);
  int row = 0;
  for (const Part& part : parts_) {
    const Eigen::Matrix<double, 6, 1> full =
        robot.JacobianDotTimesVelocity(q, qdot, part.link);
    for (const int r : part.rows) (*bias)[row++] = full[r];
  }
}

void RobotConstraint::Position(const RobotModel& robot,
                               const Eigen::VectorXd& q,
                               Eigen::VectorXd* position) const {
  position->setZero(rows_);
  int row = 0;
  Eigen::Vector3d p;
  Eigen::Matrix3d rotation;
  for (const Part& part : parts_) {
    robot.LinkPose(q, part.link, &p, &rotation);
    for (const int r : part.rows) {
      (*position)[row++] = r < 3 ? p[r] : 0.0;
    }
  }
}

std::vector<RobotConstraint> ParseRobotConstraints(
    const std::vector<std::string>& names, const RobotModel& robot) {
  std::vector<RobotConstraint> constraints;
  constraints.reserve(names.size());
  for (const std::string& name : names) {
    constraints.push_back(RobotConstraint::Parse(name, robot));
  }
  return constraints;
}

Eigen::MatrixXd RobotProjection(const RobotModel& robot,
                                const RobotConstraint& c,
                                const Eigen::VectorXd& q,
                                const Eigen::MatrixXd& weight) {
  Eigen::MatrixXd jacobian;
  c.Jacobian(robot, q, &jacobian);
  NullSpaceProjection projector;
  if (weight.size() == 0) {
    projector.Compute(jacobian);
  } else {
    projector.ComputeWeighted(jacobian, weight);
  }
  return projector.projection();
}

}  // namespace nullspace
