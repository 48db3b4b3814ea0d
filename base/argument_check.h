// Argument checks of the public C++ API (model constructors, k-means, the
// projection helpers): a bad argument passed by a host program throws
// std::invalid_argument with a message that names the argument, instead of
// aborting the process as a CHECK would. Internal invariants stay CHECKs.
//
//   RequireArgument(width > 0.0, "GaussianRbf: width must be > 0");
#ifndef NULLSPACE_BASE_ARGUMENT_CHECK_H_
#define NULLSPACE_BASE_ARGUMENT_CHECK_H_

#include <stdexcept>
#include <string>

namespace nullspace::internal {

inline void RequireArgument(bool condition, const char* message) {
  if (!condition) throw std::invalid_argument(message);
}

}  // namespace nullspace::internal

#endif  // NULLSPACE_BASE_ARGUMENT_CHECK_H_
