// Constructor preconditions of the models (programming errors, not bad
// files: the model-file readers validate before constructing). Throws rather
// than aborts so that the runtime library needs no logging library.
#ifndef NULLSPACE_MODELS_REQUIRE_ARGUMENT_H_
#define NULLSPACE_MODELS_REQUIRE_ARGUMENT_H_

#include <stdexcept>

namespace nullspace::internal {

inline void RequireArgument(bool holds, const char* what) {
  if (!holds) throw std::invalid_argument(what);
}

}  // namespace nullspace::internal

#endif  // NULLSPACE_MODELS_REQUIRE_ARGUMENT_H_
