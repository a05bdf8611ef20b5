// SPDX-License-Identifier: GPL-3.0-or-later
// Progress of a long experiment on stderr: a bar redrawn in place on a terminal (runs done, share,
// successes, elapsed time and ETA), a plain line per tenth of the runs otherwise (logs, CI).
#pragma once

#include <chrono>
#include <cstddef>
#include <cstdio>
#include <string>

namespace fuzzynav::experiment {

class Progress {
 public:
  // `label` starts the plain lines ("bench: 3/12 runs ..."); `quiet` silences everything.
  Progress(std::string label, std::size_t total, bool quiet, std::FILE* stream = stderr);

  void finished(bool success);
  double seconds() const;

 private:
  using Clock = std::chrono::steady_clock;
  std::string label_;
  std::size_t total_, done_ = 0, successes_ = 0, last_tenth_ = 0;
  bool quiet_, tty_;
  std::FILE* stream_;
  Clock::time_point start_;
  double last_draw_ = -1.0;
};

// "m:ss" for a number of seconds.
std::string clock_text(double seconds);

}  // namespace fuzzynav::experiment
