// The CSV reader and writer: every malformed input class is rejected with
// file:line, and read → write → read is exact to the last bit.
#include <gtest/gtest.h>

#include <cmath>
#include <cstring>
#include <limits>

#include "tests/test_util.h"
#include <nullspace/base/error.h>
#include <nullspace/base/random.h>
#include <nullspace/datasets/dataset.h>
#include <nullspace/datasets/io/csv.h>

namespace nullspace {
namespace {

using test::RunApp;
using test::WriteTempFile;

struct MalformedCase {
  const char* name;
  std::string contents;
  const char* where;    // expected ":line[:field]" after the file name
  const char* message;  // expected fragment of the message
};

std::vector<MalformedCase> MalformedCases() {
  return {
      {"nan", "x1,u1\n1,nan\n", ":2:2", "not a number"},
      {"nan_upper", "x1,u1\n1,NaN\n", ":2:2", "not a number"},
      {"inf", "x1,u1\n1,inf\n", ":2:2", "not a number"},
      {"minus_inf", "x1,u1\n-inf,1\n", ":2:1", "not a number"},
      {"overflow", "x1,u1\n1e999,1\n", ":2:1", "out of the range"},
      {"ragged_short", "x1,u1\n1,2\n3\n", ":3:2", "only 1 fields"},
      {"ragged_long", "x1,u1\n1,2,3\n", ":2:3", "more fields"},
      {"text", "x1,u1\n1,abc\n", ":2:2", "'abc' is not a number"},
      {"trailing_text", "x1,u1\n1,2.5x\n", ":2:2", "not a number"},
      {"hex", "x1,u1\n0x10,1\n", ":2:1", "not a number"},
      {"empty_field", "x1,u1\n1,\n", ":2:2", "empty field"},
      {"empty_file", "", "", "empty file"},
      {"only_comments", "# a comment\n# another\n", "", "empty file"},
      {"header_only", "x1,u1\n", "", "no samples"},
      {"duplicate_column", "x1,u1,x1\n1,2,3\n", ":1:3", "appears twice"},
      {"missing_x_column", "x1,x3,u1,u2,u3\n1,2,3,4,5\n", "",
       "'x2' is missing"},
      {"no_x_columns", "u1,u2\n1,2\n", "", "no state columns"},
      {"u_dimension_mismatch", "x1,x2,u1\n1,2,3\n", "", "'u2' is missing"},
      {"u_too_many", "x1,u1,u2\n1,2,3\n", "", "exceeds the state dimension"},
      {"x_index_zero", "x0,x1,u1\n1,2,3\n", ":1:1", "indices start at 1"},
      {"projection_incomplete", "x1,x2,u1,u2,N1_1,N1_2,N2_1\n1,2,3,4,1,0,0\n",
       "", "'N2_2' is missing"},
      {"empty_line_inside", "x1,u1\n1,2\n\n3,4\n", ":3", "empty line inside"},
      {"binary_garbage", std::string("\x7f\x45\x4c\x46\x02\x01\x00\x00\xff", 9),
       ":1", "binary data"},
      {"binary_in_data", std::string("x1,u1\n1,\x01\x02\n", 11), ":2:2",
       "not a number"},
      {"numeric_header", "1,2\n3,4\n", ":1", "holds only numbers"},
      {"traj_not_integer", "traj,x1,u1\n1.5,2,3\n", ":2:1", "integer"},
      {"double_sign", "x1,u1\n--1,2\n", ":2:1", "not a number"},
      {"comma_decimal", "x1,u1\n1;5,2\n", ":2:1", "not a number"},
  };
}

TEST(CsvMalformed, LibraryNamesFileLineAndColumn) {
  const auto cases = MalformedCases();
  ASSERT_GE(cases.size(), 20u);
  for (const MalformedCase& c : cases) {
    const std::string path =
        WriteTempFile(std::string(c.name) + ".csv", c.contents);
    try {
      ReadDataset(path, DatasetRequirements{.u = true});
      ADD_FAILURE() << c.name << ": accepted";
    } catch (const InputError& e) {
      const std::string message = e.what();
      EXPECT_EQ(message.rfind(path + c.where + ":", 0), 0u)
          << c.name << ": " << message;
      EXPECT_NE(message.find(c.message), std::string::npos)
          << c.name << ": " << message;
    }
  }
}

TEST(CsvMalformed, AppPrintsOneErrorLineAndExitsWithOne) {
  for (const MalformedCase& c : MalformedCases()) {
    const std::string data =
        WriteTempFile(std::string("app_") + c.name + ".csv", c.contents);
    const std::string problem =
        WriteTempFile(std::string("app_") + c.name + ".yaml",
                      "data: " + data + "\nmethod: potential\noutput: " + data +
                          ".model.json\n");
    const test::AppResult result = RunApp("solve " + problem);
    EXPECT_EQ(result.status, 1) << c.name;
    EXPECT_EQ(result.signal, 0) << c.name;
    EXPECT_EQ(result.err.rfind("error: " + data, 0), 0u)
        << c.name << ": " << result.err;
    EXPECT_EQ(std::count(result.err.begin(), result.err.end(), '\n'), 1)
        << c.name << ": " << result.err;
    EXPECT_FALSE(test::FileExists(data + ".model.json")) << c.name;
  }
}

TEST(CsvMalformed, MissingFileIsNamed) {
  try {
    ReadCsv("/nonexistent/data.csv");
    FAIL();
  } catch (const InputError& e) {
    EXPECT_EQ(
        std::string(e.what()).rfind("/nonexistent/data.csv: cannot open", 0),
        0u);
  }
}

TEST(Csv, AcceptsCommentsCrLfSpacesAndTrailingEmptyLine) {
  const std::string path = WriteTempFile(
      "ok.csv",
      "# recorded 2026\r\nu1, x1 ,extra\r\n 1.5 ,-2e-3,7\r\n+3,.5,1\r\n\r\n");
  const CsvTable table = ReadCsv(path);
  ASSERT_EQ(table.columns.size(), 3u);
  EXPECT_EQ(table.columns[1], "x1");
  ASSERT_EQ(table.values.rows(), 2);
  EXPECT_EQ(table.values(0, 0), 1.5);
  EXPECT_EQ(table.values(0, 1), -2e-3);
  EXPECT_EQ(table.values(1, 0), 3.0);
  EXPECT_EQ(table.lines[0], 3);
  EXPECT_EQ(table.lines[1], 4);
  const Dataset data = DatasetFromCsv(table);
  EXPECT_EQ(data.dim, 1);
  EXPECT_EQ(data.x(1, 0), 0.5);  // columns found by name, order free
  EXPECT_EQ(data.u(1, 0), 3.0);
}

TEST(Csv, ParsesSubnormalsAndExtremes) {
  double value = 0.0;
  std::string why;
  EXPECT_TRUE(ParseCsvNumber("4.9406564584124654e-324", &value, &why));
  EXPECT_EQ(value, std::numeric_limits<double>::denorm_min());
  EXPECT_TRUE(ParseCsvNumber("1e-400", &value, &why));
  EXPECT_EQ(value, 0.0);
  EXPECT_TRUE(ParseCsvNumber("1.7976931348623157e308", &value, &why));
  EXPECT_EQ(value, std::numeric_limits<double>::max());
  EXPECT_TRUE(ParseCsvNumber("0.30000000000000004", &value, &why));
  EXPECT_EQ(value, 0.1 + 0.2);
  EXPECT_FALSE(ParseCsvNumber("infinity", &value, &why));
  EXPECT_FALSE(ParseCsvNumber("", &value, &why));
}

// The reader's one-pass path for plain numbers must give exactly what
// ParseCsvNumber gives for the field, and leave everything else to it.
TEST(Csv, FieldsReadAsParseCsvNumberParsesThem) {
  const std::vector<std::string> fields = {"1.5",
                                           "-0.25",
                                           "0",
                                           "-0",
                                           "7",
                                           "5.",
                                           ".5",
                                           "-.5",
                                           "1e5",
                                           "1E-5",
                                           "2.2250738585072014e-308",
                                           "4.9406564584124654e-324",
                                           "1e-400",
                                           "-1e-400",
                                           "1.7976931348623157e308",
                                           "1e999",
                                           "+3",
                                           " 2",
                                           "2 ",
                                           "nan",
                                           "-inf",
                                           "inf",
                                           "1.0x",
                                           "0x10",
                                           "1e",
                                           "-",
                                           ".",
                                           "--1",
                                           "1..2",
                                           "0.30000000000000004"};
  for (const std::string& field : fields) {
    double expected = 0.0;
    std::string why;
    const bool ok = ParseCsvNumber(field, &expected, &why);
    // The field in the middle of a line (before a comma) and at its end.
    const std::string path =
        WriteTempFile("fields.csv", "a,b\n" + field + "," + field + "\n");
    if (!ok) {
      EXPECT_THROW(ReadCsv(path), InputError) << field;
      continue;
    }
    const CsvTable table = ReadCsv(path);
    ASSERT_EQ(table.values.rows(), 1) << field;
    for (int c = 0; c < 2; ++c) {
      const double v = table.values(0, c);
      EXPECT_TRUE(v == expected && std::signbit(v) == std::signbit(expected))
          << field << " read as " << v << ", parsed as " << expected;
    }
  }
}

TEST(Csv, RoundTripIsBitExact) {
  Random random(42);
  const int rows = 2000, cols = 5;
  RowMatrix values(rows, cols);
  for (int r = 0; r < rows; ++r) {
    for (int c = 0; c < cols; ++c) {
      double v;
      do {  // random bit patterns: every exponent, subnormals included
        const uint64_t bits = random.Bits();
        std::memcpy(&v, &bits, sizeof(v));
      } while (!std::isfinite(v));
      values(r, c) =
          (r % 3 == 0)
              ? std::ldexp(static_cast<double>(random.UniformInt(1000)), -7)
              : v;
    }
  }
  values(0, 0) = -0.0;
  values(1, 0) = std::numeric_limits<double>::denorm_min();
  values(2, 0) = std::numeric_limits<double>::max();
  const std::vector<std::string> columns = {"x1", "x2", "u1", "u2", "t"};
  const std::string first = test::TempDir() + "/round1.csv";
  const std::string second = test::TempDir() + "/round2.csv";
  WriteCsv(first, columns, values);
  const CsvTable table = ReadCsv(first);
  ASSERT_EQ(table.values.rows(), rows);
  for (int r = 0; r < rows; ++r) {
    for (int c = 0; c < cols; ++c) {
      ASSERT_EQ(std::memcmp(&table.values(r, c), &values(r, c), sizeof(double)),
                0)
          << r << "," << c;
    }
  }
  WriteCsv(second, table.columns, table.values);
  EXPECT_EQ(test::ReadFile(first), test::ReadFile(second));
}

TEST(Csv, ChunkedReadingSeesEveryRow) {
  std::string text = "x1,u1\n";
  for (int i = 0; i < 1000; ++i) text += std::to_string(i) + ",1\n";
  const std::string path = WriteTempFile("chunks.csv", text);
  CsvReader reader(path);
  RowMatrix chunk;
  std::vector<int64_t> lines;
  int64_t total = 0;
  double sum = 0.0;
  while (const int64_t rows = reader.Read(64, &chunk, &lines)) {
    EXPECT_LE(rows, 64);
    total += rows;
    sum += chunk.col(0).sum();
  }
  EXPECT_EQ(total, 1000);
  EXPECT_EQ(sum, 999.0 * 1000.0 / 2.0);
}

// Large chunks are parsed on several threads: every row lands in its place,
// and of several bad lines the first in the file is reported.
TEST(Csv, ParallelParsingKeepsOrderAndFirstError) {
  std::string text = "# comment\nx1,u1\n";
  for (int i = 0; i < 20000; ++i) {
    text += std::to_string(i) + "," + std::to_string(-i) + "\n";
  }
  const CsvTable table = ReadCsv(WriteTempFile("parallel.csv", text));
  ASSERT_EQ(table.values.rows(), 20000);
  for (int i = 0; i < 20000; ++i) {
    ASSERT_EQ(table.values(i, 0), i);
    ASSERT_EQ(table.values(i, 1), -i);
    ASSERT_EQ(table.lines[i], i + 3);
  }
  std::string bad = "x1,u1\n";
  for (int i = 0; i < 20000; ++i) {
    bad += i == 9000 ? "1,x\n" : (i == 15000 ? "1\n" : "1,2\n");
  }
  bad += "\n5,5\n";  // an empty line inside the data, after both
  try {
    ReadCsv(WriteTempFile("parallel_bad.csv", bad));
    FAIL() << "no error";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find(":9002:2"), std::string::npos)
        << e.what();
  }
}

TEST(Dataset, WriteReadRoundTripKeepsEveryColumn) {
  Dataset data;
  data.dim = 2;
  data.x = RowMatrix::Random(5, 2);
  data.u = RowMatrix::Random(5, 2);
  data.projection = RowMatrix::Random(5, 4);
  data.a = RowMatrix::Random(5, 2);
  data.phi = VectorXd::Random(5);
  data.t = VectorXd::LinSpaced(5, 0.0, 1.0);
  data.traj = {0, 0, 1, 1, 1};
  const std::string path = test::TempDir() + "/dataset.csv";
  WriteDataset(path, data);
  const Dataset back = ReadDataset(path);
  EXPECT_EQ(back.x, data.x);
  EXPECT_EQ(back.u, data.u);
  EXPECT_EQ(back.projection, data.projection);
  EXPECT_EQ(back.a, data.a);
  EXPECT_EQ(back.phi, data.phi);
  EXPECT_EQ(back.t, data.t);
  EXPECT_EQ(back.traj, data.traj);
  EXPECT_EQ(back.Projection(3)(1, 0), data.projection(3, 2));
}

}  // namespace
}  // namespace nullspace
