#include "solvers/streamed_file.h"

#include <glog/logging.h>

#include <algorithm>
#include <chrono>
#include <numeric>

#include "base/parallel_for.h"
#include "base/progress.h"
#include "base/stopwatch.h"
#include "datasets/training_checks.h"
#include "solvers/chunk_dataset.h"
#include <nullspace/base/error.h>
#include <nullspace/base/random.h>
#include <nullspace/datasets/io/recording.h>
#include <nullspace/solvers/solve.h>

namespace nullspace {
namespace {

// One chunk of rows as a validated Dataset; null at the end of the file.
std::unique_ptr<Dataset> ReadChunk(CsvReader* reader,
                                   const std::vector<std::string>* columns,
                                   int64_t rows,
                                   const DatasetRequirements* required,
                                   const RobotProjector* robot, int threads) {
  CsvTable table;
  table.path = reader->path();
  table.columns = *columns;  // renamed by the column mapping
  table.header_line = reader->header_line();
  if (reader->Read(rows, &table.values, &table.lines) == 0) return nullptr;
  return std::make_unique<Dataset>(
      ChunkDataset(table, *required, robot, threads));
}

// A fixed-seed uniform sample (Algorithm R) of at most `capacity` units of
// rows, a unit being one row or, for `integrate`, one whole trajectory (its
// capacity then set from the first trajectory's length: `rows` / length).
class Reservoir {
 public:
  Reservoir(int64_t rows, bool trajectories, unsigned seed, int columns)
      : rows_(rows),
        trajectories_(trajectories),
        rng_(seed),
        columns_(columns),
        row_values_(0, columns) {}

  // Row `values` (file line `line`) of trajectory `traj` (ignored for rows).
  void Add(const double* values, int64_t line, double traj) {
    if (!trajectories_) {
      AddRow(values, line);
      return;
    }
    if (!pending_.lines.empty() && traj != pending_traj_) Close();
    pending_traj_ = traj;
    pending_.lines.push_back(line);
    pending_values_.insert(pending_values_.end(), values, values + columns_);
  }

  // The kept rows in file order.
  void Finish(RowMatrix* values, std::vector<int64_t>* lines) {
    if (!trajectories_) {
      FinishRows(values, lines);
      return;
    }
    if (!pending_.lines.empty()) Close();
    std::sort(kept_.begin(), kept_.end(), [](const Unit& a, const Unit& b) {
      return a.lines[0] < b.lines[0];
    });
    int64_t count = 0;
    for (const Unit& u : kept_) count += u.values.rows();
    values->resize(count, columns_);
    lines->clear();
    int64_t at = 0;
    for (const Unit& u : kept_) {
      values->middleRows(at, u.values.rows()) = u.values;
      at += u.values.rows();
      lines->insert(lines->end(), u.lines.begin(), u.lines.end());
    }
  }

 private:
  struct Unit {
    RowMatrix values;
    std::vector<int64_t> lines;
  };

  // Rows: kept in one matrix (no allocation per row).
  void AddRow(const double* values, int64_t line) {
    const auto row = Eigen::Map<const Eigen::RowVectorXd>(values, columns_);
    if (offered_ < rows_) {
      if (offered_ >= row_values_.rows()) {
        row_values_.conservativeResize(
            std::min<int64_t>(rows_,
                              std::max<int64_t>(2 * row_values_.rows(), 1024)),
            columns_);
      }
      row_values_.row(offered_) = row;
      row_lines_.push_back(line);
    } else {
      const int64_t j = rng_.UniformInt(offered_ + 1);
      if (j < rows_) {
        row_values_.row(j) = row;
        row_lines_[j] = line;
      }
    }
    ++offered_;
  }

  void FinishRows(RowMatrix* values, std::vector<int64_t>* lines) {
    const int64_t m = std::min<int64_t>(offered_, rows_);
    std::vector<int64_t> order(m);
    std::iota(order.begin(), order.end(), 0);
    std::sort(order.begin(), order.end(), [&](int64_t a, int64_t b) {
      return row_lines_[a] < row_lines_[b];
    });
    values->resize(m, columns_);
    lines->resize(m);
    for (int64_t i = 0; i < m; ++i) {
      values->row(i) = row_values_.row(order[i]);
      (*lines)[i] = row_lines_[order[i]];
    }
    row_values_.resize(0, 0);
  }

  void Close() {
    pending_.values = Eigen::Map<const RowMatrix>(
        pending_values_.data(),
        static_cast<Eigen::Index>(pending_.lines.size()), columns_);
    pending_values_.clear();
    Offer(std::move(pending_));
    pending_ = Unit();
  }

  void Offer(Unit unit) {
    if (capacity_ == 0) {
      capacity_ = std::max<int64_t>(1, rows_ / unit.values.rows());
    }
    if (offered_ < capacity_) {
      kept_.push_back(std::move(unit));
    } else {
      const int64_t j = rng_.UniformInt(offered_ + 1);
      if (j < capacity_) kept_[j] = std::move(unit);
    }
    ++offered_;
  }

