// nullspace predict --model MODEL.json --input POINTS.csv --output OUT.csv
//                   [--columns MAPPING]
//
// Streams: a CSV input is read, evaluated and written in chunks of rows, so
// memory does not depend on the input's size (an endless pipe is fine). An
// HDF5 input (datasets/io/hdf5_reader.h) is read whole. --columns maps the
// recording's names to x (as a problem file's columns: key).
#include <gflags/gflags.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <string>
#include <vector>

#include "app/commands.h"
#include "base/output_set.h"
#include "problems/column_mapping_file.h"
#include <nullspace/base/error.h>
#include <nullspace/datasets/dataset.h>
#include <nullspace/datasets/io/csv.h>
#include <nullspace/datasets/io/hdf5_reader.h>
#include <nullspace/datasets/io/recording.h>
#include <nullspace/models/constraint_model.h>
#include <nullspace/models/model_file.h>

DECLARE_string(model);
DECLARE_string(input);
DECLARE_string(output);
DECLARE_string(columns);

namespace nullspace {

using internal::OutputSet;
using internal::ParseColumnMappingText;

const char kPredictUsage[] =
    "usage: nullspace predict --model MODEL.json --input POINTS.csv "
    "--output OUT.csv [--columns MAPPING]\n"
    "\n"
    "Evaluates a model at the x columns of POINTS.csv and writes OUT.csv with\n"
    "columns x1…xD, a1…aD and, for potential models, phi; for a component\n"
    "model x1…xD, v1…vD; for a constraint model x1…xD, N1_1…ND_D and the\n"
    "rows A1_1…Ak_D (a task-row model needs the J columns in POINTS.csv).\n"
    "'-' as --input reads standard input, as --output writes standard\n"
    "output. A CSV input is streamed: memory does not grow with its size; an\n"
    "HDF5 input is read whole.\n"
    "\n"
    "  --columns MAPPING  which columns (or HDF5 datasets) hold x, as a\n"
    "                     problem file's columns: key, e.g. '{x: q}' or\n"
    "                     '{x: [q1, q2, q3]}' (docs/recordings.md)\n";

namespace {

// Values (rows × columns) read and evaluated at once.
constexpr int64_t kChunkValues = int64_t{1} << 16;
// Output text buffered before it goes to the file.
constexpr size_t kWriteBytes = size_t{1} << 20;

// The predicted columns after x1…xD: their names and, per point, values.
std::vector<std::string> PredictedColumns(const ModelFile& model) {
  const int dim = model.dim();
  std::vector<std::string> columns;
  auto add_matrix = [&](const char* prefix, int rows) {
    for (int r = 1; r <= rows; ++r) {
      for (int c = 1; c <= dim; ++c) {
        columns.push_back(prefix + std::to_string(r) + "_" + std::to_string(c));
      }
    }
  };
  if (model.constraint) {
    add_matrix("N", dim);
    add_matrix("A", model.constraint->rows());
    return columns;
  }
  const char* prefix = model.method == Method::kComponent ? "v" : "a";
  for (int d = 1; d <= dim; ++d) columns.push_back(prefix + std::to_string(d));
  if (model.model->has_potential()) columns.push_back("phi");
  return columns;
}

// Values of PredictedColumns at sample n; false where a constraint model's
// rows are rank deficient.
bool PredictAt(const ModelFile& model, const Dataset& points, int64_t n,
               std::vector<double>* values) {
  const double* x = points.x.row(n).data();
  if (model.constraint) {
    const ConstraintModel& constraint = *model.constraint;
    const int dim = constraint.dim();
    const double* j = constraint.needs_task_jacobian()
                          ? points.task_jacobian.row(n).data()
                          : nullptr;
    RowMatrix a;
    if (!constraint.Rows(x, j, &a)) return false;
    const RowMatrix projection =
        RowMatrix::Identity(dim, dim) - a.transpose() * a;
    values->assign(projection.data(), projection.data() + projection.size());
    values->insert(values->end(), a.data(), a.data() + a.size());
    return true;
  }
  const int dim = model.dim();
  const bool potential = model.model->has_potential();
  values->resize(static_cast<size_t>(dim + (potential ? 1 : 0)));
  model.model->Evaluate(x, values->data());
  if (potential) values->back() = model.model->Potential(x);
  return true;
}

// A task-row constraint model needs the task Jacobian columns.
void CheckTaskJacobian(const ModelFile& model, const Dataset& points) {
  if (!model.constraint || !model.constraint->needs_task_jacobian()) return;
  if (!points.has_task_jacobian() ||
      points.task_rows != model.constraint->task_rows()) {
    ThrowInputError(FLAGS_input,
                    "the constraint model selects task rows: the points need "
                    "the task Jacobian columns J1_1…J" +
                        std::to_string(model.constraint->task_rows()) + "_" +
                        std::to_string(model.dim()));
  }
}

}  // namespace

int RunPredict(const std::vector<std::string>& positional) {
  if (!positional.empty()) {
    throw InputError("predict takes no positional arguments, got '" +
                     positional[0] + "'");
  }
  if (FLAGS_model.empty() || FLAGS_input.empty() || FLAGS_output.empty()) {
    throw InputError("predict needs --model, --input and --output");
  }
  if (FLAGS_model == "-" && FLAGS_input == "-") {
    throw InputError("--model and --input cannot both be standard input");
  }
  // The output is checked (and its temporary file made) before any work.
  OutputSet outputs({FLAGS_model, FLAGS_input});
  AtomicFile& out = outputs.Add(FLAGS_output);
  const ModelFile model = ReadModelFile(FLAGS_model);
  const int dim = model.dim();
  const std::vector<std::string> predicted = PredictedColumns(model);

  const ColumnMapping mapping =
      FLAGS_columns.empty()
          ? ColumnMapping()
          : ParseColumnMappingText(FLAGS_columns, "--columns");
  std::vector<double> values;
  std::string text;
  // The header line, after the checks of the first chunk (column errors
  // come first, then the dimension, then "no samples").
  const auto start = [&](const Dataset& points, int64_t rows) {
    if (points.dim != dim) {
      ThrowInputError(FLAGS_input, "has states of dimension " +
                                       std::to_string(points.dim) +
                                       " but the model " + FLAGS_model +
                                       " has dimension " + std::to_string(dim));
    }
    if (rows == 0) {
      ThrowInputError(FLAGS_input,
                      "no samples: the file has a header but no data rows");
    }
    for (int d = 1; d <= dim; ++d) {
      text += (d > 1 ? ",x" : "x") + std::to_string(d);
    }
    for (const std::string& name : predicted) text += "," + name;
    text += "\n";
  };
  const auto write = [&](const Dataset& points) {
    CheckTaskJacobian(model, points);
    for (int64_t n = 0; n < points.size(); ++n) {
      const double* x = points.x.row(n).data();
      if (!PredictAt(model, points, n, &values)) {
        ThrowInputError(FLAGS_input, points.LineOf(n), 0,
                        "the learnt constraint rows are rank deficient here");
      }
      bool finite = true;
      for (const double value : values) finite = finite && std::isfinite(value);
      if (!finite) {
        ThrowInputError(FLAGS_input, points.LineOf(n), 0,
                        "the model's prediction is not finite here");
      }
      for (int d = 0; d < dim; ++d) {
        if (d > 0) text += ',';
        AppendCsvNumber(x[d], &text);
      }
      for (const double value : values) {
        text += ',';
        AppendCsvNumber(value, &text);
      }
      text += '\n';
      if (text.size() >= kWriteBytes) {
        out.stream() << text;
        text.clear();
      }
    }
  };
  if (FLAGS_input != "-" && IsHdf5File(FLAGS_input)) {
    const Dataset points = ReadRecording(FLAGS_input, {}, mapping);
    start(points, points.size());
    write(points);
  } else {
    CsvReader reader(FLAGS_input);
    CsvTable table;
    table.path = reader.path();
    std::vector<std::string> columns;
    MapCsvReader(&reader, mapping, &columns);
    table.columns = columns;
    table.header_line = reader.header_line();
    const int64_t chunk_rows = std::max<int64_t>(
        1, kChunkValues / std::max<int64_t>(1, table.columns.size()));
    for (bool first = true;; first = false) {
      const int64_t rows = reader.Read(chunk_rows, &table.values, &table.lines);
      if (rows == 0 && !first) break;
      const Dataset points = DatasetFromCsv(table);
      if (first) start(points, rows);
      write(points);
    }
  }
  out.stream() << text;
  outputs.Commit();
  return 0;
}

}  // namespace nullspace
