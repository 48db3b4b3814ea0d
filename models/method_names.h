// The name tables of Method and ProjectionMode (models/method.h), for
// readers that list the choices in an error (problem files).
#ifndef NULLSPACE_MODELS_METHOD_NAMES_H_
#define NULLSPACE_MODELS_METHOD_NAMES_H_

#include "base/enum_names.h"
#include <nullspace/models/method.h>

namespace nullspace::internal {

inline constexpr EnumName<Method> kMethodNames[] = {
    {Method::kPotential, "potential"}, {Method::kIntegrate, "integrate"},
    {Method::kPolicy, "policy"},       {Method::kEuclid, "euclid"},
    {Method::kComponent, "component"}, {Method::kConstraint, "constraint"}};
inline constexpr EnumName<ProjectionMode> kProjectionNames[] = {
    {ProjectionMode::kAuto, "auto"},
    {ProjectionMode::kKnown, "known"},
    {ProjectionMode::kUnknown, "unknown"},
    {ProjectionMode::kRobot, "robot"}};

}  // namespace nullspace::internal

#endif  // NULLSPACE_MODELS_METHOD_NAMES_H_
