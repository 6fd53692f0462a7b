// Progress reporting: a carriage-return line on a terminal, a plain log line
// every `log_every` seconds otherwise.
#pragma once
#include <unistd.h>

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
  void finish() { if (tty_) std::printf("\n"); std::fflush(stdout); }

 private:
  bool tty_;
  double log_every_;
  double last_ = -1e300;
};

}  // namespace tumbler
