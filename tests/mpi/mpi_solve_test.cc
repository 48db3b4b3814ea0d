// `mpirun -np P nullspace solve` (docs/scaling.md): the P-process model
// equals the one-process model (methods potential, policy and integrate); a
// bad shard on another rank, or a trajectory in the shards of two
// processes, is one error line, status 1 and no model. Skipped when the app
// was built without MPI.
#include <gtest/gtest.h>
#include <sys/wait.h>

#include <algorithm>
#include <cstdlib>
#include <ostream>
#include <sstream>
#include <string>

#include "tests/potential/synthetic_data.h"
#include "tests/test_util.h"
#include <nullspace/datasets/dataset.h>
#include <nullspace/datasets/io/csv.h>
#include <nullspace/models/model_file.h>
#include <nullspace/problems/problem_file.h>
#include <nullspace/solvers/methods/integrate_streaming.h>
#include <nullspace/solvers/methods/policy_streaming.h>

namespace nullspace {
namespace {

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

// 3000 samples in 60 trajectories of 50 (x_{t+1} = x_t + dt u_t under a
// sinusoidal potential, one projection per trajectory, N columns), in the
// whole file and in four shards of 15 trajectories.
void WriteTrajectories(const std::string& dir, Dataset data) {
  WriteDataset(dir + "/whole.csv", data);
  for (int k = 0; k < 4; ++k) {
    std::vector<int64_t> rows;
    for (int64_t n = 750 * k; n < 750 * (k + 1); ++n) rows.push_back(n);
    WriteDataset(dir + "/part-" + std::to_string(k) + ".csv",
                 data.Subset(rows));
  }
}
Dataset TrajectoryData() {
  test::TrajectoryOptions options;
  options.trajectories = 60;
  options.steps = 50;
  options.dim = 2;
  options.seed = 8;
  return test::MakeTrajectoryData(test::SinusoidalPotential, options);
}

// A problem of `method` (and `extra` lines) on `data`.
void WriteMethodProblem(const std::string& dir, const std::string& name,
                        const std::string& data, const std::string& method,
                        const std::string& extra = "") {
  test::WriteTempFile(
      dir.substr(test::TempDir().size() + 1) + "/" + name + ".yaml",
      "data: " + data + "\noutput: " + name + ".json\nmethod: " + method +
          "\n" + extra +
          "model:\n  centres: 30\nsolver:\n  threads: 1\n"
          "  linear_solver: normal_equations\n");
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
double PredictionDifference(const ModelFile& a, const ModelFile& b) {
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

double PredictionDifference(const std::string& one, const std::string& two) {
  return PredictionDifference(ReadModelFile(one), ReadModelFile(two));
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
  const std::string dir = test::TempSubdir("mpi_equal");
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
  const std::string dir = test::TempSubdir("mpi_bad");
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
  const std::string dir = test::TempSubdir("mpi_other");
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

// The streamed policy and integrate fits spread over processes: the same
// sample, the same exactly-summed normal equations.
struct StreamedMethod {
  const char* name;
  const char* method;
  const char* extra;  // problem lines
};
// The test's name in gtest's and ctest's lists.
void PrintTo(const StreamedMethod& m, std::ostream* out) { *out << m.name; }
class MpiStreamedMethod : public MpiSolve,
                          public ::testing::WithParamInterface<StreamedMethod> {
};

TEST_P(MpiStreamedMethod, TwoAndThreeProcessModelsEqualOneProcessModel) {
  const StreamedMethod& m = GetParam();
  const std::string dir = test::TempSubdir(std::string("mpi_method_") + m.name);
  WriteTrajectories(dir, TrajectoryData());
  for (int p : {2, 3}) {
    WriteMethodProblem(dir, "shards" + std::to_string(p), "'part-*.csv'",
                       m.method, m.extra);
  }
  // The one-process model of the same path: the streamed fit in this
  // process (World() is one process), on the same shards. Width and ridge
  // are searched: the ridge (~1e-16 on these noise-free data) leaves the
  // weights as ill-conditioned as the data allow, so only sums that do not
  // depend on the split can agree (a plain in-memory solve differs by
  // ~1e-4 here; tests/policy/ and tests/scale/ compare that path with a
  // fixed ridge).
  const ProblemSpec spec = ReadProblemFile(dir + "/shards2.yaml");
  const SolveResult one = std::string(m.method) == "policy"
                              ? SolvePolicyStreaming(spec)
                              : SolveIntegrateStreaming(spec);
  for (int p : {2, 3}) {
    const std::string name = "shards" + std::to_string(p);
    const test::AppResult run =
        RunMpi(p, "solve " + dir + "/" + name + ".yaml");
    ASSERT_EQ(run.status, 0) << run.err;
    EXPECT_NE(run.out.find("processes: " + std::to_string(p) + " (mpirun)"),
              std::string::npos)
        << run.out;
    EXPECT_NE(run.out.find("streaming_normal_equations (mpirun: spread over " +
                           std::to_string(p) + " processes"),
              std::string::npos)
        << run.out;
    EXPECT_LT(PredictionDifference(ReadModelFile(dir + "/" + name + ".json"),
                                   one.model),
              1e-8)
        << p << " processes\n"
        << run.out << one.report;
  }
  EXPECT_LT(PredictionDifference(dir + "/shards2.json", dir + "/shards3.json"),
            1e-14);
}

INSTANTIATE_TEST_SUITE_P(
    Methods, MpiStreamedMethod,
    ::testing::Values(StreamedMethod{"policy", "policy", ""},
                      StreamedMethod{"policy_unknown", "policy",
                                     "projection: unknown\n"},
                      StreamedMethod{"integrate", "integrate", ""}),
    [](const ::testing::TestParamInfo<StreamedMethod>& info) {
      return std::string(info.param.name);
    });

TEST_F(MpiSolve, PolicyAndIntegrateBadShardOnRankOneIsOneErrorLine) {
  const std::string dir = test::TempSubdir("mpi_method_bad");
  WriteTrajectories(dir, TrajectoryData());
  // Rank 1 of 2 reads part-2 and part-3; line 752 is after part-2's rows.
  test::WriteTempFile("mpi_method_bad/part-2.csv",
                      test::ReadFile(dir + "/part-2.csv") + "0,oops\n");
  for (const std::string method : {"policy", "integrate"}) {
    WriteMethodProblem(dir, method, "'part-*.csv'", method);
    const test::AppResult bad =
        RunMpi(2, "solve " + dir + "/" + method + ".yaml");
    EXPECT_EQ(bad.status, 1) << bad.err;
    EXPECT_EQ(ErrorLines(bad.err), 1) << bad.err;
    EXPECT_NE(bad.err.find("error: " + dir + "/part-2.csv:752"),
              std::string::npos)
        << method << ": " << bad.err;
    EXPECT_FALSE(test::FileExists(dir + "/" + method + ".json")) << method;
  }
}

TEST_F(MpiSolve, TrajectoryInShardsOfTwoProcessesIsOneErrorLine) {
  const std::string dir = test::TempSubdir("mpi_traj_twice");
  Dataset data = TrajectoryData();
  // part-3's second trajectory (rows 2300…2349) takes the id of part-0's
  // first: rank 0 of 2 reads part-0 and part-1, rank 1 part-2 and part-3
  // (of 3: part-0 | part-1, part-2 | part-3).
  for (int64_t n = 2300; n < 2350; ++n) data.traj[n] = 0;
  WriteTrajectories(dir, data);
  const std::string expected = "error: " + dir +
                               "/part-3.csv:52: trajectory 0 is also in "
                               "shard " +
                               dir +
                               "/part-0.csv: a trajectory must lie in one "
                               "shard";
  for (const std::string method : {"potential", "integrate"}) {
    WriteMethodProblem(dir, method, "'part-*.csv'", method);
    // One process reading every shard says the same.
    const test::AppResult plain =
        test::RunApp("solve " + dir + "/" + method + ".yaml");
    EXPECT_EQ(plain.status, 1);
    EXPECT_NE(plain.err.find(expected), std::string::npos) << plain.err;
    for (int p :
         method == "potential" ? std::vector<int>{2, 3} : std::vector<int>{3}) {
      const test::AppResult run =
          RunMpi(p, "solve " + dir + "/" + method + ".yaml");
      EXPECT_EQ(run.status, 1) << run.err;
      EXPECT_EQ(ErrorLines(run.err), 1) << run.err;
      EXPECT_NE(run.err.find(expected), std::string::npos)
          << method << ", " << p << " processes: " << run.err;
      EXPECT_FALSE(test::FileExists(dir + "/" + method + ".json"));
    }
  }
}

}  // namespace
}  // namespace nullspace
