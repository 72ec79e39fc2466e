// One progress line on stderr: percent, simulated time, steps/s, ETA. On a terminal it
// is redrawn in place every second; otherwise a new line every 30 s (logs stay short).
#pragma once

#include <chrono>
#include <string>

namespace magchain {

class ProgressReporter {
public:
  ProgressReporter(double end_time, double interval_seconds = 0);
  void update(long step, double time);
  void finish(long step, double time);

private:
  void print(long step, double time, bool final);
  double end_time_;
  double interval_;
  bool terminal_;
  std::chrono::steady_clock::time_point start_, last_;
  long last_step_ = 0;
};

} // namespace magchain
