// Data sets in several shard files (datasets/io/shards.h): the solve over the
// shards equals the solve over the concatenated file, in memory and
// streamed; bad shards are named.
#include <gtest/gtest.h>

#include <algorithm>
#include <string>

#include "tests/potential/synthetic_data.h"
#include "tests/test_util.h"
#include <nullspace/base/error.h>
#include <nullspace/datasets/dataset.h>
#include <nullspace/datasets/io/csv.h>
#include <nullspace/datasets/io/shards.h>
#include <nullspace/models/model_file.h>
#include <nullspace/problems/problem_file.h>
#include <nullspace/solvers/solve.h>
#include <nullspace/solvers/streaming_solve.h>

namespace nullspace {
namespace {

// 1500 samples in 30 trajectories of 50.
Dataset Data() {
  test::SyntheticOptions options;
  options.samples = 1500;
  options.dim = 2;
  options.seed = 11;
  Dataset data = MakeSyntheticData(test::SinusoidalPotential, options);
  data.traj.resize(data.size());
  for (int64_t n = 0; n < data.size(); ++n) data.traj[n] = n / 50;
  return data;
}

// Writes rows [begin, end) of `data`, with the columns reversed when
// `reverse` (shards may order their columns differently).
void WriteRows(const std::string& path, const Dataset& data, int64_t begin,
               int64_t end, bool reverse) {
  std::vector<int64_t> rows(end - begin);
  for (int64_t i = begin; i < end; ++i) rows[i - begin] = i;
  const Dataset part = data.Subset(rows);
  std::vector<std::string> columns = DatasetColumns(part);
  RowMatrix values = DatasetValues(part);
  if (reverse) {
    std::reverse(columns.begin(), columns.end());
    values = values.rowwise().reverse().eval();
  }
  WriteCsv(path, columns, values);
}

// The whole file and three shards part-0…2 (500 rows each, the middle one
// with its columns reversed) in `dir`.
void WriteShards(const std::string& dir, const Dataset& data) {
  WriteDataset(dir + "/whole.csv", data);
  for (int k = 0; k < 3; ++k) {
    WriteRows(dir + "/part-" + std::to_string(k) + ".csv", data, 500 * k,
              500 * (k + 1), k == 1);
  }
}

ProblemSpec Problem(const std::string& dir, const std::string& data) {
  const std::string path = dir + "/problem.yaml";
  return ParseProblem("data: " + data +
                          "\nmethod: potential\nmodel:\n  centres: 40\n"
                          "solver:\n  threads: 2\n  linear_solver: "
                          "normal_equations\n",
                      path);
}

// Largest |a_1(x) − a_2(x)| over a grid, relative to the largest |a_2|.
double PredictionDifference(const SolveResult& one, const SolveResult& two) {
  double difference = 0.0, scale = 0.0;
  for (int i = 0; i <= 20; ++i) {
    for (int j = 0; j <= 20; ++j) {
      const double x[2] = {-1.0 + 0.1 * i, -1.0 + 0.1 * j};
      double a[2], b[2];
      one.model.model->Evaluate(x, a);
      two.model.model->Evaluate(x, b);
      for (int d = 0; d < 2; ++d) {
        difference = std::max(difference, std::abs(a[d] - b[d]));
        scale = std::max(scale, std::abs(b[d]));
      }
    }
  }
  return difference / scale;
}

std::string ErrorOf(const std::function<void()>& run) {
  try {
    run();
  } catch (const InputError& e) {
    return e.what();
  }
  return "no error";
}

TEST(ShardsTest, ListAndGlobAreResolvedAndSorted) {
  const std::string dir = test::TempSubdir("shards_glob");
  WriteShards(dir, Data());
  const ProblemSpec glob = Problem(dir, "'part-*.csv'");
  ASSERT_EQ(glob.data_shards.size(), 3u);
  EXPECT_EQ(glob.data_shards[0], dir + "/part-0.csv");
  EXPECT_EQ(glob.data_shards[2], dir + "/part-2.csv");
  EXPECT_EQ(glob.data, dir + "/part-0.csv");
  const ProblemSpec list = Problem(dir, "[part-2.csv, whole.csv]");
  EXPECT_EQ(list.data_shards, (std::vector<std::string>{dir + "/part-2.csv",
                                                        dir + "/whole.csv"}));
  const ProblemSpec one = Problem(dir, "whole.csv");
  EXPECT_EQ(DataFiles(one), std::vector<std::string>{dir + "/whole.csv"});
  const std::string error = ErrorOf([&] { Problem(dir, "'nothing-*.csv'"); });
  EXPECT_NE(error.find(dir + "/problem.yaml"), std::string::npos) << error;
  EXPECT_NE(error.find("matches no file"), std::string::npos) << error;
}

TEST(ShardsTest, InMemorySolveEqualsConcatenatedFile) {
  const std::string dir = test::TempSubdir("shards_memory");
  const Dataset data = Data();
  WriteShards(dir, data);
  const ProblemSpec shards = Problem(dir, "'part-*.csv'");
  const ProblemSpec whole = Problem(dir, "whole.csv");
  const Dataset read = ReadShards(DataFiles(shards), RequirementsFor(shards));
  ASSERT_EQ(read.size(), 1500);
  EXPECT_EQ(read.x, data.x);
  EXPECT_EQ(read.projection, data.projection);
  EXPECT_EQ(read.traj, data.traj);
  EXPECT_EQ(read.LineOf(500), 2);  // the second shard's first row
  const SolveResult a = Solve(shards, read);
  const SolveResult b =
      Solve(whole, ReadDataset(whole.data, RequirementsFor(whole)));
  EXPECT_LT(PredictionDifference(a, b), 1e-12) << a.report << b.report;
}

TEST(ShardsTest, StreamedSolveEqualsConcatenatedFile) {
  const std::string dir = test::TempSubdir("shards_stream");
  WriteShards(dir, Data());
  const ProblemSpec shards =
      Problem(dir, "[part-0.csv, part-1.csv, part-2.csv]");
  const ProblemSpec whole = Problem(dir, "whole.csv");
  StreamingOptions options;
  // Chunks that line up with the shards (500 rows each) sum the same rows in
  // the same order as the concatenated file's.
  options.chunk_rows = 100;
  const SolveResult a = SolvePotentialStreaming(shards, options);
  const SolveResult b = SolvePotentialStreaming(whole, options);
  EXPECT_EQ(a.model.training["samples"], 1500);
  EXPECT_LT(PredictionDifference(a, b), 1e-12) << a.report << b.report;
  // Chunks that do not: the sums differ in rounding only (λ ≈ 1e-12 here
  // amplifies it to ~1e-9).
  options.chunk_rows = 97;
  const SolveResult unaligned = SolvePotentialStreaming(shards, options);
  EXPECT_LT(PredictionDifference(unaligned, b), 1e-8);
  // And the streamed model is the in-memory one.
  const SolveResult c =
      Solve(whole, ReadDataset(whole.data, RequirementsFor(whole)));
  EXPECT_LT(PredictionDifference(a, c), 1e-8) << a.report << c.report;
}

TEST(ShardsTest, BadRowNamesItsShardAndLine) {
  const std::string dir = test::TempSubdir("shards_bad_row");
  WriteShards(dir, Data());
  test::WriteTempFile("shards_bad_row/part-1.csv",
                      "x1,x2,u1,u2\n0,0,1,0\n0.5,nan,0,1\n");
  test::WriteTempFile("shards_bad_row/part-0.csv",
                      "x1,x2,u1,u2\n0.1,0,1,0\n0.5,0.2,0,1\n");
  const ProblemSpec shards = Problem(dir, "'part-*.csv'");
  const std::string where = dir + "/part-1.csv:3";
  std::string error = ErrorOf([&] { ReadShards(DataFiles(shards)); });
  EXPECT_NE(error.find(where), std::string::npos) << error;
  error = ErrorOf([&] { SolvePotentialStreaming(shards); });
  EXPECT_NE(error.find(where), std::string::npos) << error;
}

TEST(ShardsTest, TrajectoryInTwoShardsIsAnError) {
  const std::string dir = test::TempSubdir("shards_traj");
  test::WriteTempFile("shards_traj/a.csv",
                      "traj,x1,u1\n1,0,1\n1,0.5,1\n2,0.7,1\n");
  test::WriteTempFile("shards_traj/b.csv", "traj,x1,u1\n3,0,1\n2,0.5,1\n");
  const ProblemSpec shards = Problem(dir, "[a.csv, b.csv]");
  const std::string error = ErrorOf([&] { ReadShards(DataFiles(shards)); });
  EXPECT_NE(error.find(dir + "/b.csv:3"), std::string::npos) << error;
  EXPECT_NE(error.find("trajectory 2"), std::string::npos) << error;
  EXPECT_NE(error.find("a.csv"), std::string::npos) << error;
  const std::string streamed =
      ErrorOf([&] { SolvePotentialStreaming(shards); });
  EXPECT_NE(streamed.find(dir + "/b.csv:3"), std::string::npos) << streamed;
}

TEST(ShardsTest, ShardsMustHaveTheSameColumns) {
  const std::string dir = test::TempSubdir("shards_columns");
  test::WriteTempFile("shards_columns/a.csv", "x1,x2,u1,u2\n0,0,1,0\n");
  test::WriteTempFile("shards_columns/b.csv", "u2,x2,x1,u1\n0,0,1,0\n");
  test::WriteTempFile("shards_columns/c.csv", "x1,x2,u1\n0,0,1\n");
  test::WriteTempFile("shards_columns/d.csv", "x1,x2,u1,u2,x3\n0,0,1,0,0\n");
  // Another order is fine.
  EXPECT_EQ(ReadShards({dir + "/a.csv", dir + "/b.csv"}).size(), 2);
  std::string error = ErrorOf([&] {
    ReadShards({dir + "/a.csv", dir + "/b.csv", dir + "/c.csv"});
  });
  EXPECT_NE(error.find(dir + "/c.csv:1"), std::string::npos) << error;
  EXPECT_NE(error.find("'u2'"), std::string::npos) << error;
  error = ErrorOf([&] { ReadShards({dir + "/a.csv", dir + "/d.csv"}); });
  EXPECT_NE(error.find(dir + "/d.csv:1"), std::string::npos) << error;
  EXPECT_NE(error.find("'x3'"), std::string::npos) << error;
}

TEST(ShardsTest, SolveCommandReadsAGlobOfShards) {
  const std::string dir = test::TempSubdir("shards_app");
  WriteShards(dir, Data());
  const std::string body =
      "method: potential\nmodel:\n  centres: 30\nsolver:\n  threads: 1\n";
  test::WriteTempFile("shards_app/shards.yaml",
                      "data: 'part-*.csv'\noutput: shards.json\n" + body);
  test::WriteTempFile("shards_app/whole.yaml",
                      "data: whole.csv\noutput: whole.json\n" + body);
  const test::AppResult shards = test::RunApp("solve " + dir + "/shards.yaml");
  ASSERT_EQ(shards.status, 0) << shards.err;
  const test::AppResult whole = test::RunApp("solve " + dir + "/whole.yaml");
  ASSERT_EQ(whole.status, 0) << whole.err;
  SolveResult a, b;
  a.model = ReadModelFile(dir + "/shards.json");
  b.model = ReadModelFile(dir + "/whole.json");
  EXPECT_LT(PredictionDifference(a, b), 1e-12);

  // A bad shard: one error line naming it, no model.
  test::WriteTempFile("shards_app/part-2.csv", "x1,x2,u1\n0,0,1\n");
  test::WriteTempFile("shards_app/bad.yaml",
                      "data: 'part-*.csv'\noutput: bad.json\n" + body);
  const test::AppResult bad = test::RunApp("solve " + dir + "/bad.yaml");
  EXPECT_EQ(bad.status, 1);
  EXPECT_EQ(bad.err.rfind("error: " + dir + "/part-2.csv:1", 0), 0u) << bad.err;
  EXPECT_EQ(std::count(bad.err.begin(), bad.err.end(), '\n'), 1) << bad.err;
  EXPECT_FALSE(test::FileExists(dir + "/bad.json"));
}

}  // namespace
}  // namespace nullspace