  int64_t rows_;
  bool trajectories_;
  Random rng_;
  int columns_;
  int64_t capacity_ = 0, offered_ = 0;
  std::vector<Unit> kept_;
  RowMatrix row_values_;
  std::vector<int64_t> row_lines_;
  Unit pending_;
  std::vector<double> pending_values_;
  double pending_traj_ = 0.0;
};

}  // namespace

StreamedFile ReadReservoir(const ProblemSpec& spec,
                           const StreamingOptions& options) {
  const auto start = std::chrono::steady_clock::now();
  CHECK_GT(options.chunk_rows, 0);
  CHECK_GT(options.reservoir, 0);
  StreamedFile file;
  file.chunk_rows = options.chunk_rows;
  file.required.u = true;
  file.required.projection = spec.projection == ProjectionMode::kKnown;
  file.required.constraint = spec.projection == ProjectionMode::kRobot;
  if (file.required.constraint) {
    file.robot = std::make_unique<RobotProjector>(spec.robot, spec.constraints,
                                                  spec.path, spec.robot_weight);
  }
  const int threads = spec.solver.threads;
  file.required.threads = threads;

  CsvReader reader(spec.data);
  reader.set_threads(threads);
  MapCsvReader(&reader, spec.columns, &file.columns);
  const int columns = static_cast<int>(reader.columns().size());
  // `integrate` keeps whole trajectories (its rows are differences along
  // them).
  const bool by_trajectory = spec.method == Method::kIntegrate;
  file.required.traj = by_trajectory;
  int traj_column = -1;
  for (size_t c = 0; c < file.columns.size(); ++c) {
    if (file.columns[c] == "traj") traj_column = static_cast<int>(c);
  }
  if (by_trajectory && traj_column < 0) {
    ThrowInputError(spec.data, "method 'integrate' needs a traj column");
  }
  Reservoir reservoir(options.reservoir, by_trajectory, spec.seed, columns);
  double largest_x = 0.0, largest_u_entry = 0.0;  // for CheckDataScale
  {
    CsvTable table;
    table.path = reader.path();
    table.columns = file.columns;
    table.header_line = reader.header_line();
    Progress progress("solve: pass 1 (read)", 0, "rows");
    while (reader.Read(options.chunk_rows, &table.values, &table.lines) > 0) {
      progress.Advance(table.values.rows());
      const Dataset chunk =
          ChunkDataset(table, file.required, file.robot.get(), threads);
      file.dim = chunk.dim;
      if (chunk.has_projection()) {
        for (int64_t n = 0; n < chunk.size(); ++n)
          file.traces += chunk.Projection(n).trace();
      }
      largest_x = std::max(largest_x, chunk.x.cwiseAbs().maxCoeff());
      if (chunk.has_u()) {
        largest_u_entry =
            std::max(largest_u_entry, chunk.u.cwiseAbs().maxCoeff());
        // As the in-memory rules measure it (datasets/training_checks.h).
        file.largest_u =
            std::max(file.largest_u, ActionNorms(chunk.u).maxCoeff());
        file.squared_u += chunk.u.squaredNorm();
      }
      for (int64_t r = 0; r < table.values.rows(); ++r, ++file.total) {
        reservoir.Add(table.values.row(r).data(), table.lines[r],
                      traj_column >= 0 ? table.values(r, traj_column) : 0.0);
      }
    }
  }
  if (file.total == 0) ThrowInputError(spec.data, "no samples");
  // The rules of the in-memory path (datasets/training_checks.h): the
  // magnitudes over the whole file, the rest on the reservoir.
  CheckDataScale(spec.data, largest_u_entry, largest_x);

  // The reservoir in file order (keeps trajectories together).
  CsvTable kept;
  kept.path = spec.data;
  kept.columns = file.columns;
  kept.header_line = reader.header_line();
  reservoir.Finish(&kept.values, &kept.lines);
  file.sample = ChunkDataset(kept, file.required, file.robot.get(), threads);
  if (!file.sample.has_u()) {
    ThrowInputError(spec.data, "no action columns u1…uD (needed for training)");
  }
  file.seconds = SecondsSince(start);
  return file;
}

bool ResolveStreamedProjection(const ProblemSpec& spec,
                               const std::string& zero_actions,
                               StreamedFile* file) {
  const ProjectionMode projection = ResolveProjection(spec, file->sample);
  const bool known = projection == ProjectionMode::kKnown ||
                     projection == ProjectionMode::kRobot;
  if (known && !file->sample.has_projection()) {
    ThrowInputError(spec.data, "'projection: known' needs the N columns");
  }
  if (!(file->largest_u > 0.0)) ThrowInputError(spec.data, zero_actions);
  if (known && !file->robot) file->required.projection = true;
  TrainingChecks checks;
  checks.known_projection = known;
  CheckTrainingData(file->sample, checks);
  return known;
}

void RecordStreamedTraining(const StreamedFile& file,
                            nlohmann::json* training) {
  (*training)["solver"] = "normal_equations";
  (*training)["path"] = "streaming_normal_equations";
  (*training)["path_reason"] = "auto: large file, no robust loss";
  (*training)["chunk_rows"] = file.chunk_rows;
  (*training)["reservoir"] = file.sample.size();
  (*training)["samples"] = file.total;
  (*training)["converged"] = true;
}

ChunkStream::ChunkStream(const ProblemSpec& spec, const StreamedFile& file)
    : file_(file),
      reader_(std::make_unique<CsvReader>(spec.data)),
      threads_(spec.solver.threads) {
  reader_->set_threads(threads_);
  MapCsvReader(reader_.get(), spec.columns, &columns_);
  Prefetch();
}

ChunkStream::~ChunkStream() {
  // A read still running; a deferred one is not started.
  if (next_.valid() &&
      next_.wait_for(std::chrono::seconds(0)) != std::future_status::deferred) {
    next_.wait();
  }
}

void ChunkStream::Prefetch() {
  next_ = std::async(OverlapLaunch(threads_), ReadChunk, reader_.get(),
                     &columns_, file_.chunk_rows, &file_.required,
                     file_.robot.get(), threads_);
}

std::unique_ptr<Dataset> ChunkStream::Next() {
  if (!next_.valid()) return nullptr;
  std::unique_ptr<Dataset> chunk = next_.get();
  if (chunk != nullptr) Prefetch();
  return chunk;
}

}  // namespace nullspace
