// A data set of constrained demonstrations, as the columns of a CSV file
// (docs/interface.md): states x, observed null-space actions u, optionally
// the projection N of every sample, trajectory ids, times and ground truth.
//
// x, u and projection are DataMatrix (datasets/data_matrix.h): they own
// their values or view memory another object keeps alive (nullspace.fit's
// numpy arrays); they read as Eigen matrices and own their values once
// written.
//
// Invariants (checked by `DatasetFromCsv` and `Dataset::Validate`): every
// present matrix has one row per sample; `x`, `u`, `a` and `v` have D
// columns;
// `projection` has D·D columns, row-major, so sample n's N is
// `Projection(n)`; all values are finite.
#ifndef NULLSPACE_DATASETS_DATASET_H_
#define NULLSPACE_DATASETS_DATASET_H_

#include <Eigen/Core>
#include <cstdint>
#include <string>
#include <vector>

#include <nullspace/base/matrix.h>
#include <nullspace/datasets/data_matrix.h>
#include <nullspace/datasets/io/csv.h>

namespace nullspace {

struct Dataset {
  std::string path;           // where it came from, for error messages
  int dim = 0;                // D
  DataMatrix x;               // N×D states
  DataMatrix u;               // N×D observed actions (empty when absent)
  DataMatrix projection;      // N×(D·D) projections (empty when absent)
  std::vector<int64_t> traj;  // trajectory id per sample (empty when absent)
  VectorXd t;                 // time per sample (empty when absent)
  RowMatrix a;                // N×D true policy (empty when absent)
  VectorXd phi;               // true potential (empty when absent)
  // Index into the problem's `constraints:` list of the task constraint
  // active at each sample (column `constraint`; empty when absent).
  std::vector<int64_t> constraint;
  RowMatrix v;  // N×D true null-space component of a raw
                // command (columns v1…vD; empty when absent)
  // N×(m·D) task Jacobians J(x_n), row-major m×D (columns J{row}_{col});
  // the rows a `constraint: {form: task}` selection chooses from.
  RowMatrix task_jacobian;
  int task_rows = 0;           // m (0 when absent)
  std::vector<int64_t> lines;  // file line of each sample (may be empty)

  int64_t size() const { return x.rows(); }
  bool has_u() const { return u.rows() > 0; }
  bool has_projection() const { return projection.rows() > 0; }
  bool has_traj() const { return !traj.empty(); }
  bool has_t() const { return t.size() > 0; }
  bool has_a() const { return a.rows() > 0; }
  bool has_phi() const { return phi.size() > 0; }
  bool has_constraint() const { return !constraint.empty(); }
  bool has_v() const { return v.rows() > 0; }
  bool has_task_jacobian() const { return task_jacobian.rows() > 0; }

  // Sample n's D×D projection, N(r, c) = column "N{r+1}_{c+1}".
  Eigen::Map<const RowMatrix> Projection(int64_t n) const {
    return Eigen::Map<const RowMatrix>(projection.row(n).data(), dim, dim);
  }
  Eigen::Map<RowMatrix> Projection(int64_t n) {
    return Eigen::Map<RowMatrix>(projection.row(n).data(), dim, dim);
  }
  // Sample n's m×D task Jacobian.
  Eigen::Map<const RowMatrix> TaskJacobian(int64_t n) const {
    return Eigen::Map<const RowMatrix>(task_jacobian.row(n).data(), task_rows,
                                       dim);
  }

  // The file line of sample n (n + 2 when unknown: header on line 1).
  int64_t LineOf(int64_t n) const {
    return lines.empty() ? n + 2 : lines[static_cast<size_t>(n)];
  }

  // Dataset of the rows `rows` (same columns).
  Dataset Subset(const std::vector<int64_t>& rows) const;

  // Checks the invariants above; throws InputError naming `path`.
  void Validate() const;
};

// Which columns a caller needs; missing required ones are errors.
struct DatasetRequirements {
  bool u = false;
  bool projection = false;
  bool traj = false;
  bool a = false;
  bool constraint = false;  // projection: robot
  // Not a column: the threads that parse and gather them (solver.threads,
  // base/parallel_for.h; 0: every core).
  int threads = 0;
};

// Builds a Dataset from a CSV table: finds x1…xD (D the largest index, all
// present), u, N, a (dimension D), traj and constraint (integers), t, phi.
// Throws InputError naming the file, and the line for bad values.
Dataset DatasetFromCsv(const CsvTable& table,
                       const DatasetRequirements& required = {});

// ReadCsv + DatasetFromCsv; at least one sample is required.
Dataset ReadDataset(const std::string& path,
                    const DatasetRequirements& required = {});

// The column names and values that `WriteDataset` writes: traj, t, x, u, N,
// a, phi, constraint (those present).
std::vector<std::string> DatasetColumns(const Dataset& data);
RowMatrix DatasetValues(const Dataset& data);

// Writes a data set in the interface's CSV format, atomically.
void WriteDataset(const std::string& path, const Dataset& data);
// The same into `file` (of an OutputSet), which the caller commits.
void WriteDataset(AtomicFile* file, const Dataset& data);

}  // namespace nullspace

#endif  // NULLSPACE_DATASETS_DATASET_H_
