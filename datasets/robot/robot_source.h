// Where a robot model comes from: a URDF file and the two ends of the chain
// (the problem file's and the generate spec's `robot:` key). Kept apart from
// robot_model.h so that problem files need no kinematics headers.
#ifndef NULLSPACE_DATASETS_ROBOT_ROBOT_SOURCE_H_
#define NULLSPACE_DATASETS_ROBOT_ROBOT_SOURCE_H_

#include <string>

namespace nullspace {

struct RobotSource {
  std::string urdf;  // resolved path of the URDF file
  std::string base;  // empty: the URDF's root link
  std::string tip;   // empty: the chain's only leaf below the base
  bool empty() const { return urdf.empty(); }
};

}  // namespace nullspace

#endif  // NULLSPACE_DATASETS_ROBOT_ROBOT_SOURCE_H_
