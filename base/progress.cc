#include "base/progress.h"

#include <unistd.h>

#include <cstdio>

namespace nullspace {

Progress::Progress(std::string label, int64_t total, std::string unit)
    : label_(std::move(label)),
      unit_(std::move(unit)),
      total_(total),
      enabled_(isatty(STDERR_FILENO) == 1),
      start_(std::chrono::steady_clock::now()),
      last_draw_(start_) {}

Progress::~Progress() { Finish(); }

void Progress::Advance(int64_t done) { Set(done_ + done); }

void Progress::Set(int64_t done) {
  done_ = done;
  MaybeDraw();
}

std::string Progress::Line() const {
  const double seconds =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - start_)
          .count();
  const double rate = seconds > 0.0 ? static_cast<double>(done_) / seconds : 0.0;
  char text[256];
  if (total_ > 0) {
    const double left =
        rate > 0.0 ? static_cast<double>(total_ - done_) / rate : 0.0;
    std::snprintf(text, sizeof(text), "%s %3.0f%%  %lld/%lld %s  %.2g/s  %.0f s left",
                  label_.c_str(), 100.0 * static_cast<double>(done_) / static_cast<double>(total_),
                  static_cast<long long>(done_), static_cast<long long>(total_),
                  unit_.c_str(), rate, left);
  } else {
    std::snprintf(text, sizeof(text), "%s  %lld %s  %.2g/s", label_.c_str(),
                  static_cast<long long>(done_), unit_.c_str(), rate);
  }
  return text;
}

void Progress::MaybeDraw() {
  if (!enabled_ || finished_) return;
  const auto now = std::chrono::steady_clock::now();
  if (drawn_ && now - last_draw_ < std::chrono::milliseconds(200)) return;
  last_draw_ = now;
  drawn_ = true;
  std::fprintf(stderr, "\r%s\033[K", Line().c_str());
  std::fflush(stderr);
}

void Progress::Finish() {
  if (finished_) return;
  if (enabled_ && drawn_) {
    std::fprintf(stderr, "\r%s\033[K\n", Line().c_str());
    std::fflush(stderr);
  }
  finished_ = true;
}

}  // namespace nullspace
