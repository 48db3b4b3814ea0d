// printf-style formatting into a std::string, for the solvers' reports:
//
//   out << "width " << Format("%.4g", width);
#ifndef NULLSPACE_BASE_FORMAT_H_
#define NULLSPACE_BASE_FORMAT_H_

#include <string>

namespace nullspace::internal {

// `format` with `...` as std::snprintf formats them, whatever the length.
std::string Format(const char* format, ...)
    __attribute__((format(printf, 1, 2)));

}  // namespace nullspace::internal

#endif  // NULLSPACE_BASE_FORMAT_H_
