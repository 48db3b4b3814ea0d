// The streaming solver reads through the column mapping: a logger's
// tab-separated file with its own names and a text column gives the same
// model as the same data under the default names.
#include <gtest/gtest.h>

#include "tests/test_util.h"
#include <nullspace/base/error.h>
#include <nullspace/datasets/dataset.h>
#include <nullspace/datasets/io/csv.h>
#include <nullspace/problems/problem_file.h>
#include <nullspace/solvers/streaming_solve.h>

namespace nullspace {
namespace {

TEST(StreamingMapping, SameModelAsTheDefaultNames) {
  const std::string dir = test::TempDir();
  ASSERT_EQ(test::RunApp("generate seed --trajectories 8 --steps 20 "
                         "--output " +
                         dir + "/stream_plain.csv")
                .status,
            0);
  const Dataset data = ReadDataset(dir + "/stream_plain.csv");
  std::string text = "label\trun\ttime\tq1\tq2\tq3\tdq1\tdq2\tdq3\n";
  for (int64_t n = 0; n < data.size(); ++n) {
    text += "joint state\t" + std::to_string(data.traj[static_cast<size_t>(n)]);
    for (const double v : {data.t(n), data.x(n, 0), data.x(n, 1), data.x(n, 2),
                           data.u(n, 0), data.u(n, 1), data.u(n, 2)}) {
      text += '\t';
      AppendCsvNumber(v, &text);
    }
    text += '\n';
  }
  test::WriteTempFile("stream_log.tsv", text);
  const std::string common =
      "method: potential\nprojection: unknown\nmodel: {centres: 20, width: "
      "0.5, regularization: 1e-6}\n";
  const ProblemSpec plain = ReadProblemFile(test::WriteTempFile(
      "stream_plain.yaml", "data: stream_plain.csv\n" + common));
  const ProblemSpec mapped = ReadProblemFile(test::WriteTempFile(
      "stream_log.yaml", "data: stream_log.tsv\n" + common +
                             "columns: {x: q, u: dq, t: time, traj: run}\n"));
  StreamingOptions options;
  options.chunk_rows = 37;  // many chunks
  const SolveResult a = SolvePotentialStreaming(plain, options);
  const SolveResult b = SolvePotentialStreaming(mapped, options);
  for (int64_t n = 0; n < data.size(); n += 17) {
    double pa[3], pb[3];
    a.model.model->Evaluate(data.x.row(n).data(), pa);
    b.model.model->Evaluate(data.x.row(n).data(), pb);
    for (int d = 0; d < 3; ++d) EXPECT_EQ(pa[d], pb[d]) << n;
  }
  // A mapping that does not fit is the problem file's error, streamed too.
  const ProblemSpec bad = ReadProblemFile(test::WriteTempFile(
      "stream_bad.yaml",
      "data: stream_log.tsv\n" + common + "columns: {x: q, u: v}\n"));
  try {
    SolvePotentialStreaming(bad, options);
    ADD_FAILURE();
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("'columns.u' is the prefix 'v'"),
              std::string::npos)
        << e.what();
  }
}

}  // namespace
}  // namespace nullspace
