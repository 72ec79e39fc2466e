#include "case_runner.h"

#include <atomic>
#include <thread>
#include <vector>

namespace magchain::verification {

void run_cases_in_parallel(std::size_t count,
                           const std::function<void(std::size_t, std::mutex&)>& run_case,
                           unsigned workers) {
  if (workers == 0)
    workers = std::max(1u, std::thread::hardware_concurrency());
  std::atomic<std::size_t> next{0};
  std::mutex mutex;
  std::vector<std::thread> threads;
  for (unsigned w = 0; w < workers; ++w)
    threads.emplace_back([&] {
      for (std::size_t k = next++; k < count; k = next++)
        run_case(k, mutex);
    });
  for (auto& t : threads)
    t.join();
}

} // namespace magchain::verification
