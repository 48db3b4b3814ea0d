// Shared by the robot tests: the shipped URDFs and random configurations
// inside a robot's joint limits.
#ifndef NULLSPACE_TESTS_ROBOT_ROBOT_TEST_UTIL_H_
#define NULLSPACE_TESTS_ROBOT_ROBOT_TEST_UTIL_H_

#include <Eigen/Core>
#include <cmath>
#include <string>
#include <vector>

#include <nullspace/base/random.h>
#include <nullspace/datasets/robot/robot_model.h>

namespace nullspace::test {

inline std::string ShippedRobot(const std::string& file) {
  return std::string(NULLSPACE_SOURCE_DIR) + "/datasets/robots/" + file;
}

inline std::vector<std::string> ShippedRobots() {
  return {ShippedRobot("panda.urdf"), ShippedRobot("iiwa14.urdf"),
          ShippedRobot("planar3.urdf")};
}

// Uniform inside the limits, 2 % away from them (±π for continuous joints).
inline Eigen::VectorXd RandomConfiguration(const RobotModel& robot,
                                           Random* rng) {
  Eigen::VectorXd q(robot.dof());
  for (int i = 0; i < robot.dof(); ++i) {
    const RobotJoint& j = robot.joints()[i];
    double lo = j.lower, hi = j.upper;
    if (!std::isfinite(lo)) {
      lo = -M_PI;
      hi = M_PI;
    }
    const double margin = 0.02 * (hi - lo);
    q[i] = rng->Uniform(lo + margin, hi - margin);
  }
  return q;
}

}  // namespace nullspace::test

#endif  // NULLSPACE_TESTS_ROBOT_ROBOT_TEST_UTIL_H_
