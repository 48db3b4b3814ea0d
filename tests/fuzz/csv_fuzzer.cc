// libFuzzer target: the CSV reader (datasets/io/csv.h) and DatasetFromCsv.
//
// Any input must end in a table or an InputError; anything else (another
// exception, a crash, a sanitizer report, a hang) is a bug. On success the
// table's invariants are checked, every value of a named column must survive
// the writer's number format exactly, and DatasetFromCsv must either throw
// InputError or return a data set that passes Validate().
#include <cmath>
#include <cstdint>
#include <cstdlib>
#include <string>

#include "tests/fuzz/fuzz_util.h"
#include <nullspace/base/error.h>
#include <nullspace/datasets/dataset.h>
#include <nullspace/datasets/io/csv.h>

namespace {

void Check(bool ok) {
  if (!ok) std::abort();
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  static nullspace::fuzzing::MemoryFile file;
  const std::string& path = file.Set(data, size);
  nullspace::CsvTable table;
  try {
    table = nullspace::ReadCsv(path);
  } catch (const nullspace::InputError&) {
    return 0;
  }
  Check(!table.columns.empty());
  Check(table.values.cols() == static_cast<int64_t>(table.columns.size()));
  Check(static_cast<int64_t>(table.lines.size()) == table.values.rows());
  for (int64_t r = 0; r < table.values.rows(); ++r) {
    Check(table.lines[r] > table.header_line);
    for (int64_t c = 0; c < table.values.cols(); ++c) {
      const double v = table.values(r, c);
      // A column without a name is skipped unparsed and holds NaN.
      if (table.columns[c].empty()) {
        Check(std::isnan(v));
        continue;
      }
      Check(std::isfinite(v));
      std::string text;
      nullspace::AppendCsvNumber(v, &text);
      double back = 0.0;
      std::string why;
      Check(nullspace::ParseCsvNumber(text, &back, &why));
      Check(back == v && std::signbit(back) == std::signbit(v));
    }
  }
  // Every combination of requirements, driven by the first byte.
  nullspace::DatasetRequirements required;
  const uint8_t bits = size > 0 ? data[0] : 0;
  required.u = bits & 1;
  required.projection = bits & 2;
  required.traj = bits & 4;
  required.a = bits & 8;
  try {
    const nullspace::Dataset dataset =
        nullspace::DatasetFromCsv(table, required);
    Check(dataset.dim >= 1);
    Check(dataset.size() == table.values.rows());
    if (dataset.size() > 0) {
      dataset.Validate();
      (void)dataset.Projection(0);
    }
    Check(!required.u || dataset.has_u() || dataset.size() == 0);
  } catch (const nullspace::InputError&) {
  }
  return 0;
}
