// One version number: project(VERSION) → nullspace/version.h → the app.
#include <gtest/gtest.h>

#include <string>

#include "tests/test_util.h"
#include <nullspace/version.h>

namespace nullspace {
namespace {

TEST(VersionTest, HeaderHoldsTheProjectVersion) {
  EXPECT_EQ(std::string(kVersion),
            std::to_string(NULLSPACE_VERSION_MAJOR) + "." +
                std::to_string(NULLSPACE_VERSION_MINOR) + "." +
                std::to_string(NULLSPACE_VERSION_PATCH));
}

TEST(VersionTest, AppPrintsTheGeneratedVersion) {
  const test::AppResult r = test::RunApp("--version");
  EXPECT_EQ(r.status, 0) << r.err;
  EXPECT_EQ(r.out, "nullspace " + std::string(kVersion) + "\n");
}

}  // namespace
}  // namespace nullspace
