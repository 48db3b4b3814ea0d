// A progress line for long work (solve over large data, generate, simulate):
//
//   solve: fitting  41%  412000/1000000 samples  1.9e+05/s  3 s left
//
// redrawn in place on standard error at most a few times a second, and only
// when standard error is a terminal (quiet in pipes, logs and CI). Nothing is
// drawn during the first second (NULLSPACE_PROGRESS_DELAY=SECONDS changes
// it), so short work leaves no line behind.
//
//   Progress progress("generate", total_samples, "samples");
//   for (...) { ...; progress.Advance(batch); }
//   progress.Finish();
#ifndef NULLSPACE_BASE_PROGRESS_H_
#define NULLSPACE_BASE_PROGRESS_H_

#include <chrono>
#include <condition_variable>
#include <cstdint>
#include <functional>
#include <mutex>
#include <string>
#include <thread>

namespace nullspace::internal {

// Where progress lines go instead of a terminal (Python's logging, say):
// called with each line as it would be drawn, `last` on the final one, from
// the thread doing the work. Set once, before any work; empty (the default):
// standard error, when it is a terminal.
using ProgressSink = std::function<void(const std::string& line, bool last)>;
void SetProgressSink(ProgressSink sink);

class Progress {
 public:
  // `total` may be 0 when unknown (no percentage or time left then); an
  // empty `unit` shows the time elapsed only. An empty `label` draws nothing
  // (a library caller that asked for no line).
  Progress(std::string label, int64_t total, std::string unit);
  ~Progress();  // Finish()es
  Progress(const Progress&) = delete;
  Progress& operator=(const Progress&) = delete;

  void Advance(int64_t done = 1);
  void Set(int64_t done);
  void Finish();

  // Forces drawing even when not on a terminal (tests), or silences it.
  void set_enabled(bool enabled) { enabled_ = enabled; }
  bool enabled() const { return enabled_; }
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

// A progress line for one long call that cannot count its steps (a
// factorisation, a multi-threaded sum): "solve: final fit  12 s", redrawn by
// a thread of its own until the ticker is destroyed.
//
//   { ProgressTicker ticker("solve: final fit"); Accumulate(...); }
class ProgressTicker {
 public:
  explicit ProgressTicker(std::string label);
  ~ProgressTicker();
  ProgressTicker(const ProgressTicker&) = delete;
  ProgressTicker& operator=(const ProgressTicker&) = delete;

 private:
  Progress progress_;
  std::mutex mutex_;
  std::condition_variable stop_;
  bool stopping_ = false;
  std::thread thread_;
};

}  // namespace nullspace::internal

#endif  // NULLSPACE_BASE_PROGRESS_H_
