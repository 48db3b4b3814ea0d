// The one way the library spreads work over threads: `threads` as the
// problem file's `solver.threads` gives it (0: every core), and a range of
// items split into contiguous, equal parts, one per worker.
//
//   ParallelFor(rows, threads, /*min_per_worker=*/2000,
//               [&](int64_t begin, int64_t end) { … rows [begin, end) … });
//
// The split depends only on the item count, `threads` and `min_per_worker`
// (never on timing): worker w of W gets [count·w/W, count·(w+1)/W), so
// per-worker partial results combined in worker order round the same way
// on every run. Worker 0 runs on the calling thread; with one worker no
// thread is started. An exception thrown by a body is rethrown on the
// caller after every worker has finished (the lowest worker's first).
#ifndef NULLSPACE_BASE_PARALLEL_FOR_H_
#define NULLSPACE_BASE_PARALLEL_FOR_H_

#include <cstdint>
#include <functional>
#include <future>
#include <type_traits>
#include <utility>

namespace nullspace::internal {

// The thread count `requested` stands for: itself when positive, otherwise
// (0, auto) the machine's hardware threads, at least 1.
int ResolveThreads(int requested);

// How std::async should run work meant to overlap the caller's (reading the
// next chunk ahead): on a thread of its own, or — with one thread — deferred
// until its result is asked for, so that one thread means one.
inline std::launch OverlapLaunch(int threads) {
  return ResolveThreads(threads) > 1 ? std::launch::async
                                     : std::launch::deferred;
}

// The workers ParallelFor uses for `count` items: ResolveThreads(threads),
// fewer so that each has at least `min_per_worker` items, at least 1.
int ParallelWorkers(int64_t count, int threads, int64_t min_per_worker);

// Runs body(worker) for worker = 0 … workers − 1, worker 0 on the calling
// thread, the others on threads of their own; returns when all have
// finished and rethrows the first exception of the lowest worker.
void RunWorkers(int workers, const std::function<void(int)>& body);

// Calls body(begin, end) — or body(begin, end, worker), for per-worker
// scratch or partial sums indexed by worker < ParallelWorkers(…) — once per
// worker on its contiguous part of [0, count). Every index is covered
// exactly once.
template <typename Body>
void ParallelFor(int64_t count, int threads, int64_t min_per_worker,
                 Body&& body) {
  const int workers = ParallelWorkers(count, threads, min_per_worker);
  RunWorkers(workers, [&](int w) {
    const int64_t begin = count * w / workers;
    const int64_t end = count * (w + 1) / workers;
    if constexpr (std::is_invocable_v<Body&, int64_t, int64_t, int>) {
      body(begin, end, w);
    } else {
      body(begin, end);
    }
  });
}

}  // namespace nullspace::internal

#endif  // NULLSPACE_BASE_PARALLEL_FOR_H_
