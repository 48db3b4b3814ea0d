// The problem file's `columns:` mapping: names, prefixes, defaults, and
// errors that name the problem file and key.
#include <gtest/gtest.h>

#include "tests/test_util.h"
#include <nullspace/base/error.h>
#include <nullspace/datasets/io/column_mapping.h>
#include <nullspace/datasets/io/recording.h>
#include <nullspace/problems/problem_file.h>

namespace nullspace {
namespace {

using test::WriteTempFile;

// A problem file naming `data` with the `columns:` text given.
ProblemSpec Problem(const std::string& name, const std::string& data,
                    const std::string& columns) {
  const std::string path = WriteTempFile(
      name + ".yaml",
      "data: " + data + "\nmethod: potential\ncolumns: " + columns + "\n");
  return ReadProblemFile(path);
}

Dataset Read(const ProblemSpec& spec) {
  return ReadRecording(spec.data, DatasetRequirements{.u = true}, spec.columns);
}

std::string ErrorOf(const std::function<void()>& f) {
  try {
    f();
  } catch (const InputError& e) {
    return e.what();
  }
  return "";
}

const char kLog[] =
    "time,joint,q1,q2,dq1,dq2,x1\n"
    "0.0,shoulder,1,2,10,20,99\n"
    "0.1,elbow,3,4,30,40,99\n";

TEST(ColumnMapping, NamesAndPrefixesPickTheColumns) {
  const std::string data = WriteTempFile("log.csv", kLog);
  for (const std::string columns :
       {"{x: [q1, q2], u: [dq1, dq2], t: time}", "{x: q, u: dq, t: time}"}) {
    const Dataset d = Read(Problem("names", data, columns));
    ASSERT_EQ(d.dim, 2) << columns;
    EXPECT_EQ(d.x(1, 0), 3);
    EXPECT_EQ(d.x(1, 1), 4);
    EXPECT_EQ(d.u(0, 1), 20);
    EXPECT_EQ(d.t(1), 0.1);
    EXPECT_FALSE(d.has_traj());
  }
  // Order follows the list: x1 is q2.
  const Dataset swapped =
      Read(Problem("swap", data, "{x: [q2, q1], u: [dq2, dq1]}"));
  EXPECT_EQ(swapped.x(0, 0), 2);
  EXPECT_EQ(swapped.u(0, 0), 20);
}

TEST(ColumnMapping, PrefixMatchesWholeIndicesOnly) {
  // "dq" must not catch "dq1" as q's, nor "q1_raw".
  const std::string data =
      WriteTempFile("prefix.csv", "q1,q2,q1_raw,dq1,dq2\n1,2,3,4,5\n");
  const Dataset d = Read(Problem("prefix", data, "{x: q, u: dq}"));
  EXPECT_EQ(d.dim, 2);
  EXPECT_EQ(d.x(0, 1), 2);
  EXPECT_EQ(d.u(0, 0), 4);
}

TEST(ColumnMapping, DefaultStaysAndOldFilesWork) {
  const std::string data =
      WriteTempFile("plain.csv", "x1,x2,u1,u2,label\n1,2,3,4,left\n");
  const ProblemSpec spec = ReadProblemFile(
      WriteTempFile("plain.yaml", "data: " + data + "\nmethod: potential\n"));
  EXPECT_TRUE(spec.columns.is_default());
  const Dataset d = Read(spec);
  EXPECT_EQ(d.dim, 2);
  EXPECT_EQ(d.u(0, 1), 4);
}

TEST(ColumnMapping, MappedQuantityReplacesDefaultNamedColumns) {
  // x1 exists in the file but x is mapped to q: x1 is an unused column.
  const std::string data = WriteTempFile("log2.csv", kLog);
  const Dataset d = Read(Problem("replace", data, "{x: q, u: dq}"));
  EXPECT_EQ(d.dim, 2);
  EXPECT_EQ(d.x(0, 0), 1);
}

TEST(ColumnMapping, ErrorsNameTheProblemFileAndKey) {
  const std::string data = WriteTempFile("log3.csv", kLog);
  struct Case {
    std::string columns, key, message;
  };
  const Case cases[] = {
      {"{x: [q1, q3], u: dq}", "columns.x", "names column 'q3'"},
      {"{x: p, u: dq}", "columns.x", "has no columns p1"},
      {"{x: q, u: [dq1]}", "columns.u",
       "names 1 columns, but the state x has D = 2"},
      {"{x: q, u: q}", "columns.u", "which 'columns.x' names too"},
      {"{x: q, u: dq, t: clock}", "columns.t", "names column 'clock'"},
      {"{x: q, u: dq, traj: run}", "columns.traj", "names column 'run'"},
  };
  for (const Case& c : cases) {
    const ProblemSpec spec = Problem("bad", data, c.columns);
    const std::string error = ErrorOf([&] { Read(spec); });
    EXPECT_EQ(error.rfind(spec.path + ":3:", 0), 0u)
        << c.columns << ": " << error;
    EXPECT_NE(error.find("'" + c.key + "'"), std::string::npos) << error;
    EXPECT_NE(error.find(c.message), std::string::npos) << error;
  }
}

TEST(ColumnMapping, BadKeysAreRejectedWhenTheProblemIsRead) {
  const std::string data = WriteTempFile("log4.csv", kLog);
  for (const std::string columns :
       {"{x: q, y: z}", "{x: [q1, q1]}", "{x: q, u: derivative, smooth: 4}",
        "{x: q, u: dq, smooth: 3}", "{x: q, dt: -1}", "{x: ''}", "[q1]"}) {
    const std::string error = ErrorOf([&] { Problem("keys", data, columns); });
    EXPECT_NE(error.find("columns"), std::string::npos)
        << columns << ": " << error;
  }
}

TEST(ColumnMapping, UnusedTextColumnsAreNotParsed) {
  // 'joint' holds text; the problem does not use it.
  const std::string data = WriteTempFile("text.csv", kLog);
  const Dataset d = ReadDataset(WriteTempFile(
      "text_default.csv", "t,joint,x1,u1\n0,shoulder,1,2\n1,elbow,3,4\n"));
  EXPECT_EQ(d.size(), 2);
  EXPECT_EQ(d.x(1, 0), 3);
  // But a used column with text is still an error naming its place.
  const std::string error = ErrorOf([&] {
    ReadDataset(WriteTempFile("text_used.csv", "x1,u1\n1,shoulder\n"));
  });
  EXPECT_NE(error.find(":2:2: 'shoulder' is not a number (column 'u1')"),
            std::string::npos)
      << error;
}

TEST(ColumnMapping, ProjectionPrefixAndList) {
  const std::string data = WriteTempFile(
      "proj.csv", "q1,q2,v1,v2,P1_1,P1_2,P2_1,P2_2\n1,2,3,4,1,0,0,0\n");
  const Dataset d =
      ReadRecording(data, DatasetRequirements{.u = true, .projection = true},
                    Problem("proj", data, "{x: q, u: v, N: P}").columns);
  ASSERT_TRUE(d.has_projection());
  EXPECT_EQ(d.Projection(0)(0, 0), 1);
  EXPECT_EQ(d.Projection(0)(1, 1), 0);
  const std::string error = ErrorOf([&] {
    ReadRecording(data, {},
                  Problem("proj2", data, "{x: q, N: [P1_1]}").columns);
  });
  EXPECT_NE(error.find("'columns.N' names 1 columns"), std::string::npos)
      << error;
}

}  // namespace
}  // namespace nullspace
