#include "base/parallel_for.h"

#include <gtest/gtest.h>

#include <atomic>
#include <future>
#include <mutex>
#include <set>
#include <stdexcept>
#include <thread>
#include <vector>

namespace nullspace {

using internal::OverlapLaunch;
using internal::ParallelFor;
using internal::ParallelWorkers;
using internal::ResolveThreads;
using internal::RunWorkers;

namespace {

TEST(ParallelForTest, ResolveThreadsKeepsACountAndMapsAutoToTheCores) {
  EXPECT_EQ(ResolveThreads(1), 1);
  EXPECT_EQ(ResolveThreads(7), 7);
  const int cores =
      static_cast<int>(std::max(1u, std::thread::hardware_concurrency()));
  EXPECT_EQ(ResolveThreads(0), cores);
  EXPECT_EQ(ResolveThreads(-1), cores);
}

TEST(ParallelForTest, WorkersAreLimitedByThreadsAndWorkPerWorker) {
  EXPECT_EQ(ParallelWorkers(1000, 4, 100), 4);
  EXPECT_EQ(ParallelWorkers(250, 4, 100), 2);
  EXPECT_EQ(ParallelWorkers(99, 4, 100), 1);
  EXPECT_EQ(ParallelWorkers(0, 4, 100), 1);
  EXPECT_EQ(ParallelWorkers(1000, 1, 1), 1);
  EXPECT_EQ(ParallelWorkers(5, 8, 0), 5);
}

TEST(ParallelForTest, CoversEveryIndexOnceInContiguousParts) {
  for (int threads : {1, 2, 3, 5}) {
    for (int64_t count : {0, 1, 7, 1000, 1001}) {
      std::vector<int> hits(static_cast<size_t>(count), 0);
      std::vector<std::pair<int64_t, int64_t>> parts(
          ParallelWorkers(count, threads, 10), {-1, -1});
      ParallelFor(count, threads, 10,
                  [&](int64_t begin, int64_t end, int worker) {
                    parts[worker] = {begin, end};
                    for (int64_t i = begin; i < end; ++i) ++hits[i];
                  });
      for (int64_t i = 0; i < count; ++i) EXPECT_EQ(hits[i], 1) << i;
      // Worker w has [count·w/W, count·(w+1)/W).
      const int64_t w_count = static_cast<int64_t>(parts.size());
      for (int64_t w = 0; w < w_count; ++w) {
        EXPECT_EQ(parts[w].first, count * w / w_count);
        EXPECT_EQ(parts[w].second, count * (w + 1) / w_count);
      }
    }
  }
}

TEST(ParallelForTest, UsesAtMostThreadsThreadsAndTheCallersForOne) {
  for (int threads : {1, 2, 3}) {
    std::mutex mutex;
    std::set<std::thread::id> ids;
    ParallelFor(100000, threads, 1, [&](int64_t begin, int64_t end) {
      std::lock_guard<std::mutex> lock(mutex);
      for (int64_t i = begin; i < end; i += 1000) {
        ids.insert(std::this_thread::get_id());
      }
    });
    EXPECT_LE(static_cast<int>(ids.size()), threads);
    EXPECT_GE(ids.size(), 1u);
    if (threads == 1) {
      EXPECT_EQ(*ids.begin(), std::this_thread::get_id());
    }
  }
}

TEST(ParallelForTest, RethrowsAWorkersExceptionOnTheCaller) {
  std::atomic<int> finished{0};
  try {
    ParallelFor(4, 4, 1, [&](int64_t begin, int64_t) {
      if (begin == 2) throw std::runtime_error("part 2 failed");
      ++finished;
    });
    FAIL() << "no exception";
  } catch (const std::runtime_error& e) {
    EXPECT_STREQ(e.what(), "part 2 failed");
  }
  EXPECT_EQ(finished.load(), 3);  // the others ran to the end
}

TEST(ParallelForTest, RethrowsTheLowestWorkersException) {
  try {
    RunWorkers(3, [](int w) {
      if (w > 0) throw std::runtime_error("worker " + std::to_string(w));
    });
    FAIL() << "no exception";
  } catch (const std::runtime_error& e) {
    EXPECT_STREQ(e.what(), "worker 1");
  }
}

TEST(ParallelForTest, OverlapRunsDeferredOnOneThread) {
  EXPECT_EQ(OverlapLaunch(1), std::launch::deferred);
  EXPECT_EQ(OverlapLaunch(2), std::launch::async);
  // Deferred: the work runs on the caller, when its result is asked for.
  std::thread::id ran_on;
  auto next = std::async(OverlapLaunch(1),
                         [&ran_on] { ran_on = std::this_thread::get_id(); });
  EXPECT_EQ(ran_on, std::thread::id());
  next.get();
  EXPECT_EQ(ran_on, std::this_thread::get_id());
}

}  // namespace
}  // namespace nullspace
