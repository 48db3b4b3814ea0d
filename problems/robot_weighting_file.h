// The `weight:` key of a problem file's `robot:` section (projection:
// robot): the joint-space weight W with which N is computed from the robot
// (datasets/robot/robot_source.h).
//
//   robot:
//     urdf: panda.urdf
//     weight: identity        # (default) | rac | osf | [w1, …, wD] (diagonal)
#ifndef NULLSPACE_PROBLEMS_ROBOT_WEIGHTING_FILE_H_
#define NULLSPACE_PROBLEMS_ROBOT_WEIGHTING_FILE_H_

#include <yaml-cpp/yaml.h>

#include <string>

#include "base/yaml_reader.h"
#include <nullspace/datasets/robot/robot_source.h>

namespace nullspace::internal {

// Parses the value of `robot.weight`; errors name the file, line and key.
RobotWeighting ParseRobotWeighting(const YAML::Node& node,
                                   const YamlReader& in);

// "identity", "rac", "osf" or "diagonal".
const char* RobotWeightingName(const RobotWeighting& weighting);

}  // namespace nullspace::internal

#endif  // NULLSPACE_PROBLEMS_ROBOT_WEIGHTING_FILE_H_
