#include "base/parallel_for.h"

#include <algorithm>
#include <exception>
#include <system_error>
#include <thread>
#include <vector>

namespace nullspace::internal {

int ResolveThreads(int requested) {
  if (requested > 0) return requested;
  const unsigned hardware = std::thread::hardware_concurrency();
  return hardware > 0 ? static_cast<int>(hardware) : 1;
}

int ParallelWorkers(int64_t count, int threads, int64_t min_per_worker) {
  const int64_t most = count / std::max<int64_t>(min_per_worker, 1);
  return static_cast<int>(
      std::clamp<int64_t>(most, 1, ResolveThreads(threads)));
}

void RunWorkers(int workers, const std::function<void(int)>& body) {
  if (workers <= 1) {
    body(0);
    return;
  }
  std::vector<std::exception_ptr> failures(workers);
  auto run = [&](int w) {
    try {
      body(w);
    } catch (...) {
      failures[w] = std::current_exception();
    }
  };
  std::vector<std::thread> threads;
  threads.reserve(workers - 1);
  int started = 1;
  try {
    for (; started < workers; ++started) threads.emplace_back(run, started);
  } catch (const std::system_error&) {
    // No thread to be had: the rest run here.
  }
  for (int w = started; w < workers; ++w) run(w);
  run(0);
  for (std::thread& thread : threads) thread.join();
  for (const std::exception_ptr& failure : failures) {
    if (failure) std::rethrow_exception(failure);
  }
}

}  // namespace nullspace::internal
