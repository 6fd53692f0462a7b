// Progress reporting: a carriage-return line on a terminal, a plain log line
// every `log_every` seconds otherwise. Rates are over the last interval (an
// average since the start would hide a run slowed by a shared machine).
#pragma once
#include <unistd.h>

#include <algorithm>
#include <cstdio>
#include <string>

namespace tumbler {

class Progress {
 public:
  explicit Progress(double log_every = 10.0) : tty_(isatty(fileno(stdout))), log_every_(log_every) {}
  // Whether a line is due at wall time `now` (so callers format only then).
  bool due(double now) const { return now - last_ >= (tty_ ? 0.5 : log_every_); }
  // Print; `now` in wall seconds since start.
  void update(double now, const std::string& line) {
    last_ = now;
    if (tty_) std::printf("\r%-110s", line.c_str());
    else std::printf("%s\n", line.c_str());
    std::fflush(stdout);
  }
  // Steps per wall second since the previous line (call before update()).
  double recent_rate(double now, long steps) {
    const double r = (steps - last_steps_) / std::max(1e-9, now - last_rate_time_);
    last_steps_ = steps;
    last_rate_time_ = now;
    return r;
  }
  void finish() { if (tty_) std::printf("\n"); std::fflush(stdout); }

 private:
  bool tty_;
  double log_every_;
  long last_steps_ = 0;
  double last_rate_time_ = 0;
  double last_ = 0;  // the first line comes one interval in: a rate over one step means nothing
};

}  // namespace tumbler
