// `mpirun -np P nullspace solve` (docs/scaling.md): the P-process model
// equals the one-process model; a bad shard on another rank is one error
// line, status 1 and no model. Skipped when the app was built without MPI.
#include <gtest/gtest.h>
#include <sys/stat.h>
#include <sys/wait.h>

#include <algorithm>
#include <cstdlib>
#include <sstream>
#include <string>

#include "tests/potential/synthetic_data.h"
#include "tests/test_util.h"
#include <nullspace/datasets/dataset.h>
#include <nullspace/datasets/io/csv.h>
#include <nullspace/models/model_file.h>

namespace nullspace {
namespace {

std::string Folder(const std::string& name) {
  const std::string dir = test::TempDir() + "/" + name;
  mkdir(dir.c_str(), 0755);
  return dir;
}

// 6000 samples in 60 trajectories of 100, in the whole file and in four
// shards of 1500 rows (whole trajectories).
void WriteData(const std::string& dir) {
  test::SyntheticOptions options;
  options.samples = 6000;
  options.dim = 2;
  options.seed = 5;
  Dataset data = MakeSyntheticData(test::SinusoidalPotential, options);
  data.traj.resize(data.size());
  for (int64_t n = 0; n < data.size(); ++n) data.traj[n] = n / 100;
  WriteDataset(dir + "/whole.csv", data);
  for (int k = 0; k < 4; ++k) {
    std::vector<int64_t> rows;
    for (int64_t n = 1500 * k; n < 1500 * (k + 1); ++n) rows.push_back(n);
    WriteDataset(dir + "/part-" + std::to_string(k) + ".csv",
                 data.Subset(rows));
  }
}

void WriteProblem(const std::string& dir, const std::string& name,
                  const std::string& data) {
  test::WriteTempFile(
      dir.substr(test::TempDir().size() + 1) + "/" + name + ".yaml",
      "data: " + data + "\noutput: " + name +
          ".json\nmethod: potential\nmodel:\n  centres: 40\nsolver:\n"
          "  threads: 1\n  linear_solver: normal_equations\n");
}

// `mpirun -np P nullspace ARGUMENTS` (as root, more ranks than cores).
test::AppResult RunMpi(int processes, const std::string& arguments) {
#ifdef NULLSPACE_MPIEXEC
  setenv("OMPI_ALLOW_RUN_AS_ROOT", "1", 1);
  setenv("OMPI_ALLOW_RUN_AS_ROOT_CONFIRM", "1", 1);
  static int counter = 0;
  const std::string stem = test::TempDir() + "/mpi." +
                           std::to_string(getpid()) + "." +
                           std::to_string(counter++);
  const std::string command =
      std::string(NULLSPACE_MPIEXEC) + " --oversubscribe -np " +
      std::to_string(processes) + " " + NULLSPACE_APP + " " + arguments +
      " > " + stem + ".out 2> " + stem + ".err";
  const int raw = std::system(command.c_str());
  test::AppResult result;
  if (raw != -1 && WIFEXITED(raw)) result.status = WEXITSTATUS(raw);
  result.out = test::ReadFile(stem + ".out");
  result.err = test::ReadFile(stem + ".err");
  return result;
#else
  (void)processes;
  (void)arguments;
  return {};
#endif
}

// Largest |a_1(x) − a_2(x)| over a grid, relative to the largest |a_2|.
double PredictionDifference(const std::string& one, const std::string& two) {
  const ModelFile a = ReadModelFile(one);
  const ModelFile b = ReadModelFile(two);
  double difference = 0.0, scale = 0.0;
  for (int i = 0; i <= 20; ++i) {
    for (int j = 0; j <= 20; ++j) {
      const double x[2] = {-1.0 + 0.1 * i, -1.0 + 0.1 * j};
      double pa[2], pb[2];
      a.model->Evaluate(x, pa);
      b.model->Evaluate(x, pb);
      for (int d = 0; d < 2; ++d) {
        difference = std::max(difference, std::abs(pa[d] - pb[d]));
        scale = std::max(scale, std::abs(pb[d]));
      }
    }
  }
  return difference / scale;
}

// Lines of `text` that start with "error:".
int ErrorLines(const std::string& text) {
  std::istringstream in(text);
  int count = 0;
  for (std::string line; std::getline(in, line);)
    count += line.rfind("error:", 0) == 0 ? 1 : 0;
  return count;
}

// GCC says __SANITIZE_ADDRESS__, clang __has_feature(address_sanitizer).
#if defined(__SANITIZE_ADDRESS__)
#define NULLSPACE_MPI_TEST_UNDER_ASAN 1
#elif defined(__has_feature)
#if __has_feature(address_sanitizer)
#define NULLSPACE_MPI_TEST_UNDER_ASAN 1
#endif
#endif

class MpiSolve : public ::testing::Test {
 protected:
  void SetUp() override {
#ifndef NULLSPACE_MPIEXEC
    GTEST_SKIP() << "built without NULLSPACE_MPI";
#endif
#ifdef NULLSPACE_MPI_TEST_UNDER_ASAN
    // Open MPI leaves what it and its plugins allocate to the process's exit
    // (LeakSanitizer cannot even name the unloaded plugins): the processes
    // that mpirun starts here are checked for memory errors, not leaks.
    const char* given = std::getenv("ASAN_OPTIONS");
    const std::string options =
        std::string(given != nullptr ? given : "") + ":detect_leaks=0";
    setenv("ASAN_OPTIONS", options.c_str(), 1);
#endif
  }
};

TEST_F(MpiSolve, ModelOnTwoAndThreeProcessesEqualsOneProcessModel) {
  const std::string dir = Folder("mpi_equal");
  WriteData(dir);
  WriteProblem(dir, "whole", "whole.csv");
  for (int p : {1, 2, 3})
    WriteProblem(dir, "shards" + std::to_string(p), "'part-*.csv'");
  const test::AppResult one = test::RunApp("solve " + dir + "/whole.yaml");
  ASSERT_EQ(one.status, 0) << one.err;
  for (int p : {1, 2, 3}) {
    const std::string name = "shards" + std::to_string(p);
    const test::AppResult run =
        RunMpi(p, "solve " + dir + "/" + name + ".yaml");
    ASSERT_EQ(run.status, 0) << run.err;
    if (p > 1) {
      EXPECT_NE(run.out.find("processes: " + std::to_string(p)),
                std::string::npos)
          << run.out;
    }
    EXPECT_LT(
        PredictionDifference(dir + "/" + name + ".json", dir + "/whole.json"),
        1e-8)
        << p << " processes";
  }
  // The streamed sums are added exactly (base/compensated_sum.h): 2 and 3
  // processes give the same model to the last bits.
  EXPECT_LT(PredictionDifference(dir + "/shards2.json", dir + "/shards3.json"),
            1e-14);
}

TEST_F(MpiSolve, BadShardOnRankOneIsOneErrorLineAndNoModel) {
  const std::string dir = Folder("mpi_bad");
  WriteData(dir);
  // Rank 1 of 2 reads part-2 and part-3 (the shards are split by size).
  test::WriteTempFile("mpi_bad/part-2.csv",
                      test::ReadFile(dir + "/part-2.csv") + "0,oops\n");
  WriteProblem(dir, "bad", "'part-*.csv'");
  const test::AppResult bad = RunMpi(2, "solve " + dir + "/bad.yaml");
  EXPECT_EQ(bad.status, 1) << bad.err;
  EXPECT_EQ(ErrorLines(bad.err), 1) << bad.err;
  EXPECT_NE(bad.err.find("error: " + dir + "/part-2.csv:1502"),
            std::string::npos)
      << bad.err;
  EXPECT_FALSE(test::FileExists(dir + "/bad.json"));

  // A missing shard: the same.
  WriteProblem(dir, "missing", "[part-0.csv, part-1.csv, nowhere.csv]");
  const test::AppResult missing = RunMpi(3, "solve " + dir + "/missing.yaml");
  EXPECT_EQ(missing.status, 1) << missing.err;
  EXPECT_EQ(ErrorLines(missing.err), 1) << missing.err;
  EXPECT_NE(missing.err.find("nowhere.csv"), std::string::npos) << missing.err;
  EXPECT_FALSE(test::FileExists(dir + "/missing.json"));
}

TEST_F(MpiSolve, OtherMethodsRunOnOneProcessAndSaySo) {
  const std::string dir = Folder("mpi_other");
  WriteData(dir);
  test::WriteTempFile(
      "mpi_other/huber.yaml",
      "data: whole.csv\noutput: huber.json\nmethod: potential\nmodel:\n"
      "  centres: 20\nsolver:\n  threads: 1\n  loss: huber\n");
  const test::AppResult run = RunMpi(2, "solve " + dir + "/huber.yaml");
  ASSERT_EQ(run.status, 0) << run.err;
  EXPECT_NE(run.out.find("runs on one process"), std::string::npos) << run.out;
  EXPECT_TRUE(test::FileExists(dir + "/huber.json"));
}

}  // namespace
}  // namespace nullspace
