// Strict CSV files of named numeric columns (see docs/interface.md).
//
// Lines starting with '#' before the header are comments. The first other
// line is the header; every later line is one sample with exactly as many
// fields as the header. Fields are separated by commas, or by tabs or
// semicolons when the header has no comma but has those (the separator is
// recognised from the header line). Fields are finite decimal or
// scientific numbers (surrounding spaces are allowed); `nan`, `inf`, empty
// fields and text are errors. Line ends are "\n" or "\r\n"; one trailing
// empty line is allowed. Every error names "file:line:column". Columns with
// an empty name (a pandas index, a trailing separator) and columns the caller
// skips are not parsed at all; their values read as NaN.
//
// `CsvReader` reads in chunks of rows, so large files need not fit in memory;
// `ReadCsv` reads a whole file. `WriteCsv` writes numbers in the shortest form
// that reads back to the same double, atomically (see base/atomic_file.h).
#ifndef NULLSPACE_DATASETS_IO_CSV_H_
#define NULLSPACE_DATASETS_IO_CSV_H_

#include <array>
#include <cstdint>
#include <cstdio>
#include <string>
#include <string_view>
#include <vector>

#include <nullspace/base/matrix.h>

namespace nullspace {

class AtomicFile;

struct CsvTable {
  std::string path;                  // for error messages
  std::vector<std::string> columns;  // header names, in file order
  RowMatrix values;                  // rows × columns
  std::vector<int64_t> lines;        // 1-based file line of each row
  int64_t header_line = 1;           // 1-based file line of the header

  int ColumnIndex(const std::string& name) const;  // -1 when absent
};

class CsvReader {
 public:
  // Opens `path` ("-": standard input) and reads its header. Throws
  // InputError.
  explicit CsvReader(const std::string& path);
  ~CsvReader();
  CsvReader(const CsvReader&) = delete;
  CsvReader& operator=(const CsvReader&) = delete;

  const std::string& path() const { return path_; }
  const std::vector<std::string>& columns() const { return columns_; }
  int64_t header_line() const { return header_line_; }
  char delimiter() const { return delimiter_; }

  // Columns whose `skip` entry is true are not parsed from now on (any text
  // is accepted there, and the value read is NaN); `skip` has one entry per
  // column. Empty-named columns are always skipped.
  void SkipColumns(const std::vector<bool>& skip);

  // Threads that parse a batch (solver.threads; 0, the default: every core).
  void set_threads(int threads) { threads_ = threads; }

  // Reads up to `max_rows` further rows into `values` (resized to
  // rows × columns) and their line numbers into `lines` (fewer when their
  // text passes kMaxBatchBytes). Returns the number of rows read; 0 at the
  // end of the file. Throws InputError. Large batches are parsed on up to
  // set_threads() threads; an error names the first bad line in file order.
  int64_t Read(int64_t max_rows, RowMatrix* values,
               std::vector<int64_t>* lines);
  // As Read, but the rows go to `values` from row `at` on (its columns must
  // be the header's); `values` keeps rows below `at` and grows, by at least
  // doubling, when it has too few. Lets ReadCsv parse straight into one
  // table.
  int64_t Append(int64_t max_rows, RowMatrix* values, int64_t at,
                 std::vector<int64_t>* lines);

  // Longest line accepted (bytes); longer lines are an error, so a file
  // without line breaks cannot exhaust memory.
  static constexpr size_t kMaxLineBytes = size_t{64} << 20;
  // Most values (rows × columns) `ReadCsv` holds in memory (2 GiB of
  // doubles); larger files are an error rather than an out-of-memory kill.
  static constexpr int64_t kMaxValues = int64_t{1} << 28;
  // Text of the rows one Read holds at once (they are split first, then
  // parsed together).
  static constexpr size_t kMaxBatchBytes = size_t{64} << 20;
  // Most columns a header may name.
  static constexpr size_t kMaxColumns = size_t{1} << 21;

 private:
  bool NextLine(std::string_view* line);  // false at end of file
  void ReadHeader();
  // Parses `count` lines (byte offsets from buffer_, lengths, line numbers)
  // into consecutive rows of the header's width from `rows` on, on several
  // threads when there are many; throws the error of the first bad line in file
  // order.
  void ParseLines(const size_t* offsets, const size_t* sizes,
                  const int64_t* line_numbers, int64_t count,
                  double* rows) const;
  // ParseLines' work on lines [begin, end), for one separator and with or
  // without skipped columns; returns false and sets the failure at the first
  // bad line.
  template <char kDelimiter, bool kSkips>
  bool ParseRange(const size_t* offsets, const size_t* sizes, int64_t begin,
                  int64_t end, double* rows, int64_t* bad_index,
                  int64_t* bad_column, std::string* message) const;
  // Read and Append: `values` is resized to the rows read (append false) or
  // grown to hold them from row `at` (append true).
  int64_t ReadRows(int64_t max_rows, RowMatrix* values, int64_t at, bool append,
                   std::vector<int64_t>* lines);

  std::string path_;
  std::FILE* file_ = nullptr;
  char* buffer_ = nullptr;  // bytes [begin_, end_) are read but not used
  size_t capacity_ = 0;
  size_t begin_ = 0;
  size_t end_ = 0;
  // While a batch is collected, NextLine keeps the bytes from here on (so
  // earlier lines of the batch stay in the buffer); npos: none kept.
  size_t keep_from_ = static_cast<size_t>(-1);
  bool at_eof_ = false;
  int64_t line_number_ = 0;
  int64_t header_line_ = 0;
  bool saw_empty_line_ = false;  // only allowed as the very last line
  std::vector<std::string> columns_;
  char delimiter_ = ',';
  std::vector<bool> skip_;  // per column; empty when none is skipped
  int threads_ = 0;         // base/parallel_for.h: 0 is every core
  // The last comment line before the header (cut), for the hint when the
  // header is really in a comment (numpy's savetxt).
  std::string last_comment_;
  int64_t last_comment_line_ = 0;
  // Its commas, tabs and semicolons.
  std::array<int64_t, 3> last_comment_separators_ = {0, 0, 0};
};

// Reads a whole CSV file, parsing on `threads` threads (0: every core).
// Throws InputError.
CsvTable ReadCsv(const std::string& path, int threads = 0);
// Reads the rest of an open file (after SkipColumns, say) into a table.
CsvTable ReadCsv(CsvReader* reader);

// Parses one field as a finite double; returns false when it is not one and
// sets `*why` to the reason.
bool ParseCsvNumber(std::string_view field, double* value, std::string* why);

// Appends the shortest decimal form of `value` that parses back exactly.
void AppendCsvNumber(double value, std::string* out);

// Writes a table atomically; `values` must have `columns.size()` columns.
void WriteCsv(const std::string& path, const std::vector<std::string>& columns,
              const RowMatrix& values);
// The same into `file` (of an OutputSet), which the caller commits.
void WriteCsv(AtomicFile* file, const std::vector<std::string>& columns,
              const RowMatrix& values);

}  // namespace nullspace

#endif  // NULLSPACE_DATASETS_IO_CSV_H_
