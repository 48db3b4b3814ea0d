#include "datasets/dataset.h"

#include <algorithm>
#include <cmath>
#include <map>
#include <optional>
#include <utility>
#include <vector>

#include "base/parallel_for.h"
#include <nullspace/base/error.h>
#include <nullspace/datasets/io/column_mapping.h>

namespace nullspace {

using internal::ParallelFor;

namespace {

// Largest state dimension D accepted.
constexpr int kMaxDim = 100000;

// Parses a positive decimal index without leading zeros ("12"); nullopt
// otherwise. Indices above kMaxDim are returned as kMaxDim + 1.
std::optional<int> ParseIndex(const std::string& text) {
  if (text.empty() || text[0] == '0') return std::nullopt;
  int value = 0;
  for (const char c : text) {
    if (c < '0' || c > '9') return std::nullopt;
    if (value <= kMaxDim) value = value * 10 + (c - '0');
  }
  return std::min(value, kMaxDim + 1);
}

[[noreturn]] void ThrowTooLarge(const CsvTable& table, int64_t header_line,
                                int column, const std::string& name) {
  ThrowInputError(table.path, header_line, column + 1,
                  "column '" + name +
                      "': index exceeds the largest supported "
                      "state dimension D = " +
                      std::to_string(kMaxDim));
}

// Column indices of one vector quantity ("x", "u", "a") by 1-based index.
using VectorColumns = std::map<int, int>;

struct ColumnMap {
  VectorColumns x, u, a, v;
  std::map<std::pair<int, int>, int> projection, jacobian;
  int traj = -1, t = -1, phi = -1, constraint = -1;
};

ColumnMap MapColumns(const CsvTable& table, int64_t header_line) {
  ColumnMap map;
  for (size_t c = 0; c < table.columns.size(); ++c) {
    const std::string& name = table.columns[c];
    const int column = static_cast<int>(c);
    if (name == "traj") {
      map.traj = column;
    } else if (name == "t") {
      map.t = column;
    } else if (name == "phi") {
      map.phi = column;
    } else if (name == "constraint") {
      map.constraint = column;
    } else if (name.size() >= 2 &&
               (name[0] == 'x' || name[0] == 'u' || name[0] == 'a' ||
                name[0] == 'v') &&
               name[1] >= '0' && name[1] <= '9') {
      const auto index = ParseIndex(name.substr(1));
      if (!index) {
        ThrowInputError(table.path, header_line, column + 1,
                        "column '" + name +
                            "': indices start at 1 and have no leading zeros");
      }
      if (*index > kMaxDim) ThrowTooLarge(table, header_line, column, name);
      VectorColumns& target = name[0] == 'x'   ? map.x
                              : name[0] == 'u' ? map.u
                              : name[0] == 'v' ? map.v
                                               : map.a;
      target[*index] = column;
    } else if (name.size() >= 4 && (name[0] == 'N' || name[0] == 'J') &&
               name[1] >= '0' && name[1] <= '9') {
      const size_t underscore = name.find('_');
      const auto row = underscore == std::string::npos
                           ? std::nullopt
                           : ParseIndex(name.substr(1, underscore - 1));
      const auto col = underscore == std::string::npos
                           ? std::nullopt
                           : ParseIndex(name.substr(underscore + 1));
      if (!row || !col) {
        ThrowInputError(table.path, header_line, column + 1,
                        "column '" + name + "' is not of the form " +
                            name.substr(0, 1) +
                            "{row}_{col} with indices from 1");
      }
      if (*row > kMaxDim || *col > kMaxDim) {
        ThrowTooLarge(table, header_line, column, name);
      }
      (name[0] == 'N' ? map.projection : map.jacobian)[{*row, *col}] = column;
    }
  }
  return map;
}

// Checks that a vector quantity has exactly the columns 1…dim.
void CheckVectorColumns(const CsvTable& table, const VectorColumns& columns,
                        const char* prefix, int dim) {
  for (int i = 1; i <= dim; ++i) {
    if (columns.count(i) == 0) {
      ThrowInputError(table.path, std::string("column '") + prefix +
                                      std::to_string(i) + "' is missing (" +
                                      prefix + "1…" + prefix +
                                      std::to_string(dim) + " are needed)");
    }
  }
  if (!columns.empty() && columns.rbegin()->first > dim) {
    ThrowInputError(table.path, std::string("column '") + prefix +
                                    std::to_string(columns.rbegin()->first) +
                                    "' exceeds the state dimension D = " +
                                    std::to_string(dim) + " of the x columns");
  }
}

// Table columns copied, in the given order, into a data set's matrix.
struct Gather {
  RowMatrix* to;
  std::vector<int> columns;
};

// The columns 1…dim of a vector quantity, in order.
std::vector<int> VectorOrder(const VectorColumns& columns, int dim) {
  std::vector<int> order(dim);
  for (int i = 1; i <= dim; ++i) order[i - 1] = columns.at(i);
  return order;
}

// Fills every destination in one pass over the (row-major) table, its rows
// split among `threads` threads: the copy and the first touch of the new
// pages run in parallel.
void GatherColumns(const CsvTable& table, const std::vector<Gather>& gathers,
                   int threads) {
  const int64_t rows = table.values.rows();
  for (const Gather& g : gathers) {
    g.to->resize(rows, static_cast<int64_t>(g.columns.size()));
  }
  const int64_t min_rows_per_worker = 20000;
  ParallelFor(rows, threads, min_rows_per_worker,
              [&](int64_t begin, int64_t end) {
                for (int64_t n = begin; n < end; ++n) {
                  const double* from = table.values.row(n).data();
                  for (const Gather& g : gathers) {
                    double* to = g.to->row(n).data();
                    const int count = static_cast<int>(g.columns.size());
                    for (int i = 0; i < count; ++i) to[i] = from[g.columns[i]];
                  }
                }
              });
}

// Every entry finite: v·0 is 0 for finite v and NaN otherwise, and Eigen
// sums them vectorised (allFinite() compares entry by entry; 4× slower,
// docs/performance.md).
template <typename Matrix>
bool AllFinite(const Matrix& m) {
  return m.size() == 0 || (m.array() * 0.0).sum() == 0.0;
}

}  // namespace

Dataset DatasetFromCsv(const CsvTable& table,
                       const DatasetRequirements& required) {
  const int64_t header_line = table.header_line;
  const ColumnMap map = MapColumns(table, header_line);
  if (map.x.empty()) {
    ThrowInputError(table.path, "no state columns x1…xD in the header");
  }
  const int dim = map.x.rbegin()->first;
  CheckVectorColumns(table, map.x, "x", dim);
  Dataset data;
  data.path = table.path;
  data.dim = dim;
  data.lines = table.lines;
  // Copied at the end, once every column is known to be there.
  RowMatrix x, u, projection;  // data.x, data.u, data.projection
  std::vector<Gather> gathers = {{&x, VectorOrder(map.x, dim)}};
  if (!map.u.empty()) {
    CheckVectorColumns(table, map.u, "u", dim);
    gathers.push_back({&u, VectorOrder(map.u, dim)});
  } else if (required.u) {
    ThrowInputError(table.path, "no action columns u1…u" + std::to_string(dim) +
                                    " (needed for training)");
  }
  if (!map.a.empty()) {
    CheckVectorColumns(table, map.a, "a", dim);
    gathers.push_back({&data.a, VectorOrder(map.a, dim)});
  } else if (required.a) {
    ThrowInputError(table.path, "no true-policy columns a1…a" +
                                    std::to_string(dim) +
                                    " (needed to evaluate)");
  }
  if (!map.projection.empty()) {
    // All D² columns must be named before D² columns are allocated.
    for (const auto& [index, column] : map.projection) {
      if (index.first > dim || index.second > dim) {
        ThrowInputError(
            table.path, header_line, column + 1,
            "projection column '" + table.columns[static_cast<size_t>(column)] +
                "' exceeds the state dimension D = " + std::to_string(dim) +
                " of the x columns");
      }
    }
    if (map.projection.size() != static_cast<size_t>(dim) * dim) {
      int r = 1, c = 1;
      while (map.projection.count({r, c}) != 0) {
        if (++c > dim) c = 1, ++r;
      }
      ThrowInputError(table.path, "column 'N" + std::to_string(r) + "_" +
                                      std::to_string(c) +
                                      "' is missing (all of N1_1…N" +
                                      std::to_string(dim) + "_" +
                                      std::to_string(dim) + " are needed)");
    }
    std::vector<int> order;
    for (int r = 1; r <= dim; ++r) {
      for (int c = 1; c <= dim; ++c) {
        const auto it = map.projection.find({r, c});
        if (it == map.projection.end()) {
          ThrowInputError(table.path, "column 'N" + std::to_string(r) + "_" +
                                          std::to_string(c) +
                                          "' is missing (all of N1_1…N" +
                                          std::to_string(dim) + "_" +
                                          std::to_string(dim) + " are needed)");
        }
        order.push_back(it->second);
      }
    }
    gathers.push_back({&projection, order});
    if (map.projection.size() != static_cast<size_t>(dim) * dim) {
      ThrowInputError(table.path,
                      "projection columns N{row}_{col} exceed the state "
                      "dimension D = " +
                          std::to_string(dim));
    }
  } else if (required.projection) {
    ThrowInputError(table.path, "no projection columns N1_1…N" +
                                    std::to_string(dim) + "_" +
                                    std::to_string(dim) +
                                    " (needed for 'projection: known')");
  }
  if (!map.v.empty()) {
    CheckVectorColumns(table, map.v, "v", dim);
    gathers.push_back({&data.v, VectorOrder(map.v, dim)});
  }
  if (!map.jacobian.empty()) {
    int rows = 0;
    for (const auto& [index, column] : map.jacobian) {
      if (index.second > dim) {
        ThrowInputError(
            table.path, header_line, column + 1,
            "task Jacobian column '" +
                table.columns[static_cast<size_t>(column)] +
                "' exceeds the state dimension D = " + std::to_string(dim));
      }
      rows = std::max(rows, index.first);
    }
    std::vector<int> order;
    for (int r = 1; r <= rows; ++r) {
      for (int c = 1; c <= dim; ++c) {
        const auto it = map.jacobian.find({r, c});
        if (it == map.jacobian.end()) {
          ThrowInputError(table.path, "column 'J" + std::to_string(r) + "_" +
                                          std::to_string(c) +
                                          "' is missing (all of J1_1…J" +
                                          std::to_string(rows) + "_" +
                                          std::to_string(dim) + " are needed)");
        }
        order.push_back(it->second);
      }
    }
    data.task_rows = rows;
    gathers.push_back({&data.task_jacobian, order});
  }
  if (map.traj >= 0) {
    data.traj.resize(static_cast<size_t>(table.values.rows()));
    for (int64_t n = 0; n < table.values.rows(); ++n) {
      const double id = table.values(n, map.traj);
      if (id != std::floor(id) || std::fabs(id) > 9e15) {
        ThrowInputError(table.path, table.lines[static_cast<size_t>(n)],
                        map.traj + 1,
                        "trajectory id must be an integer (column 'traj')");
      }
      data.traj[static_cast<size_t>(n)] = static_cast<int64_t>(id);
    }
  } else if (required.traj) {
    ThrowInputError(table.path, "no 'traj' column (needed for 'integrate')");
  }
  if (map.constraint >= 0) {
    data.constraint.resize(static_cast<size_t>(table.values.rows()));
    for (int64_t n = 0; n < table.values.rows(); ++n) {
      const double index = table.values(n, map.constraint);
      if (index != std::floor(index) || index < 0 || index > 1e9) {
        ThrowInputError(table.path, table.lines[static_cast<size_t>(n)],
                        map.constraint + 1,
                        "constraint index must be an integer ≥ 0 (column "
                        "'constraint')");
      }
      data.constraint[static_cast<size_t>(n)] = static_cast<int64_t>(index);
    }
  } else if (required.constraint) {
    ThrowInputError(table.path,
                    "no 'constraint' column (needed for 'projection: robot')");
  }
  GatherColumns(table, gathers, required.threads);
  data.x = std::move(x);
  data.u = std::move(u);
  data.projection = std::move(projection);
  if (table.values.rows() > 0 && map.t >= 0) data.t = table.values.col(map.t);
  if (table.values.rows() > 0 && map.phi >= 0) {
    data.phi = table.values.col(map.phi);
  }
  return data;
}

Dataset ReadDataset(const std::string& path,
                    const DatasetRequirements& required) {
  // Columns the data set does not use are skipped, not parsed
  // (docs/interface.md: unknown columns are ignored, whatever they hold).
  const CsvTable table = [&] {
    CsvReader reader(path);
    reader.set_threads(required.threads);
    reader.SkipColumns(
        MapCsvHeader(reader.columns(), ColumnMapping(), path).skip);
    return ReadCsv(&reader);
  }();
  Dataset data = DatasetFromCsv(table, required);
  if (data.size() == 0) {
    ThrowInputError(path, "no samples: the file has a header but no data rows");
  }
  return data;
}

Dataset Dataset::Subset(const std::vector<int64_t>& rows) const {
  Dataset out;
  out.path = path;
  out.dim = dim;
  const int64_t n = static_cast<int64_t>(rows.size());
  auto pick = [&](const auto& from, auto* to) {
    if (from.rows() == 0) return;
    to->resize(n, from.cols());
    for (int64_t i = 0; i < n; ++i) to->row(i) = from.row(rows[i]);
  };
  pick(x, &out.x);
  pick(u, &out.u);
  pick(projection, &out.projection);
  pick(a, &out.a);
  pick(v, &out.v);
  pick(task_jacobian, &out.task_jacobian);
  out.task_rows = task_rows;
  if (has_t()) {
    out.t.resize(n);
    for (int64_t i = 0; i < n; ++i) out.t(i) = t(rows[i]);
  }
  if (has_phi()) {
    out.phi.resize(n);
    for (int64_t i = 0; i < n; ++i) out.phi(i) = phi(rows[i]);
  }
  for (const int64_t r : rows) {
    if (has_traj()) out.traj.push_back(traj[static_cast<size_t>(r)]);
    if (has_constraint()) {
      out.constraint.push_back(constraint[static_cast<size_t>(r)]);
    }
    if (!lines.empty()) out.lines.push_back(lines[static_cast<size_t>(r)]);
  }
  return out;
}

void Dataset::Validate() const {
  const int64_t n = size();
  auto check = [&](bool ok, const std::string& what) {
    if (!ok) ThrowInputError(path, "inconsistent data set: " + what);
  };
  check(dim > 0 && x.cols() == dim, "x must have D > 0 columns");
  check(!has_u() || (u.rows() == n && u.cols() == dim), "u must be N×D");
  check(!has_a() || (a.rows() == n && a.cols() == dim), "a must be N×D");
  check(!has_projection() ||
            (projection.rows() == n && projection.cols() == int64_t{dim} * dim),
        "N must be N×D²");
  check(!has_traj() || static_cast<int64_t>(traj.size()) == n,
        "traj must have N entries");
  check(!has_t() || t.size() == n, "t must have N entries");
  check(!has_phi() || phi.size() == n, "phi must have N entries");
  check(!has_constraint() || static_cast<int64_t>(constraint.size()) == n,
        "constraint must have N entries");
  check(!has_v() || (v.rows() == n && v.cols() == dim), "v must be N×D");
  check(!has_task_jacobian() ||
            (task_jacobian.rows() == n &&
             task_jacobian.cols() == int64_t{task_rows} * dim),
        "J must be N×(m·D)");
  check(AllFinite(x) && AllFinite(u) && AllFinite(projection) && AllFinite(a) &&
            AllFinite(t) && AllFinite(phi) && AllFinite(v) &&
            AllFinite(task_jacobian),
        "values must be finite");
}

std::vector<std::string> DatasetColumns(const Dataset& data) {
  std::vector<std::string> columns;
  if (data.has_traj()) columns.push_back("traj");
  if (data.has_t()) columns.push_back("t");
  auto add = [&](const char* prefix) {
    for (int i = 1; i <= data.dim; ++i) {
      columns.push_back(prefix + std::to_string(i));
    }
  };
  add("x");
  if (data.has_u()) add("u");
  if (data.has_projection()) {
    for (int r = 1; r <= data.dim; ++r) {
      for (int c = 1; c <= data.dim; ++c) {
        columns.push_back("N" + std::to_string(r) + "_" + std::to_string(c));
      }
    }
  }
  if (data.has_a()) add("a");
  if (data.has_phi()) columns.push_back("phi");
  if (data.has_constraint()) columns.push_back("constraint");
  if (data.has_v()) add("v");
  for (int r = 1; r <= data.task_rows && data.has_task_jacobian(); ++r) {
    for (int c = 1; c <= data.dim; ++c) {
      columns.push_back("J" + std::to_string(r) + "_" + std::to_string(c));
    }
  }
  return columns;
}

RowMatrix DatasetValues(const Dataset& data) {
  const int64_t n = data.size();
  const int64_t width = static_cast<int64_t>(DatasetColumns(data).size());
  RowMatrix values(n, width);
  if (n == 0) return values;  // Eigen blocks of 0-row matrices are UB
  int64_t c = 0;
  if (data.has_traj()) {
    for (int64_t i = 0; i < n; ++i) {
      values(i, c) = static_cast<double>(data.traj[static_cast<size_t>(i)]);
    }
    ++c;
  }
  if (data.has_t()) values.col(c++) = data.t;
  auto put = [&](const ConstRowMatrixRef& m) {
    values.middleCols(c, m.cols()) = m;
    c += m.cols();
  };
  put(data.x);
  if (data.has_u()) put(data.u);
  if (data.has_projection()) put(data.projection);
  if (data.has_a()) put(data.a);
  if (data.has_phi()) values.col(c++) = data.phi;
  if (data.has_constraint()) {
    for (int64_t i = 0; i < n; ++i) {
      values(i, c) =
          static_cast<double>(data.constraint[static_cast<size_t>(i)]);
    }
    ++c;
  }
  if (data.has_v()) put(data.v);
  if (data.has_task_jacobian()) put(data.task_jacobian);
  return values;
}

void WriteDataset(const std::string& path, const Dataset& data) {
  WriteCsv(path, DatasetColumns(data), DatasetValues(data));
}

void WriteDataset(AtomicFile* file, const Dataset& data) {
  WriteCsv(file, DatasetColumns(data), DatasetValues(data));
}

}  // namespace nullspace
