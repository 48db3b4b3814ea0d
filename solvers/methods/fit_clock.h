// The wall and CPU time of a learner's own fit (a solve also starts, reads
// and writes), as the report line `  fit: W s (CPU C s)` that
// bench/raw_learning_benchmark.py reads.
//
//   const FitClock clock;                 // starts timing
//   const ComponentFit fit = FitComponent(spec, data);
//   const std::string line = clock.ReportLine();
#ifndef NULLSPACE_SOLVERS_METHODS_FIT_CLOCK_H_
#define NULLSPACE_SOLVERS_METHODS_FIT_CLOCK_H_

#include <chrono>
#include <ctime>
#include <string>

namespace nullspace {

class FitClock {
 public:
  FitClock();
  double WallSeconds() const;
  // All threads' CPU time of the process since construction.
  double CpuSeconds() const;
  // "  fit: W s (CPU C s)\n".
  std::string ReportLine() const;

 private:
  std::chrono::steady_clock::time_point wall_start_;
  std::clock_t cpu_start_;
};

}  // namespace nullspace

#endif  // NULLSPACE_SOLVERS_METHODS_FIT_CLOCK_H_
