#include "solvers/methods/fit_clock.h"

#include <cstdio>

namespace nullspace {

FitClock::FitClock()
    : wall_start_(std::chrono::steady_clock::now()), cpu_start_(std::clock()) {}

double FitClock::WallSeconds() const {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() -
                                       wall_start_)
      .count();
}

double FitClock::CpuSeconds() const {
  return static_cast<double>(std::clock() - cpu_start_) / CLOCKS_PER_SEC;
}

std::string FitClock::ReportLine() const {
  // Both read before formatting, the wall time first.
  const double wall = WallSeconds();
  const double cpu = CpuSeconds();
  char line[96];
  std::snprintf(line, sizeof line, "  fit: %.4f s (CPU %.4f s)\n", wall, cpu);
  return line;
}

}  // namespace nullspace
