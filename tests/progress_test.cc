#include "base/progress.h"

#include <gtest/gtest.h>

namespace nullspace {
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

}  // namespace
}  // namespace nullspace
