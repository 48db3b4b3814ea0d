#include "problems/robot_weighting_file.h"

#include <cmath>

#include <nullspace/datasets/io/csv.h>

namespace nullspace::internal {

RobotWeighting ParseRobotWeighting(const YAML::Node& node,
                                   const YamlReader& in) {
  const std::string key = "robot.weight";
  RobotWeighting weighting;
  if (node.IsSequence()) {
    if (node.size() == 0) in.Fail(node, key, "must not be an empty list");
    weighting.kind = RobotWeighting::kDiagonal;
    for (const YAML::Node& item : node) {
      const std::string text = in.Scalar(item, key);
      double value = 0;
      std::string why;
      if (!ParseCsvNumber(text, &value, &why) || !std::isfinite(value) ||
          !(value > 0)) {
        in.Fail(item, key,
                "diagonal entries must be numbers > 0, not '" + text + "'");
      }
      weighting.diagonal.push_back(value);
    }
    return weighting;
  }
  const std::string name = in.Scalar(node, key);
  if (name == "identity") {
    weighting.kind = RobotWeighting::kIdentity;
  } else if (name == "rac") {
    weighting.kind = RobotWeighting::kRac;
  } else if (name == "osf") {
    weighting.kind = RobotWeighting::kOperationalSpace;
  } else {
    in.Fail(
        node, key,
        "must be identity, rac, osf or a list of D diagonal weights, not '" +
            name + "'");
  }
  return weighting;
}

const char* RobotWeightingName(const RobotWeighting& weighting) {
  switch (weighting.kind) {
    case RobotWeighting::kIdentity:
      return "identity";
    case RobotWeighting::kDiagonal:
      return "diagonal";
    case RobotWeighting::kRac:
      return "rac";
    case RobotWeighting::kOperationalSpace:
      return "osf";
  }
  return "identity";
}

}  // namespace nullspace::internal
