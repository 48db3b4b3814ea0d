#include "models/method_names.h"
#include <nullspace/models/method.h>

namespace nullspace {

using internal::kMethodNames;
using internal::kProjectionNames;
using internal::NameOf;
using internal::ValueOf;

const char* ToString(Method v) { return NameOf(kMethodNames, v); }
const char* ToString(ProjectionMode v) { return NameOf(kProjectionNames, v); }
bool FromString(const std::string& s, Method* v) {
  return ValueOf(kMethodNames, s, v);
}
bool FromString(const std::string& s, ProjectionMode* v) {
  return ValueOf(kProjectionNames, s, v);
}

}  // namespace nullspace
