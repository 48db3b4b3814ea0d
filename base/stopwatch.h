// Wall-clock seconds for reports: SecondsSince(start) with start taken from
// std::chrono::steady_clock::now(); SecondsBetween(start, end) for two such
// times.
#ifndef NULLSPACE_BASE_STOPWATCH_H_
#define NULLSPACE_BASE_STOPWATCH_H_

#include <chrono>

namespace nullspace::internal {

inline double SecondsBetween(std::chrono::steady_clock::time_point start,
                             std::chrono::steady_clock::time_point end) {
  return std::chrono::duration<double>(end - start).count();
}

inline double SecondsSince(std::chrono::steady_clock::time_point start) {
  return SecondsBetween(start, std::chrono::steady_clock::now());
}

}  // namespace nullspace::internal

#endif  // NULLSPACE_BASE_STOPWATCH_H_
