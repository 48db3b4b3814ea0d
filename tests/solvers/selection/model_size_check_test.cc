// The up-front memory check of model.centres
// (solvers/selection/model_size_check.h): a centre count whose normal equations
// cannot fit is one error naming the problem file's line and the memory, before
// k-means or any accumulation.
#include <gtest/gtest.h>

#include <string>

#include "solvers/selection/rbf_centres.h"
#include "tests/test_util.h"
#include <nullspace/base/error.h>
#include <nullspace/base/random.h>
#include <nullspace/problems/problem_file.h>
#include <nullspace/solvers/selection/model_size_check.h>

namespace nullspace {

using internal::PlaceRbfCentres;
using internal::RbfCentresOptions;

namespace {

std::string BigProblem() {
  return test::WriteTempFile("model_size_big.yaml",
                             "method: potential\n"
                             "data: data.csv\n"
                             "model:\n"
                             "  centres: 200001\n"
                             "solver:\n"
                             "  threads: 2\n");
}

TEST(ModelSizeCheckTest, KeyLineOfNestedKeys) {
  const std::string path = BigProblem();
  EXPECT_EQ(ProblemKeyLine(path, "model.centres"), 4);
  EXPECT_EQ(ProblemKeyLine(path, "solver.threads"), 6);
  EXPECT_EQ(ProblemKeyLine(path, "model.width"), 0);
  EXPECT_EQ(ProblemKeyLine(path + ".missing", "model.centres"), 0);
}

TEST(ModelSizeCheckTest, TooManyCentresIsOneErrorWithTheMemory) {
  const ProblemSpec spec = ReadProblemFile(BigProblem());
  ASSERT_EQ(*spec.model.centres, 200001);
  // 10⁵ states: the 10⁵ weights' 4 copies of 10¹⁰ doubles are 298 GiB.
  EXPECT_GT(NormalEquationsBytes(100000, 2), 3e11);
  if (PhysicalMemoryBytes() > 3e11) GTEST_SKIP() << "a machine that fits it";
  try {
    CheckNormalEquationsFit(spec, 200001, 100000, 1);
    FAIL() << "no error";
  } catch (const InputError& e) {
    const std::string what = e.what();
    EXPECT_NE(what.find("model_size_big.yaml:4:"), std::string::npos) << what;
    EXPECT_NE(what.find("298 GiB"), std::string::npos) << what;
    EXPECT_NE(what.find("100000 states at most"), std::string::npos) << what;
    EXPECT_EQ(what.find('\n'), std::string::npos) << what;
  }
  // A few states: the count is clamped to them and the system is small.
  EXPECT_NO_THROW(CheckNormalEquationsFit(spec, 200001, 1000, 1));
  // The policy's K·D weights count.
  EXPECT_NO_THROW(CheckNormalEquationsFit(spec, 100, 100000, 7));
  EXPECT_THROW(CheckNormalEquationsFit(spec, 20000, 100000, 7), InputError);
}

TEST(ModelSizeCheckTest, CentrePlacementChecksBeforeKMeans) {
  const ProblemSpec spec = ReadProblemFile(BigProblem());
  Random rng(1);
  if (PhysicalMemoryBytes() > NormalEquationsBytes(60000, 2)) {
    GTEST_SKIP() << "a machine that fits it";
  }
  RowMatrix points(60000, 2);
  for (Eigen::Index i = 0; i < points.size(); ++i)
    points.data()[i] = rng.Uniform(-1.0, 1.0);
  EXPECT_THROW(PlaceRbfCentres(spec, points, 60000, RbfCentresOptions()),
               InputError);
}

}  // namespace
}  // namespace nullspace
