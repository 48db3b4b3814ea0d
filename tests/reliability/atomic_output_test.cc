// No lost data: `solve` never replaces an existing model with a partial one,
// even when killed (SIGKILL) part way, and `predict` / `generate` leave an
// existing output untouched when they fail.
#include <gtest/gtest.h>
#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <cmath>
#include <random>
#include <string>
#include <thread>

#include "datasets/csv.h"
#include "models/model_file.h"
#include "tests/reliability/reliability_util.h"
#include "tests/test_util.h"

namespace nullspace {
namespace {

using testing::FailsCleanly;
using testing::FileExists;
using testing::FreshDir;
using testing::ListDir;
using testing::ReadFile;
using testing::RunApp;
using testing::WriteSmallModel;

// Every file in `dir` is one of `allowed` or a hidden temporary file of
// AtomicFile (".NAME.tmp.*"), which a kill may leave behind.
::testing::AssertionResult OnlyExpectedFiles(
    const std::string& dir, const std::vector<std::string>& allowed) {
  for (const std::string& name : ListDir(dir)) {
    bool ok =
        name.rfind(".", 0) == 0 && name.find(".tmp.") != std::string::npos;
    for (const std::string& a : allowed) ok = ok || name == a;
    if (!ok) return ::testing::AssertionFailure() << "unexpected file " << name;
  }
  return ::testing::AssertionSuccess();
}

// Noise-free 2-D training data u = N ∇φ with random 1-D constraints, large
// enough that solving it takes a while.
void WriteTrainingData(const std::string& path, int samples) {
  std::mt19937 random(3);
  std::uniform_real_distribution<double> uniform(-1.0, 1.0);
  RowMatrix values(samples, 8);
  for (int n = 0; n < samples; ++n) {
    const double x1 = uniform(random), x2 = uniform(random);
    const double a1 = -x1 + 0.5 * x2, a2 = -x2;  // some smooth field
    const double angle = 3.14159 * uniform(random);
    const double c = std::cos(angle), s = std::sin(angle);
    // N = I − ĉĉᵀ for the constraint direction ĉ = (c, s).
    const double n11 = 1 - c * c, n12 = -c * s, n22 = 1 - s * s;
    values.row(n) << x1, x2, n11 * a1 + n12 * a2, n12 * a1 + n22 * a2, n11, n12,
        n12, n22;
  }
  WriteCsv(path, {"x1", "x2", "u1", "u2", "N1_1", "N1_2", "N2_1", "N2_2"},
           values);
}

TEST(AtomicOutput, KilledSolveLeavesTheOldModel) {
  const std::string dir = FreshDir("killed_solve");
  WriteTrainingData(dir + "/train.csv", 5000);
  testing::WriteTempFile(
      "killed_solve/problem.yaml",
      "data: train.csv\nmethod: potential\nprojection: known\n"
      "model:\n  centres: 50\n  width: 0.3\n  regularization: 1e-6\n"
      "output: model.json\n");
  const std::string model = dir + "/model.json";
  WriteSmallModel(model, 2);
  const std::string old_model = ReadFile(model);
  const std::vector<std::string> inputs = {"train.csv", "problem.yaml",
                                           "model.json"};

  // Kill at growing delays until one run finishes by itself.
  int kills = 0;
  bool finished = false;
  for (double delay = 0.005; delay < 60.0 && !finished; delay *= 1.5) {
    const pid_t child = fork();
    ASSERT_GE(child, 0);
    if (child == 0) {
      const std::string problem = dir + "/problem.yaml";
      freopen("/dev/null", "w", stdout);
      freopen((dir + "/../killed_solve.err").c_str(), "w", stderr);
      execl(NULLSPACE_APP, NULLSPACE_APP, "solve", problem.c_str(),
            static_cast<char*>(nullptr));
      _exit(127);
    }
    int status = 0;
    const auto start = std::chrono::steady_clock::now();
    pid_t done = 0;
    while ((done = waitpid(child, &status, WNOHANG)) == 0 &&
           std::chrono::steady_clock::now() - start <
               std::chrono::duration<double>(delay)) {
      std::this_thread::sleep_for(std::chrono::milliseconds(2));
    }
    if (done == 0) {
      kill(child, SIGKILL);
      ASSERT_EQ(waitpid(child, &status, 0), child);
      EXPECT_TRUE(OnlyExpectedFiles(dir, inputs)) << "after " << delay << " s";
      if (ReadFile(model) != old_model) {
        // Killed after the atomic rename, before exiting: the new model must
        // then be whole.
        EXPECT_EQ(ReadModelFile(model).dim(), 2)
            << "after a kill at " << delay << " s";
        finished = true;
        break;
      }
      ++kills;
      continue;
    }
    // It finished: either it solved (a new, valid model) or the method is
    // not available in this build.
    ASSERT_TRUE(WIFEXITED(status));
    const std::string err = ReadFile(dir + "/../killed_solve.err");
    if (WEXITSTATUS(status) != 0 &&
        err.find("not available yet") != std::string::npos) {
      GTEST_SKIP() << "method 'potential' not in this build: " << err;
    }
    ASSERT_EQ(WEXITSTATUS(status), 0) << err;
    EXPECT_NE(ReadFile(model), old_model);
    EXPECT_EQ(ReadModelFile(model).dim(), 2);
    finished = true;
  }
  RecordProperty("kills", kills);
  EXPECT_TRUE(finished);
  EXPECT_GE(kills, 1) << "the solve finished before the first kill";
}

TEST(AtomicOutput, FailedPredictKeepsTheOldOutput) {
  const std::string dir = FreshDir("failed_predict");
  // Weights of 1e308 make the prediction overflow: an error after reading.
  const std::string model = WriteSmallModel(dir + "/model.json", 2, 1e308);
  const std::string points = dir + "/points.csv";
  WriteCsv(points, {"x1", "x2"}, RowMatrix::Constant(3, 2, 0.2));
  const std::string out = dir + "/out.csv";
  testing::WriteTempFile("failed_predict/out.csv", "precious\n");
  const testing::AppResult result =
      RunApp("predict --model '" + model + "' --input '" + points +
             "' --output '" + out + "'");
  EXPECT_TRUE(FailsCleanly(result, points));
  EXPECT_EQ(ReadFile(out), "precious\n");
  EXPECT_TRUE(OnlyExpectedFiles(dir, {"model.json", "points.csv", "out.csv"}));
  EXPECT_EQ(ListDir(dir).size(), 3u) << "a temporary file was left behind";
}

TEST(AtomicOutput, UnwritableOutputIsAnError) {
  const std::string dir = FreshDir("unwritable");
  const std::string model = WriteSmallModel(dir + "/model.json", 2);
  const std::string points = dir + "/points.csv";
  WriteCsv(points, {"x1", "x2"}, RowMatrix::Constant(1, 2, 0.2));
  for (const std::string& out :
       {dir + "/no/such/folder/out.csv", dir, std::string("/proc/out.csv")}) {
    const testing::AppResult result =
        RunApp("predict --model '" + model + "' --input '" + points +
               "' --output '" + out + "'");
    EXPECT_TRUE(FailsCleanly(result, out));
  }
  EXPECT_EQ(ListDir(dir).size(), 2u);
}

TEST(AtomicOutput, FailedGenerateKeepsTheOldOutput) {
  const std::string dir = FreshDir("failed_generate");
  const std::string out = dir + "/data.csv";
  testing::WriteTempFile("failed_generate/data.csv", "precious\n");
  for (const std::string& arguments :
       {"generate no-such-preset --output '" + out + "'",
        "generate --output '" + out + "' --no-such-flag=1"}) {
    const testing::AppResult result = RunApp(arguments);
    EXPECT_EQ(result.status, 1) << result.err;
    EXPECT_EQ(result.signal, 0);
    EXPECT_EQ(result.err.rfind("error: ", 0), 0u) << result.err;
    EXPECT_EQ(ReadFile(out), "precious\n");
  }
  EXPECT_EQ(ListDir(dir).size(), 1u);
  // Noise so large that u overflows: nothing is written (the CSV format has
  // no inf, the file would not read back).
  const testing::AppResult result =
      RunApp("generate toy --noise 1e308 --output '" + out + "'");
  EXPECT_TRUE(FailsCleanly(result, out));
  EXPECT_NE(result.err.find("not finite"), std::string::npos) << result.err;
  EXPECT_EQ(ReadFile(out), "precious\n");
  EXPECT_EQ(ListDir(dir).size(), 1u);
}

TEST(AtomicOutput, FailedSolveKeepsTheOldModel) {
  const std::string dir = FreshDir("failed_solve");
  testing::WriteTempFile("failed_solve/train.csv", "x1,u1\n0,0\n1,0\n");
  testing::WriteTempFile("failed_solve/problem.yaml",
                         "data: train.csv\nmethod: potential\n"
                         "projection: known\noutput: model.json\n");
  const std::string model = WriteSmallModel(dir + "/model.json", 2);
  const std::string old_model = ReadFile(model);
  const testing::AppResult result = RunApp("solve '" + dir + "/problem.yaml'");
  EXPECT_TRUE(FailsCleanly(result, "train.csv"));  // no N columns
  EXPECT_EQ(ReadFile(model), old_model);
  EXPECT_EQ(ListDir(dir).size(), 3u);
}

}  // namespace
}  // namespace nullspace
