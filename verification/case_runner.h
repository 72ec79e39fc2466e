// Runs independent cases of a study concurrently, one per core (each case small enough
// to run on one thread), with progress lines on stderr: each case's start and end, and
// every 30 s (10 s on a terminal) the running cases with their elapsed time and the ETA.
#pragma once

#include "src/run/simulation.h"

#include <functional>
#include <mutex>
#include <string>

namespace magchain::verification {

/// Calls run_case(k) for k = 0..count-1 on `workers` threads (0: all cores); run_case is
/// responsible for its own output, guarded by the mutex passed to it. `label(k)` names
/// case k in the progress lines (empty: "case k+1").
void run_cases_in_parallel(std::size_t count,
                           const std::function<void(std::size_t, std::mutex&)>& run_case,
                           unsigned workers = 0,
                           const std::function<std::string(std::size_t)>& label = {});

/// From inside run_case: the case's simulated time of `end_time` (e.g. from a per-step
/// callback of the run), shown in the progress lines and used for the ETA. Does nothing
/// outside run_cases_in_parallel.
void report_case_time(double time, double end_time);

/// Attached to a case's run (RunOptions::observers): reports its simulated time after every
/// step, for the progress lines.
class CaseTimeReport : public RunObserver {
public:
  explicit CaseTimeReport(double end_time) : end_time_(end_time) {}
  bool after_step(long, double time) override {
    report_case_time(time, end_time_);
    return false;
  }

private:
  double end_time_;
};

/// A study's case run, from inside run_case: no files, no printing, and its simulated time in
/// the progress lines (a CaseTimeReport after `options`' own observers).
inline RunResult simulate_case(const Scene& scene, RunOptions options = {}) {
  CaseTimeReport time_report(scene.end_time());
  options.observers.push_back(&time_report);
  options.write_files = false;
  options.print = false;
  return simulate(scene, options);
}

} // namespace magchain::verification
