#include "datasets/csv.h"

#include <cerrno>
#include <charconv>
#include <cmath>
#include <cstdlib>
#include <cstring>
#include <set>

#include "base/atomic_file.h"
#include "base/error.h"

namespace nullspace {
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
  // from_chars accepts "nan" and "inf" spellings; the interface does not.
  const char first = field.empty() ? '\0' : field.front();
  const char second = field.size() > 1 ? field[1] : '\0';
  const bool starts_like_number =
      (first >= '0' && first <= '9') || first == '.' ||
      (first == '-' && ((second >= '0' && second <= '9') || second == '.'));
  if (!starts_like_number) {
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

void AppendCsvNumber(double value, std::string* out) {
  char text[64];
  const auto result = std::to_chars(text, text + sizeof(text), value);
  out->append(text, result.ptr);
}

CsvReader::CsvReader(const std::string& path) : path_(path) {
  file_ = std::fopen(path.c_str(), "rb");
  if (file_ == nullptr) {
    ThrowInputError(path, std::string("cannot open: ") + std::strerror(errno));
  }
  try {
    ReadHeader();
  } catch (...) {
    // The destructor does not run when a constructor throws.
    std::fclose(file_);
    std::free(buffer_);
    throw;
  }
}

void CsvReader::ReadHeader() {
  const std::string& path = path_;
  std::string_view line;
  while (true) {
    if (!NextLine(&line)) ThrowInputError(path, "empty file: no header line");
    if (!line.empty() && line.front() == '#') continue;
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
  std::set<std::string> seen;
  size_t start = 0;
  while (true) {
    const size_t comma = line.find(',', start);
    const std::string_view raw =
        line.substr(start, comma == std::string_view::npos ? line.size() - start
                                                           : comma - start);
    std::string name(Trim(raw));
    const int64_t column = static_cast<int64_t>(columns_.size()) + 1;
    if (name.size() >= 2 && name.front() == '"' && name.back() == '"') {
      name = name.substr(1, name.size() - 2);
    }
    if (name.empty()) {
      ThrowInputError(path, header_line_, column, "empty column name");
    }
    if (!seen.insert(name).second) {
      ThrowInputError(path, header_line_, column,
                      "column '" + name + "' appears twice");
    }
    columns_.push_back(name);
    if (comma == std::string_view::npos) break;
    start = comma + 1;
  }
}

CsvReader::~CsvReader() {
  if (file_ != nullptr) std::fclose(file_);
  std::free(buffer_);
}

bool CsvReader::NextLine(std::string_view* line) {
  const ssize_t length = getline(&buffer_, &capacity_, file_);
  if (length < 0) {
    if (std::ferror(file_)) {
      ThrowInputError(path_, line_number_ + 1, 0,
                      std::string("read error: ") + std::strerror(errno));
    }
    return false;
  }
  ++line_number_;
  if (static_cast<size_t>(length) > kMaxLineBytes) {
    ThrowInputError(path_, line_number_, 0,
                    "line longer than " + std::to_string(kMaxLineBytes) +
                        " bytes");
  }
  size_t n = static_cast<size_t>(length);
  if (n > 0 && buffer_[n - 1] == '\n') --n;
  if (n > 0 && buffer_[n - 1] == '\r') --n;
  *line = std::string_view(buffer_, n);
  return true;
}

int64_t CsvReader::Read(int64_t max_rows, RowMatrix* values,
                        std::vector<int64_t>* lines) {
  const int64_t width = static_cast<int64_t>(columns_.size());
  values->resize(max_rows, width);
  lines->clear();
  int64_t rows = 0;
  std::string_view line;
  std::string why;
  while (rows < max_rows && NextLine(&line)) {
    if (line.empty()) {
      // Allowed only as the last line of the file.
      saw_empty_line_ = true;
      continue;
    }
    if (saw_empty_line_) {
      ThrowInputError(path_, line_number_ - 1, 0,
                      "empty line inside the data (only a trailing empty "
                      "line is allowed)");
    }
    double* row = values->row(rows).data();
    int64_t column = 0;
    size_t start = 0;
    while (true) {
      const size_t comma = line.find(',', start);
      const size_t stop = comma == std::string_view::npos ? line.size() : comma;
      if (column >= width) {
        ThrowInputError(path_, line_number_, column + 1,
                        "more fields than the " + std::to_string(width) +
                            " columns of the header");
      }
      if (!ParseCsvNumber(line.substr(start, stop - start), &row[column],
                          &why)) {
        ThrowInputError(path_, line_number_, column + 1,
                        why + " (column '" + columns_[column] + "')");
      }
      ++column;
      if (comma == std::string_view::npos) break;
      start = comma + 1;
    }
    if (column < width) {
      ThrowInputError(path_, line_number_, column + 1,
                      "only " + std::to_string(column) + " fields, the header has " +
                          std::to_string(width) + " columns");
    }
    lines->push_back(line_number_);
    ++rows;
  }
  values->conservativeResize(rows, width);
  return rows;
}

CsvTable ReadCsv(const std::string& path) {
  CsvReader reader(path);
  CsvTable table;
  table.path = path;
  table.columns = reader.columns();
  table.header_line = reader.header_line();
  std::vector<RowMatrix> chunks;
  std::vector<int64_t> lines;
  int64_t total = 0;
  const int64_t chunk_rows = std::max<int64_t>(
      1, (int64_t{1} << 20) / std::max<int64_t>(1, table.columns.size()));
  while (true) {
    RowMatrix chunk;
    const int64_t rows = reader.Read(chunk_rows, &chunk, &lines);
    if (rows == 0) break;
    total += rows;
    table.lines.insert(table.lines.end(), lines.begin(), lines.end());
    chunks.push_back(std::move(chunk));
  }
  table.values.resize(total, static_cast<int64_t>(table.columns.size()));
  int64_t at = 0;
  for (const RowMatrix& chunk : chunks) {
    table.values.middleRows(at, chunk.rows()) = chunk;
    at += chunk.rows();
  }
  return table;
}

void WriteCsv(const std::string& path, const std::vector<std::string>& columns,
              const RowMatrix& values) {
  AtomicFile file(path);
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
      file.stream() << text;
      text.clear();
    }
  }
  file.stream() << text;
  file.Commit();
}

}  // namespace nullspace
