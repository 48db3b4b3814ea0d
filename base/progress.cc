#include "base/progress.h"

#include <unistd.h>

#include <cstdio>
#include <cstdlib>

#include "base/stopwatch.h"

namespace nullspace::internal {
namespace {

// Seconds before the first draw: 1, or NULLSPACE_PROGRESS_DELAY (tests).
std::chrono::duration<double> FirstDrawDelay() {
  static const double seconds = [] {
    const char* text = std::getenv("NULLSPACE_PROGRESS_DELAY");
    char* end = nullptr;
    const double value = text != nullptr ? std::strtod(text, &end) : 1.0;
    return end != text && value >= 0.0 ? value : 1.0;
  }();
  return std::chrono::duration<double>(seconds);
}

ProgressSink& Sink() {
  static ProgressSink sink;
  return sink;
}

}  // namespace

void SetProgressSink(ProgressSink sink) { Sink() = std::move(sink); }

Progress::Progress(std::string label, int64_t total, std::string unit)
    : label_(std::move(label)),
      unit_(std::move(unit)),
      total_(total),
      enabled_(!label_.empty() && (Sink() || isatty(STDERR_FILENO) == 1)),
      start_(std::chrono::steady_clock::now()),
      last_draw_(start_) {}

Progress::~Progress() { Finish(); }

void Progress::Advance(int64_t done) { Set(done_ + done); }

void Progress::Set(int64_t done) {
  done_ = done;
  MaybeDraw();
}

std::string Progress::Line() const {
  const double seconds = SecondsSince(start_);
  const double rate =
      seconds > 0.0 ? static_cast<double>(done_) / seconds : 0.0;
  char text[256];
  if (total_ > 0) {
    const double left =
        rate > 0.0 ? static_cast<double>(total_ - done_) / rate : 0.0;
    std::snprintf(
        text, sizeof(text), "%s %3.0f%%  %lld/%lld %s  %.2g/s  %.0f s left",
        label_.c_str(),
        100.0 * static_cast<double>(done_) / static_cast<double>(total_),
        static_cast<long long>(done_), static_cast<long long>(total_),
        unit_.c_str(), rate, left);
  } else if (unit_.empty()) {
    std::snprintf(text, sizeof(text), "%s  %.0f s", label_.c_str(), seconds);
  } else {
    std::snprintf(text, sizeof(text), "%s  %lld %s  %.2g/s", label_.c_str(),
                  static_cast<long long>(done_), unit_.c_str(), rate);
  }
  return text;
}

void Progress::MaybeDraw() {
  if (!enabled_ || finished_) return;
  const auto now = std::chrono::steady_clock::now();
  // Work shorter than a second draws nothing; then a few redraws a second.
  if (!drawn_ && now - start_ < FirstDrawDelay()) return;
  if (drawn_ && now - last_draw_ < std::chrono::milliseconds(200)) return;
  last_draw_ = now;
  drawn_ = true;
  if (Sink()) {
    Sink()(Line(), false);
    return;
  }
  std::fprintf(stderr, "\r%s\033[K", Line().c_str());
  std::fflush(stderr);
}

void Progress::Finish() {
  if (finished_) return;
  if (enabled_ && drawn_ && Sink()) {
    Sink()(Line(), true);
  } else if (enabled_ && drawn_) {
    std::fprintf(stderr, "\r%s\033[K\n", Line().c_str());
    std::fflush(stderr);
  }
  finished_ = true;
}

ProgressTicker::ProgressTicker(std::string label)
    : progress_(std::move(label), 0, "") {
  if (!progress_.enabled()) return;  // no line: no thread
  thread_ = std::thread([this] {
    std::unique_lock<std::mutex> lock(mutex_);
    while (!stop_.wait_for(lock, std::chrono::milliseconds(200),
                           [this] { return stopping_; })) {
      progress_.Set(0);
    }
  });
}

ProgressTicker::~ProgressTicker() {
  {
    std::lock_guard<std::mutex> lock(mutex_);
    stopping_ = true;
  }
  stop_.notify_all();
  if (thread_.joinable()) thread_.join();
  progress_.Finish();
}

}  // namespace nullspace::internal
