#include "datasets/io/csv.h"

#include <fast_float/fast_float.h>
#include <glog/logging.h>
#include <sys/stat.h>

#include <algorithm>
#include <cerrno>
#include <charconv>
#include <cmath>
#include <cstdlib>
#include <cstring>
#include <limits>
#include <set>

#include "base/output_checks.h"
#include "base/parallel_for.h"
#include <nullspace/base/atomic_file.h>
#include <nullspace/base/error.h>

namespace nullspace {

using internal::CheckPathText;
using internal::IsStandardStream;
using internal::ParallelFor;
using internal::ParallelWorkers;

namespace {

std::string_view Trim(std::string_view s) {
  while (!s.empty() && (s.front() == ' ' || s.front() == '\t')) {
    s.remove_prefix(1);
  }
  while (!s.empty() && (s.back() == ' ' || s.back() == '\t')) {
    s.remove_suffix(1);
  }
  return s;
}

// Shows a field in an error message: printable, quoted, cut when long.
std::string Quote(std::string_view field) {
  std::string out = "'";
  for (size_t i = 0; i < field.size() && i < 40; ++i) {
    const unsigned char c = static_cast<unsigned char>(field[i]);
    if (c >= 0x20 && c < 0x7f) {
      out += static_cast<char>(c);
    } else {
      char hex[8];
      std::snprintf(hex, sizeof(hex), "\\x%02x", c);
      out += hex;
    }
  }
  if (field.size() > 40) out += "...";
  return out + "'";
}

// Bytes read at a time (CsvReader::NextLine).
constexpr size_t kReadBlock = size_t{1} << 16;

// A number's first characters: a digit or '.', after an optional '-'
// (from_chars also accepts "nan" and "inf" spellings; the format does not).
bool StartsLikeNumber(std::string_view text) {
  if (!text.empty() && text.front() == '-') text.remove_prefix(1);
  return !text.empty() &&
         ((text.front() >= '0' && text.front() <= '9') || text.front() == '.');
}

bool IsBinary(std::string_view line) {
  for (const char ch : line) {
    const unsigned char c = static_cast<unsigned char>(ch);
    if (c < 0x20 && c != '\t') return true;
  }
  return false;
}

}  // namespace

int CsvTable::ColumnIndex(const std::string& name) const {
  for (size_t i = 0; i < columns.size(); ++i) {
    if (columns[i] == name) return static_cast<int>(i);
  }
  return -1;
}

bool ParseCsvNumber(std::string_view field, double* value, std::string* why) {
  field = Trim(field);
  if (field.empty()) {
    *why = "empty field";
    return false;
  }
  if (field.front() == '+') field.remove_prefix(1);
  if (!StartsLikeNumber(field)) {
    *why = Quote(field) + " is not a number";
    return false;
  }
  const char* begin = field.data();
  const char* end = begin + field.size();
  const auto result = std::from_chars(begin, end, *value);
  if (result.ec == std::errc::result_out_of_range) {
    // libstdc++ reports both overflow and underflow; underflow to a
    // subnormal or zero is a valid number, so let strtod decide.
    std::string copy(field);
    errno = 0;
    char* stop = nullptr;
    *value = std::strtod(copy.c_str(), &stop);
    if (stop == copy.c_str() + copy.size() && std::isfinite(*value)) {
      return true;
    }
    *why = Quote(field) + " is out of the range of a double";
    return false;
  }
  if (result.ec != std::errc() || result.ptr != end) {
    *why = Quote(field) + " is not a number";
    return false;
  }
  if (!std::isfinite(*value)) {
    *why = Quote(field) + " is not a finite number";
    return false;
  }
  return true;
}

namespace {

// The common field, a plain number directly followed by the separator or the
// line's end: parsed from `*start` on in one pass (fast_float stops at the
// separator), `*start` moved to that separator or end. Anything else (spaces,
// '+', nan, overflow, errors) returns false and is left to ParseCsvNumber,
// which gives the same value wherever this one accepts (both round
// correctly; fast_float gives underflow its subnormal or zero as strtod
// does). fast_float rather than std::from_chars: 15 vs 20 ns per number of
// the benchmark's files.
template <char kDelimiter>
bool FastNumber(std::string_view line, size_t* start, double* value) {
  if (!StartsLikeNumber(line.substr(*start))) return false;
  const char* begin = line.data() + *start;
  const char* end = line.data() + line.size();
  const auto result = fast_float::from_chars(begin, end, *value);
  if (result.ec != std::errc() ||
      (result.ptr != end && *result.ptr != kDelimiter) ||
      !std::isfinite(*value)) {
    return false;
  }
  *start = static_cast<size_t>(result.ptr - line.data());
  return true;
}

const char* DelimiterName(char delimiter) {
  return delimiter == '\t'  ? "tabs"
         : delimiter == ';' ? "semicolons"
                            : "commas";
}

// A hint for text that holds another file's separator (a TSV row under a
// comma header, a decimal comma in a semicolon file); "" when none applies.
std::string DelimiterHint(std::string_view text, char delimiter) {
  if (delimiter == ';' && text.find(',') != std::string_view::npos) {
    return " (the file is separated by semicolons and the field has a "
           "comma: decimal commas are not read, write 1.5 rather than 1,5)";
  }
  for (const char other : {'\t', ';', ','}) {
    if (other != delimiter && text.find(other) != std::string_view::npos) {
      return std::string(" (the line has ") + DelimiterName(other) +
             " but the header is separated by " + DelimiterName(delimiter) +
             ": the separator is taken from the header line)";
    }
  }
  return "";
}

}  // namespace

void AppendCsvNumber(double value, std::string* out) {
  char text[64];
  const auto result = std::to_chars(text, text + sizeof(text), value);
  out->append(text, result.ptr);
}

CsvReader::CsvReader(const std::string& path) : path_(path) {
  CheckPathText(path);
  struct stat info;
  const bool stated = stat(path.c_str(), &info) == 0;
  if (stated && S_ISDIR(info.st_mode)) {
    ThrowInputError(path, "is a directory, not a file");
  }
  file_ = IsStandardStream(path) ? stdin : std::fopen(path.c_str(), "rb");
  if (file_ == nullptr) {
    ThrowInputError(path, std::string("cannot open: ") + std::strerror(errno));
  }
  if (file_ != stdin && stated && S_ISREG(info.st_mode) && info.st_size > 0) {
    // Room for the whole file (or one batch of it) at once: growing the
    // buffer by doubling copied it each time (the heap keeps large blocks,
    // app/main.cc, so realloc moves them).
    capacity_ = std::min(static_cast<size_t>(info.st_size), kMaxBatchBytes) +
                2 * kReadBlock;
    buffer_ = static_cast<char*>(std::malloc(capacity_));
    if (buffer_ == nullptr) capacity_ = 0;  // NextLine grows it as before
  }
  // The destructor does not run when a constructor throws.
  try {
    ReadHeader();
  } catch (...) {
    if (file_ != stdin) std::fclose(file_);
    file_ = nullptr;
    std::free(buffer_);
    buffer_ = nullptr;
    throw;
  }
}

void CsvReader::ReadHeader() {
  const std::string& path = path_;
  std::string_view line;
  while (true) {
    if (!NextLine(&line)) ThrowInputError(path, "empty file: no header line");
    // A UTF-8 byte order mark (spreadsheets write one) is not part of the
    // first name.
    if (line_number_ == 1 && line.substr(0, 3) == "\xEF\xBB\xBF") {
      line.remove_prefix(3);
    }
    if (!line.empty() && line.front() == '#') {
      last_comment_ = std::string(line.substr(0, 80));
      last_comment_line_ = line_number_;
      last_comment_separators_ = {std::count(line.begin(), line.end(), ','),
                                  std::count(line.begin(), line.end(), '\t'),
                                  std::count(line.begin(), line.end(), ';')};
      continue;
    }
    break;
  }
  header_line_ = line_number_;
  if (IsBinary(line)) {
    ThrowInputError(path, header_line_, 0,
                    "binary data where the header should be");
  }
  if (Trim(line).empty()) {
    ThrowInputError(path, header_line_, 0, "empty header line");
  }
  // Commas, unless the header has none but has tabs or semicolons.
  if (line.find(',') == std::string_view::npos) {
    if (line.find('\t') != std::string_view::npos) {
      delimiter_ = '\t';
    } else if (line.find(';') != std::string_view::npos) {
      delimiter_ = ';';
    }
  }
  std::set<std::string> seen;
  size_t start = 0;
  bool all_numbers = true;
  while (true) {
    const size_t comma = line.find(delimiter_, start);
    const std::string_view raw =
        line.substr(start, comma == std::string_view::npos ? line.size() - start
                                                           : comma - start);
    std::string name(Trim(raw));
    const int64_t column = static_cast<int64_t>(columns_.size()) + 1;
    if (name.size() >= 2 && name.front() == '"' && name.back() == '"') {
      name = name.substr(1, name.size() - 2);
    }
    double number;
    std::string why;
    all_numbers = all_numbers && ParseCsvNumber(name, &number, &why);
    // An empty name (a pandas index column, a trailing separator) is a column
    // nobody can use: it is skipped, not parsed.
    if (!name.empty() && !seen.insert(name).second) {
      ThrowInputError(path, header_line_, column,
                      "column " + Quote(name) + " appears twice");
    }
    columns_.push_back(name);
    if (columns_.size() > kMaxColumns) {
      ThrowInputError(path, header_line_, column,
                      "more than " + std::to_string(kMaxColumns) + " columns");
    }
    if (comma == std::string_view::npos) break;
    start = comma + 1;
  }
  if (all_numbers) {
    std::string message =
        "the header line holds only numbers: a data file needs a header "
        "line naming its columns (x1, …, u1, …)";
    const int64_t separators =
        last_comment_separators_[delimiter_ == ','    ? 0
                                 : delimiter_ == '\t' ? 1
                                                      : 2];
    if (last_comment_line_ > 0 &&
        separators + 1 == static_cast<int64_t>(columns_.size())) {
      message += "; the header line starts with '#' (line " +
                 std::to_string(last_comment_line_) + ": " +
                 Quote(last_comment_) +
                 ") and is read as a comment, as numpy.savetxt writes it: "
                 "pass comments='' to savetxt, or remove the '# '";
    }
    ThrowInputError(path, header_line_, 0, message);
  }
  for (size_t c = 0; c < columns_.size(); ++c) {
    if (columns_[c].empty()) {
      skip_.resize(columns_.size(), false);
      skip_[c] = true;
    }
  }
}

void CsvReader::SkipColumns(const std::vector<bool>& skip) {
  CHECK_EQ(skip.size(), columns_.size());
  skip_.resize(columns_.size(), false);
  bool any = false;
  for (size_t c = 0; c < skip.size(); ++c) {
    skip_[c] = skip_[c] || skip[c];
    any = any || skip_[c];
  }
  if (!any) skip_.clear();
}

CsvReader::~CsvReader() {
  if (file_ != nullptr && file_ != stdin) std::fclose(file_);
  std::free(buffer_);
}

bool CsvReader::NextLine(std::string_view* line) {
  // Reads in blocks and never holds more than one line (at most
  // kMaxLineBytes) plus one block, whatever the file (no line breaks at all,
  // /dev/zero, a pipe).
  size_t searched = begin_;
  while (true) {
    const void* found =
        end_ > searched ? std::memchr(buffer_ + searched, '\n', end_ - searched)
                        : nullptr;
    if (found != nullptr || (at_eof_ && begin_ < end_)) {
      const size_t stop =
          found != nullptr
              ? static_cast<size_t>(static_cast<const char*>(found) - buffer_)
              : end_;
      ++line_number_;
      if (stop - begin_ > kMaxLineBytes) {
        ThrowInputError(
            path_, line_number_, 0,
            "line longer than " + std::to_string(kMaxLineBytes) + " bytes");
      }
      size_t n = stop - begin_;
      if (n > 0 && buffer_[begin_ + n - 1] == '\r') --n;
      *line = std::string_view(buffer_ + begin_, n);
      begin_ = found != nullptr ? stop + 1 : end_;
      return true;
    }
    if (at_eof_) return false;
    if (end_ - begin_ > kMaxLineBytes) {
      ThrowInputError(
          path_, line_number_ + 1, 0,
          "line longer than " + std::to_string(kMaxLineBytes) + " bytes");
    }
    // Make room for one more block: drop the used bytes (those before a
    // batch being collected are kept), then grow.
    const size_t drop = std::min(begin_, keep_from_);
    if (drop > 0) {
      std::memmove(buffer_, buffer_ + drop, end_ - drop);
      end_ -= drop;
      searched -= drop;
      begin_ -= drop;
      if (keep_from_ != static_cast<size_t>(-1)) keep_from_ -= drop;
    }
    searched = end_;
    if (capacity_ - end_ < kReadBlock) {
      const size_t wanted = std::max(capacity_ * 2, end_ + kReadBlock);
      char* grown = static_cast<char*>(std::realloc(buffer_, wanted));
      if (grown == nullptr) ThrowInputError(path_, "out of memory");
      buffer_ = grown;
      capacity_ = wanted;
    }
    const size_t got = std::fread(buffer_ + end_, 1, capacity_ - end_, file_);
    end_ += got;
    if (got == 0) {
      if (std::ferror(file_)) {
        ThrowInputError(path_, line_number_ + 1, 0,
                        std::string("read error: ") + std::strerror(errno));
      }
      at_eof_ = true;
    }
  }
}

template <char kDelimiter, bool kSkips>
bool CsvReader::ParseRange(const size_t* offsets, const size_t* sizes,
                           int64_t begin, int64_t end, double* rows,
                           int64_t* bad_index, int64_t* bad_column,
                           std::string* message) const {
  const int64_t width = static_cast<int64_t>(columns_.size());
  std::string why;
  auto fail = [&](int64_t i, int64_t column, std::string text) {
    *bad_index = i;
    *bad_column = column;
    *message = std::move(text);
    return false;
  };
  for (int64_t i = begin; i < end; ++i) {
    const std::string_view line(buffer_ + offsets[i], sizes[i]);
    double* row = rows + i * width;
    int64_t column = 0;
    size_t start = 0;
    while (true) {
      if constexpr (kSkips) {
        if (column < width && skip_[column]) {
          // Not parsed: whatever the text, up to the separator.
          row[column] = std::numeric_limits<double>::quiet_NaN();
          ++column;
          const size_t next = line.find(kDelimiter, start);
          if (next == std::string_view::npos) break;
          start = next + 1;
          continue;
        }
      }
      if (column < width &&
          FastNumber<kDelimiter>(line, &start, &row[column])) {
        ++column;
        if (start == line.size()) break;
        ++start;  // past the separator
        continue;
      }
      const size_t comma = line.find(kDelimiter, start);
      const size_t stop = comma == std::string_view::npos ? line.size() : comma;
      if (column >= width) {
        return fail(i, column + 1,
                    "more fields than the " + std::to_string(width) +
                        " columns of the header" +
                        DelimiterHint(line, kDelimiter));
      }
      const std::string_view field = line.substr(start, stop - start);
      if (!ParseCsvNumber(field, &row[column], &why)) {
        return fail(i, column + 1,
                    why + " (column '" + columns_[column] + "')" +
                        DelimiterHint(field, kDelimiter));
      }
      ++column;
      if (comma == std::string_view::npos) break;
      start = comma + 1;
    }
    if (column < width) {
      return fail(i, column + 1,
                  "only " + std::to_string(column) +
                      " fields, the header has " + std::to_string(width) +
                      " columns" + DelimiterHint(line, kDelimiter));
    }
  }
  return true;
}

void CsvReader::ParseLines(const size_t* offsets, const size_t* sizes,
                           const int64_t* line_numbers, int64_t count,
                           double* rows) const {
  // The first error of a range: its index in the batch, column, message.
  struct Failure {
    int64_t index = -1;
    int64_t column = 0;
    std::string message;
  };
  // One instance per separator and skipping, so the common case (commas,
  // every column parsed) runs the loop it always ran.
  auto parse = [&](int64_t begin, int64_t end, Failure* failure) {
    int64_t* i = &failure->index;
    int64_t* c = &failure->column;
    std::string* m = &failure->message;
    const bool skips = !skip_.empty();
    switch (delimiter_) {
      case '\t':
        skips
            ? ParseRange<'\t', true>(offsets, sizes, begin, end, rows, i, c, m)
            : ParseRange<'\t', false>(offsets, sizes, begin, end, rows, i, c,
                                      m);
        break;
      case ';':
        skips
            ? ParseRange<';', true>(offsets, sizes, begin, end, rows, i, c, m)
            : ParseRange<';', false>(offsets, sizes, begin, end, rows, i, c, m);
        break;
      default:
        skips
            ? ParseRange<',', true>(offsets, sizes, begin, end, rows, i, c, m)
            : ParseRange<',', false>(offsets, sizes, begin, end, rows, i, c, m);
    }
  };
  // Enough lines per worker to pay for starting its thread.
  const int64_t min_lines_per_worker = 2048;
  std::vector<Failure> failures(
      ParallelWorkers(count, threads_, min_lines_per_worker));
  ParallelFor(count, threads_, min_lines_per_worker,
              [&](int64_t begin, int64_t end, int worker) {
                parse(begin, end, &failures[worker]);
              });
  for (const Failure& failure : failures) {
    if (failure.index >= 0) {
      ThrowInputError(path_, line_numbers[failure.index], failure.column,
                      failure.message);
    }
  }
}

int64_t CsvReader::Read(int64_t max_rows, RowMatrix* values,
                        std::vector<int64_t>* lines) {
  return ReadRows(max_rows, values, 0, false, lines);
}

int64_t CsvReader::Append(int64_t max_rows, RowMatrix* values, int64_t at,
                          std::vector<int64_t>* lines) {
  CHECK_EQ(values->cols(), static_cast<int64_t>(columns_.size()));
  CHECK(at >= 0 && at <= values->rows());
  return ReadRows(max_rows, values, at, true, lines);
}

int64_t CsvReader::ReadRows(int64_t max_rows, RowMatrix* values, int64_t at,
                            bool append, std::vector<int64_t>* lines) {
  const int64_t width = static_cast<int64_t>(columns_.size());
  // Room for `rows` rows from `at`; their first value.
  auto destination = [&](int64_t rows) -> double* {
    if (!append) {
      values->resize(rows, width);
    } else if (values->rows() < at + rows) {
      // Row-major with unchanged columns: Eigen reallocates in place.
      values->conservativeResize(std::max(at + rows, 2 * values->rows()),
                                 width);
    }
    return values->data() + at * width;
  };
  max_rows = std::max<int64_t>(max_rows, 0);
  lines->clear();
  // Collect the lines first (finding line ends is fast), then parse them
  // all at once; the buffer keeps them until then.
  // Offsets are kept relative to the batch's first byte (keep_from_),
  // which NextLine moves when it drops bytes or grows the buffer.
  std::vector<size_t> offsets, sizes;
  std::string_view line;
  keep_from_ = begin_;
  bool empty_line_inside = false;
  size_t batch_bytes = 0;
  try {
    while (static_cast<int64_t>(lines->size()) < max_rows && NextLine(&line)) {
      if (line.empty()) {
        // Allowed only as the last line of the file.
        saw_empty_line_ = true;
        continue;
      }
      if (saw_empty_line_) {
        empty_line_inside = true;
        break;
      }
      offsets.push_back(static_cast<size_t>(line.data() - buffer_) -
                        keep_from_);
      sizes.push_back(line.size());
      lines->push_back(line_number_);
      // Bounds the text held for one batch, whatever the line lengths.
      batch_bytes += line.size() + 1;
      if (batch_bytes >= kMaxBatchBytes) break;
    }
  } catch (const InputError&) {
    // A later line cannot be read: report an earlier bad line first.
    for (size_t& offset : offsets) offset += keep_from_;
    keep_from_ = static_cast<size_t>(-1);
    const int64_t rows = static_cast<int64_t>(lines->size());
    ParseLines(offsets.data(), sizes.data(), lines->data(), rows,
               destination(rows));
    throw;
  }
  for (size_t& offset : offsets) offset += keep_from_;
  keep_from_ = static_cast<size_t>(-1);
  const int64_t rows = static_cast<int64_t>(lines->size());
  // Errors in file order: a bad earlier line before the empty line.
  ParseLines(offsets.data(), sizes.data(), lines->data(), rows,
             destination(rows));
  if (empty_line_inside) {
    ThrowInputError(path_, line_number_ - 1, 0,
                    "empty line inside the data (only a trailing empty "
                    "line is allowed)");
  }
  return rows;
}

CsvTable ReadCsv(const std::string& path, int threads) {
  CsvReader reader(path);
  reader.set_threads(threads);
  return ReadCsv(&reader);
}

CsvTable ReadCsv(CsvReader* open) {
  CsvReader& reader = *open;
  const std::string& path = reader.path();
  CsvTable table;
  table.path = path;
  table.columns = reader.columns();
  table.header_line = reader.header_line();
  std::vector<int64_t> lines;
  int64_t total = 0;
  const int64_t width = static_cast<int64_t>(table.columns.size());
  const int64_t chunk_rows =
      std::max<int64_t>(1, (int64_t{1} << 20) / std::max<int64_t>(1, width));
  // Parsed in place: the table grows by doubling (a realloc, which moves
  // no data for large blocks) and is trimmed at the end.
  table.values.resize(0, width);
  while (true) {
    const int64_t rows =
        reader.Append(chunk_rows, &table.values, total, &lines);
    if (rows == 0) break;
    total += rows;
    if (total >
        CsvReader::kMaxValues / std::max<int64_t>(1, table.columns.size())) {
      ThrowInputError(path, lines.back(), 0,
                      "too much data: more than " +
                          std::to_string(CsvReader::kMaxValues) +
                          " values (rows × columns); split the file or "
                          "drop unused columns");
    }
    table.lines.insert(table.lines.end(), lines.begin(), lines.end());
  }
  table.values.conservativeResize(total, width);
  return table;
}

void WriteCsv(const std::string& path, const std::vector<std::string>& columns,
              const RowMatrix& values) {
  AtomicFile file(path);
  WriteCsv(&file, columns, values);
  file.Commit();
}

void WriteCsv(AtomicFile* file, const std::vector<std::string>& columns,
              const RowMatrix& values) {
  const std::string& path = file->path();
  // The format has no NaN or inf: such a file would not read back.
  for (int64_t r = 0; r < values.rows(); ++r) {
    for (int64_t c = 0; c < values.cols(); ++c) {
      if (!std::isfinite(values(r, c))) {
        ThrowInputError(path, "not written: the value in row " +
                                  std::to_string(r + 1) + ", column '" +
                                  (static_cast<size_t>(c) < columns.size()
                                       ? columns[static_cast<size_t>(c)]
                                       : std::to_string(c + 1)) +
                                  "' is not finite (NaN or inf)");
      }
    }
  }
  std::string text;
  for (size_t c = 0; c < columns.size(); ++c) {
    if (c > 0) text += ',';
    text += columns[c];
  }
  text += '\n';
  for (int64_t r = 0; r < values.rows(); ++r) {
    for (int64_t c = 0; c < values.cols(); ++c) {
      if (c > 0) text += ',';
      AppendCsvNumber(values(r, c), &text);
    }
    text += '\n';
    if (text.size() > (size_t{1} << 20)) {
      file->stream() << text;
      text.clear();
    }
  }
  file->stream() << text;
}

}  // namespace nullspace
