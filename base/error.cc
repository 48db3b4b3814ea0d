#include "base/error.h"

namespace nullspace {

std::string Where(const std::string& path, int64_t line, int64_t column) {
  std::string where = path.empty() ? std::string("<input>") : path;
  if (line > 0) {
    where += ":" + std::to_string(line);
    if (column > 0) where += ":" + std::to_string(column);
  }
  return where;
}

void ThrowInputError(const std::string& path, int64_t line, int64_t column,
                     const std::string& message) {
  throw InputError(Where(path, line, column) + ": " + message);
}

}  // namespace nullspace
