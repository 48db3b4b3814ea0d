// End to end as a user with a logger's file: positions only, tab-separated,
// own names and a text column; velocities by `u: derivative`; scored on
// held-out data with and without ground truth.
#include <gtest/gtest.h>

#include "tests/test_util.h"
#include <nullspace/datasets/dataset.h>
#include <nullspace/datasets/io/csv.h>

namespace nullspace {
namespace {

// The seed experiment's file as a logger writes it: run, time, a label,
// q1…q3 and the projection P1_1…P3_3; no velocities.
void WriteLog(const Dataset& data, const std::string& name) {
  std::string text = "run\ttime\tlabel\tq1\tq2\tq3";
  for (int r = 1; r <= 3; ++r) {
    for (int c = 1; c <= 3; ++c) {
      text += "\tP" + std::to_string(r) + "_" + std::to_string(c);
    }
  }
  text += '\n';
  for (int64_t n = 0; n < data.size(); ++n) {
    text += std::to_string(data.traj[static_cast<size_t>(n)]);
    text += '\t';
    AppendCsvNumber(data.t(n), &text);
    text += "\tarm";
    for (int d = 0; d < 3; ++d) {
      text += '\t';
      AppendCsvNumber(data.x(n, d), &text);
    }
    for (int i = 0; i < 9; ++i) {
      text += '\t';
      AppendCsvNumber(data.projection(n, i), &text);
    }
    text += '\n';
  }
  test::WriteTempFile(name, text);
}

double Metric(const std::string& out, const std::string& name) {
  const size_t at = out.find(name + " ");
  EXPECT_NE(at, std::string::npos) << out;
  return at == std::string::npos ? 1e300
                                 : std::stod(out.substr(at + name.size()));
}

TEST(RecordingApp, VelocitiesFromPositionsLearnTheSeedPotential) {
  const std::string dir = test::TempDir();
  ASSERT_EQ(
      test::RunApp("generate seed --output " + dir + "/rec_train.csv").status,
      0);
  ASSERT_EQ(
      test::RunApp("generate seed --seed 2 --output " + dir + "/rec_test.csv")
          .status,
      0);
  WriteLog(ReadDataset(dir + "/rec_train.csv"), "rec_train.tsv");
  WriteLog(ReadDataset(dir + "/rec_test.csv"), "rec_test.tsv");
  const std::string problem = test::WriteTempFile(
      "rec.yaml",
      "data: rec_train.tsv\nmethod: potential\nprojection: known\n"
      "columns: {x: q, u: derivative, t: time, traj: run, N: P}\n"
      "output: rec.json\n");
  const test::AppResult solve = test::RunApp("solve " + problem);
  ASSERT_EQ(solve.status, 0) << solve.err;
  // Ground truth: the central differences of the simulator's Euler steps
  // are O(dt) off u = N a; measured nUPE 5.5e-4 (2e-10 from the recorded u).
  const test::AppResult truth = test::RunApp(
      "evaluate --model " + dir + "/rec.json --data " + dir + "/rec_test.csv");
  ASSERT_EQ(truth.status, 0) << truth.err;
  EXPECT_LT(Metric(truth.out, "nUPE"), 2e-3) << truth.out;
  // No ground truth: the held-out log through the same mapping.
  const test::AppResult held_out = test::RunApp(
      "evaluate --model " + dir + "/rec.json --data " + dir +
      "/rec_test.tsv --columns '{x: q, u: derivative, t: time, traj: run, "
      "N: P}'");
  ASSERT_EQ(held_out.status, 0) << held_out.err;
  EXPECT_EQ(held_out.out.find("nUPE"), std::string::npos);
  EXPECT_LT(Metric(held_out.out, "nOCE"), 1e-2) << held_out.out;
  // A bad mapping on the command line: one error line naming the flag.
  const test::AppResult bad =
      test::RunApp("evaluate --model " + dir + "/rec.json --data " + dir +
                   "/rec_test.tsv --columns '{x: z}'");
  EXPECT_EQ(bad.status, 1);
  EXPECT_EQ(bad.err.rfind("error: --columns", 0), 0u) << bad.err;
  EXPECT_EQ(std::count(bad.err.begin(), bad.err.end(), '\n'), 1) << bad.err;
}

}  // namespace
}  // namespace nullspace
