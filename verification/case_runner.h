// Runs independent cases of a study concurrently, one per core (each case small enough
// to run on one thread), reporting each as it finishes.
#pragma once

#include <functional>
#include <mutex>
#include <string>

namespace magchain::verification {

/// Calls run_case(k) for k = 0..count-1 on `workers` threads (0: all cores); run_case is
/// responsible for its own output, guarded by the mutex passed to it.
void run_cases_in_parallel(std::size_t count,
                           const std::function<void(std::size_t, std::mutex&)>& run_case,
                           unsigned workers = 0);

} // namespace magchain::verification
