// Tab- and semicolon-separated files, pandas' index column and trailing
// separators, and the hints for files that do not match their header.
#include <gtest/gtest.h>

#include "tests/test_util.h"
#include <nullspace/base/error.h>
#include <nullspace/datasets/dataset.h>
#include <nullspace/datasets/io/csv.h>

namespace nullspace {
namespace {

using test::WriteTempFile;

std::string ErrorOf(const std::string& name, const std::string& text) {
  try {
    ReadDataset(WriteTempFile(name, text));
  } catch (const InputError& e) {
    return e.what();
  }
  return "";
}

TEST(CsvFormats, SeparatorComesFromTheHeader) {
  const std::string expected = "x1,x2,u1,u2\n1.5,-2,3e-3,4\n5,6,7,8\n";
  const Dataset comma = ReadDataset(WriteTempFile("comma.csv", expected));
  const Dataset tab = ReadDataset(WriteTempFile(
      "tab.tsv", "x1\tx2\tu1\tu2\n1.5\t-2\t3e-3\t4\n5\t6\t7\t8\n"));
  const Dataset semicolon = ReadDataset(WriteTempFile(
      "semicolon.csv", "x1;x2;u1;u2\r\n1.5; -2;3e-3;4\r\n5;6;7;+8\r\n"));
  for (const Dataset* d : {&tab, &semicolon}) {
    EXPECT_EQ(d->x, comma.x);
    EXPECT_EQ(d->u, comma.u);
  }
  CsvReader reader(WriteTempFile("tab2.tsv", "x1\tu1\n1\t2\n"));
  EXPECT_EQ(reader.delimiter(), '\t');
}

TEST(CsvFormats, PandasIndexAndTrailingSeparatorAreIgnored) {
  // df.to_csv() writes an unnamed index column first.
  const Dataset pandas =
      ReadDataset(WriteTempFile("pandas.csv", ",x1,u1\n0,1.5,2\n1,3,4\n"));
  EXPECT_EQ(pandas.x(1, 0), 3);
  EXPECT_EQ(pandas.u(1, 0), 4);
  const Dataset trailing =
      ReadDataset(WriteTempFile("trailing.csv", "x1,u1,\n1.5,2,\n3,4,\n"));
  EXPECT_EQ(trailing.u(1, 0), 4);
  // The ignored columns may hold anything.
  const Dataset text = ReadDataset(
      WriteTempFile("index_text.csv", ",x1,u1\nrow a,1,2\nrow b,3,4\n"));
  EXPECT_EQ(text.size(), 2);
}

TEST(CsvFormats, HintsForFilesThatDoNotMatchTheirHeader) {
  // numpy.savetxt(..., header='x1,u1') writes "# x1,u1".
  std::string error = ErrorOf("savetxt.csv", "# x1,u1\n1,2\n3,4\n");
  EXPECT_NE(error.find("savetxt.csv:2: the header line holds only numbers"),
            std::string::npos)
      << error;
  EXPECT_NE(error.find("the header line starts with '#'"), std::string::npos)
      << error;
  EXPECT_NE(error.find("comments=''"), std::string::npos) << error;
  // No comment before a numeric header: no savetxt hint.
  error = ErrorOf("numbers.csv", "1,2\n3,4\n");
  EXPECT_NE(error.find("holds only numbers"), std::string::npos) << error;
  EXPECT_EQ(error.find("'#'"), std::string::npos) << error;
  // Tab-separated rows under a comma header.
  error = ErrorOf("mixed.csv", "x1,u1\n1\t2\n");
  EXPECT_NE(error.find("mixed.csv:2:1:"), std::string::npos) << error;
  EXPECT_NE(error.find("the line has tabs but the header is separated by "
                       "commas"),
            std::string::npos)
      << error;
  // Semicolon rows under a comma header.
  error = ErrorOf("mixed2.csv", "x1,u1\n1;2\n");
  EXPECT_NE(error.find("semicolons"), std::string::npos) << error;
  // A decimal comma in a semicolon file.
  error = ErrorOf("decimal.csv", "x1;u1\n1,5;2\n");
  EXPECT_NE(error.find("decimal.csv:2:1:"), std::string::npos) << error;
  EXPECT_NE(error.find("decimal commas"), std::string::npos) << error;
  // A header with a trailing comma over rows without one.
  error = ErrorOf("short.csv", "x1,u1,\n1,2\n");
  EXPECT_NE(error.find("only 2 fields"), std::string::npos) << error;
}

TEST(CsvFormats, UnusedColumnsAreNotParsedButStillCounted) {
  // A row with too few fields is still an error, skipped columns or not.
  const std::string error = ErrorOf("ragged.csv", "joint,x1,u1\nshoulder,1\n");
  EXPECT_NE(error.find("ragged.csv:2:3: only 2 fields"), std::string::npos)
      << error;
  // Many rows: the parallel parse skips as well.
  std::string text = "name,x1,u1,comment\n";
  for (int i = 0; i < 20000; ++i) {
    text += "j" + std::to_string(i) + "," + std::to_string(i) + ",1,n/a\n";
  }
  const Dataset d = ReadDataset(WriteTempFile("many.csv", text));
  EXPECT_EQ(d.size(), 20000);
  EXPECT_EQ(d.x(19999, 0), 19999);
}

}  // namespace
}  // namespace nullspace
