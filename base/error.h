// Errors that users can act on.
//
// Every failure caused by the user's input (a malformed file, an unknown key,
// data that cannot determine a model) is thrown as an `InputError` whose
// message already names the place: "train.csv:12:3: 'abc' is not a number".
// The command-line app prints it as one line, "error: <message>", and exits
// with status 1. Programming errors are checked with CHECK (glog) instead.
#ifndef NULLSPACE_BASE_ERROR_H_
#define NULLSPACE_BASE_ERROR_H_

#include <cstdint>
#include <stdexcept>
#include <string>

namespace nullspace {

class InputError : public std::runtime_error {
 public:
  explicit InputError(const std::string& message)
      : std::runtime_error(message) {}
};

// "path: message", "path:line: message" or "path:line:column: message";
// line and column are 1-based and left out when 0.
std::string Where(const std::string& path, int64_t line = 0,
                  int64_t column = 0);

[[noreturn]] void ThrowInputError(const std::string& path, int64_t line,
                                  int64_t column, const std::string& message);
[[noreturn]] inline void ThrowInputError(const std::string& path,
                                         const std::string& message) {
  ThrowInputError(path, 0, 0, message);
}

}  // namespace nullspace

#endif  // NULLSPACE_BASE_ERROR_H_
