// Wall-clock seconds for reports: SecondsSince(start) with start taken from
// std::chrono::steady_clock::now().
#ifndef NULLSPACE_BASE_STOPWATCH_H_
#define NULLSPACE_BASE_STOPWATCH_H_

#include <chrono>

namespace nullspace {

inline double SecondsSince(std::chrono::steady_clock::time_point start) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - start)
      .count();
}

}  // namespace nullspace

#endif  // NULLSPACE_BASE_STOPWATCH_H_
