// Which columns of a recording hold the data set's quantities: the problem
// file's `columns:` key (docs/recordings.md). A CSV exported by a robot's
// logger names its columns `q1…q7, dq1…dq7, time`; the mapping says
// `x: q, u: dq, t: time` (a prefix), or lists the names, `x: [q1, …, q7]`,
// or `u: derivative` (velocities estimated from x and t,
// datasets/io/velocity_estimate.h). For HDF5 files the names are datasets
// (datasets/io/hdf5_reader.h). Every quantity left out keeps the interface's
// default names (x1…xD, u1…uD, N1_1…, a1…, t, traj, phi), so old files work.
//
// For CSV the mapping is applied by renaming the header (`MapCsvHeader`):
// the renamed header has the default names, so `DatasetFromCsv` reads it as
// it reads any file, and every column that no quantity uses is skipped by
// the reader without being parsed.
#ifndef NULLSPACE_DATASETS_IO_COLUMN_MAPPING_H_
#define NULLSPACE_DATASETS_IO_COLUMN_MAPPING_H_

#include <cstdint>
#include <optional>
#include <string>
#include <vector>

namespace nullspace {

// Where a key of the mapping was written, for error messages
// ("problem.yaml:4:6: 'columns.x' …").
struct MappingOrigin {
  std::string path;
  int64_t line = 0;
  int64_t column = 0;
  std::string key;  // "columns.x"
};

// One vector quantity (x, u, a, N): default names, a list of names, a prefix
// (names prefix1…prefixD, or prefix1_1…prefixD_D for N) or, for u only,
// `derivative`.
struct VectorColumns {
  enum class Kind { kDefault, kNames, kPrefix, kDerivative };
  Kind kind = Kind::kDefault;
  std::vector<std::string> names;  // kNames: in order (N: row-major D²)
  std::string prefix;              // kPrefix
  MappingOrigin origin;
};

// One scalar quantity (t, traj, phi); an empty name keeps the default.
struct ScalarColumn {
  std::string name;
  MappingOrigin origin;
};

struct ColumnMapping {
  VectorColumns x, u, a, projection;
  ScalarColumn t, traj, phi;
  // u: derivative only: the moving-average window (samples, odd, >= 1) the
  // velocity estimates are averaged over, within each trajectory.
  int smooth = 1;
  MappingOrigin smooth_origin;
  // Sample spacing where the data have no times: t = index × dt within each
  // trajectory (for HDF5 the default is 1).
  std::optional<double> dt;
  MappingOrigin dt_origin;
  // HDF5 only: the group whose subgroups are the demonstrations.
  std::string demos = "data";

  bool derivative() const { return u.kind == VectorColumns::Kind::kDerivative; }
  // True when every quantity keeps its default names and nothing else is set.
  bool is_default() const;
};

// A header renamed to the interface's names and which columns to parse.
struct MappedHeader {
  std::vector<std::string> columns;  // renamed; "" for columns not used
  std::vector<bool> skip;            // true: not parsed
};

// Renames the header `columns` of `data_path` by `mapping`. A mapped name
// that the header lacks, a list whose length differs from x's, or a name
// used twice is an InputError naming the problem file and key. Columns that
// no quantity uses (unknown names, and default names replaced by the
// mapping) are renamed "" and skipped.
MappedHeader MapCsvHeader(const std::vector<std::string>& columns,
                          const ColumnMapping& mapping,
                          const std::string& data_path);

}  // namespace nullspace

#endif  // NULLSPACE_DATASETS_IO_COLUMN_MAPPING_H_
