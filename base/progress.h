// A progress line for long work (solve over large data, generate, simulate):
//
//   solve: fitting  41%  412000/1000000 samples  1.9e+05/s  3 s left
//
// redrawn in place on standard error at most a few times a second, and only
// when standard error is a terminal (quiet in pipes, logs and CI).
//
//   Progress progress("generate", total_samples, "samples");
//   for (...) { ...; progress.Advance(batch); }
//   progress.Finish();
#ifndef NULLSPACE_BASE_PROGRESS_H_
#define NULLSPACE_BASE_PROGRESS_H_

#include <chrono>
#include <cstdint>
#include <string>

namespace nullspace {

class Progress {
 public:
  // `total` may be 0 when unknown (no percentage or time left then).
  Progress(std::string label, int64_t total, std::string unit);
  ~Progress();  // Finish()es
  Progress(const Progress&) = delete;
  Progress& operator=(const Progress&) = delete;

  void Advance(int64_t done = 1);
  void Set(int64_t done);
  void Finish();

  // Forces drawing even when not on a terminal (tests), or silences it.
  void set_enabled(bool enabled) { enabled_ = enabled; }
  // The text of the line as it would be drawn now.
  std::string Line() const;

 private:
  void MaybeDraw();

  std::string label_;
  std::string unit_;
  int64_t total_;
  int64_t done_ = 0;
  bool enabled_;
  bool drawn_ = false;
  bool finished_ = false;
  std::chrono::steady_clock::time_point start_;
  std::chrono::steady_clock::time_point last_draw_;
};

}  // namespace nullspace

#endif  // NULLSPACE_BASE_PROGRESS_H_
