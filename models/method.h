// The learning method and the projection mode, shared by problem files
// (ProblemSpec, problems/problem_file.h) and model files (ModelFile,
// models/model_file.h), with the names both files spell them with.
#ifndef NULLSPACE_MODELS_METHOD_H_
#define NULLSPACE_MODELS_METHOD_H_

#include <string>

namespace nullspace {

enum class Method {
  kPotential,
  kIntegrate,
  kPolicy,
  kEuclid,
  kComponent,  // null-space component learning from raw commands
  kConstraint  // constraint learning from null-space motions
};

// kRobot: N at each sample from the robot model (`robot:`) and the
// sample's `constraint` index into `constraints:`. A model file records
// known, unknown or robot (kAuto is resolved before training).
enum class ProjectionMode { kAuto, kKnown, kUnknown, kRobot };

// "potential", …, "constraint"; "auto", "known", "unknown", "robot".
const char* ToString(Method method);
const char* ToString(ProjectionMode mode);
// False, leaving *value unchanged, for a name not listed above.
bool FromString(const std::string& name, Method* method);
bool FromString(const std::string& name, ProjectionMode* mode);

}  // namespace nullspace

#endif  // NULLSPACE_MODELS_METHOD_H_
