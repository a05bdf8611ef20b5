// SPDX-License-Identifier: GPL-3.0-or-later
#include "experiment/progress.hpp"

#include <unistd.h>

#include <cmath>

namespace fuzzynav::experiment {

std::string clock_text(double seconds) {
  const long total = std::lround(seconds);
  char buffer[32];
  std::snprintf(buffer, sizeof buffer, "%ld:%02ld", total / 60, total % 60);
  return buffer;
}

Progress::Progress(std::string label, std::size_t total, bool quiet, std::FILE* stream)
    : label_(std::move(label)),
      total_(total),
      quiet_(quiet),
      tty_(::isatty(::fileno(stream)) == 1),
      stream_(stream),
      start_(Clock::now()) {}

double Progress::seconds() const { return std::chrono::duration<double>(Clock::now() - start_).count(); }

void Progress::finished(bool success) {
  ++done_;
  successes_ += success;
  if (quiet_ || total_ == 0) return;
  const double elapsed = seconds();
  const double eta =
      done_ > 0 ? elapsed / static_cast<double>(done_) * static_cast<double>(total_ - done_) : 0.0;
  if (tty_) {
    if (done_ < total_ && elapsed - last_draw_ < 0.1) return;
    last_draw_ = elapsed;
    constexpr int kWidth = 30;
    const int filled = static_cast<int>(kWidth * done_ / total_);
    std::fprintf(stream_, "\r[%s%s] %zu/%zu %3.0f%%  %zu ok  %s elapsed  ETA %s ",
                 std::string(filled, '#').c_str(), std::string(kWidth - filled, '.').c_str(), done_, total_,
                 100.0 * done_ / total_, successes_, clock_text(elapsed).c_str(), clock_text(eta).c_str());
    if (done_ == total_) std::fprintf(stream_, "\n");
    std::fflush(stream_);
  } else {
    const std::size_t tenth = 10 * done_ / total_;
    if (tenth == last_tenth_ && done_ < total_) return;
    last_tenth_ = tenth;
    std::fprintf(stream_, "%s: %zu/%zu runs (%.0f%%), %zu succeeded, %s elapsed, ETA %s\n", label_.c_str(),
                 done_, total_, 100.0 * done_ / total_, successes_, clock_text(elapsed).c_str(),
                 clock_text(eta).c_str());
  }
}

}  // namespace fuzzynav::experiment
