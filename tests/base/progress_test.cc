#include "base/progress.h"

#include <gtest/gtest.h>

#include <chrono>
#include <cstdlib>
#include <string>
#include <thread>
#include <utility>
#include <vector>

namespace nullspace {

using internal::Progress;
using internal::ProgressTicker;
using internal::SetProgressSink;

namespace {

TEST(Progress, LineShowsCountPercentageAndTimeLeft) {
  Progress progress("generate", 200, "samples");
  progress.set_enabled(false);
  progress.Advance(50);
  const std::string line = progress.Line();
  EXPECT_NE(line.find("generate  25%"), std::string::npos) << line;
  EXPECT_NE(line.find("50/200 samples"), std::string::npos) << line;
  EXPECT_NE(line.find("s left"), std::string::npos) << line;
}

TEST(Progress, UnknownTotalShowsCountOnly) {
  Progress progress("read", 0, "rows");
  progress.set_enabled(false);
  progress.Set(7);
  EXPECT_NE(progress.Line().find("read  7 rows"), std::string::npos);
  EXPECT_EQ(progress.Line().find("left"), std::string::npos);
}

// ctest runs each test in a process of its own: the delay is read once.
TEST(Progress, SinkReceivesTheLinesAndTheLastOne) {
  setenv("NULLSPACE_PROGRESS_DELAY", "0", 1);
  std::vector<std::pair<std::string, bool>> lines;
  SetProgressSink([&lines](const std::string& line, bool last) {
    lines.emplace_back(line, last);
  });
  {
    Progress progress("generate: simulating", 10, "samples");
    progress.Set(4);
    progress.Set(10);
  }
  {
    ProgressTicker ticker("solve: final fit");
    std::this_thread::sleep_for(std::chrono::milliseconds(700));
  }
  SetProgressSink(nullptr);
  unsetenv("NULLSPACE_PROGRESS_DELAY");
  ASSERT_GE(lines.size(), 4u);
  EXPECT_NE(lines[0].first.find("generate: simulating  40%  4/10 samples"),
            std::string::npos)
      << lines[0].first;
  EXPECT_FALSE(lines[0].second);
  EXPECT_NE(lines[1].first.find("100%  10/10"), std::string::npos);
  EXPECT_TRUE(lines[1].second);
  // The ticker's own thread redrew it, then its last line.
  EXPECT_EQ(lines[2].first.rfind("solve: final fit  ", 0), 0u);
  EXPECT_EQ(lines[2].first.back(), 's') << lines[2].first;
  EXPECT_FALSE(lines[2].second);
  EXPECT_EQ(lines.back().first.rfind("solve: final fit", 0), 0u);
  EXPECT_TRUE(lines.back().second);
}

TEST(Progress, EmptyLabelDrawsNothing) {
  setenv("NULLSPACE_PROGRESS_DELAY", "0", 1);
  int calls = 0;
  SetProgressSink([&calls](const std::string&, bool) { ++calls; });
  {
    Progress progress("", 10, "samples");
    progress.Set(10);
  }
  SetProgressSink(nullptr);
  unsetenv("NULLSPACE_PROGRESS_DELAY");
  EXPECT_EQ(calls, 0);
}

}  // namespace
}  // namespace nullspace
