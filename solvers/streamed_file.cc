#include "solvers/streamed_file.h"

#include <glog/logging.h>

#include <algorithm>
#include <chrono>
#include <cmath>

#include "base/communicator.h"
#include "base/compensated_sum.h"
#include "base/parallel_for.h"
#include "base/progress.h"
#include "base/stopwatch.h"
#include "datasets/priority_sample.h"
#include "datasets/training_checks.h"
#include "datasets/trajectory_owners.h"
#include "datasets/trajectory_sample.h"
#include "solvers/chunk_dataset.h"
#include <nullspace/base/error.h>
#include <nullspace/datasets/io/csv.h>
#include <nullspace/datasets/io/recording.h>
#include <nullspace/solvers/solve.h>

namespace nullspace {

using internal::ActionNorms;
using internal::CheckDataScale;
using internal::CheckTrainingData;
using internal::ChunkDataset;
using internal::Communicator;
using internal::CompensatedSum;
using internal::OverlapLaunch;
using internal::PrioritySample;
using internal::Progress;
using internal::RoundPacked;
using internal::SecondsSince;
using internal::TrainingChecks;
using internal::TrajectoryOwners;
using internal::TrajectorySample;
using internal::World;

namespace {

// One chunk of rows of one shard as a validated Dataset; null at the end of
// the data.
std::unique_ptr<Dataset> ReadChunk(ShardReader* reader, int64_t rows,
                                   const DatasetRequirements* required,
                                   const RobotProjector* robot, int threads) {
  CsvTable table;
  if (reader->Read(rows, &table.values, &table.lines) == 0) return nullptr;
  table.path = reader->path();
  table.columns = reader->columns();  // renamed by the column mapping
  table.header_line = reader->header_line();
  return std::make_unique<Dataset>(
      ChunkDataset(table, *required, robot, threads));
}

// The header names, one a line, and back.
std::string JoinLines(const std::vector<std::string>& names) {
  std::string joined;
  for (const std::string& name : names) joined += name + '\n';
  return joined;
}
std::vector<std::string> SplitLines(const std::string& joined) {
  std::vector<std::string> names;
  for (size_t at = 0, end; (end = joined.find('\n', at)) != std::string::npos;
       at = end + 1)
    names.push_back(joined.substr(at, end - at));
  return names;
}

template <typename Matrix>
void BroadcastAny(Matrix* m) {
  Communicator& world = World();
  if (world.size() == 1) return;
  std::vector<double> values = {static_cast<double>(m->rows()),
                                static_cast<double>(m->cols())};
  values.insert(values.end(), m->data(), m->data() + m->size());
  world.Broadcast(&values);
  *m = Eigen::Map<const Matrix>(values.data() + 2,
                                static_cast<Eigen::Index>(values[0]),
                                static_cast<Eigen::Index>(values[1]));
}

}  // namespace

void BroadcastMatrix(RowMatrix* m) { BroadcastAny(m); }
void BroadcastMatrix(MatrixXd* m) { BroadcastAny(m); }

StreamedFile ReadReservoir(const ProblemSpec& spec,
                           const StreamingOptions& options) {
  const auto start = std::chrono::steady_clock::now();
  CHECK_GT(options.chunk_rows, 0);
  CHECK_GT(options.reservoir, 0);
  Communicator& world = World();
  const bool root = world.rank() == 0;
  const int threads = spec.solver.threads;
  StreamedFile file;
  file.chunk_rows = options.chunk_rows;
  file.required.threads = threads;
  file.required.u = true;
  file.required.projection = spec.projection == ProjectionMode::kKnown;
  file.required.constraint = spec.projection == ProjectionMode::kRobot;
  file.files = DataFiles(spec);
  file.mine = ShardsOfProcess(file.files, world.rank(), world.size());
  const std::vector<std::string> my_files(
      file.files.begin() + file.mine.first,
      file.files.begin() + file.mine.second);
  // `integrate` samples whole trajectories (its rows are differences along
  // them).
  const bool by_trajectory = spec.method == Method::kIntegrate;
  file.required.traj = by_trajectory;

  // Every process reads rows in the first shard's (mapped) column order.
  int64_t header_line = 1;
  world.Agree([&] {
    if (file.required.constraint) {
      file.robot = std::make_unique<RobotProjector>(
          spec.robot, spec.constraints, spec.path, spec.robot_weight);
    }
    if (!root) return;
    CsvReader first(file.files.front());
    MapCsvReader(&first, spec.columns, &file.columns);
    header_line = first.header_line();
    if (by_trajectory && std::find(file.columns.begin(), file.columns.end(),
                                   "traj") == file.columns.end()) {
      ThrowInputError(spec.data, "method 'integrate' needs a traj column");
    }
  });
  if (world.size() > 1) {
    std::string names = JoinLines(file.columns);
    world.Broadcast(&names);
    file.columns = SplitLines(names);
  }

  // Pass 1 on this process' shards: validation, statistics, the sample and
  // which trajectories are here.
  const int columns = static_cast<int>(file.columns.size());
  PrioritySample rows_sample(options.reservoir, columns, spec.seed);
  TrajectorySample trajectory_sample(options.reservoir, columns, spec.seed);
  TrajectoryOwners owners;
  double largest_x = 0.0, largest_u_entry = 0.0;  // for CheckDataScale
  CompensatedSum sums(2);  // Σ trace N, Σ‖u‖², exactly for any split
  world.Agree([&] {
    if (my_files.empty()) return;
    ShardReader reader(my_files, spec.columns, file.columns,
                       file.files.front());
    reader.set_threads(threads);
    CsvTable table;
    table.columns = file.columns;
    Progress progress("solve: pass 1 (read)", 0, "rows");
    while (reader.Read(options.chunk_rows, &table.values, &table.lines) > 0) {
      table.path = reader.path();
      table.header_line = reader.header_line();
      progress.Advance(table.values.rows());
      const Dataset chunk =
          ChunkDataset(table, file.required, file.robot.get(), threads);
      file.dim = chunk.dim;
      double part[2] = {0.0, 0.0};
      if (chunk.has_projection()) {
        for (int64_t n = 0; n < chunk.size(); ++n)
          part[0] += chunk.Projection(n).trace();
      }
      largest_x = std::max(largest_x, chunk.x.cwiseAbs().maxCoeff());
      if (chunk.has_u()) {
        largest_u_entry =
            std::max(largest_u_entry, chunk.u.cwiseAbs().maxCoeff());
        // As the in-memory rules measure it (datasets/training_checks.h).
        file.largest_u =
            std::max(file.largest_u, ActionNorms(chunk.u).maxCoeff());
        part[1] = chunk.u.squaredNorm();
      }
      sums.Add(0, part, 2);
      const int shard = file.mine.first + reader.shard();
      for (int64_t r = 0; r < table.values.rows(); ++r) {
        const double* row = table.values.row(r).data();
        if (by_trajectory) {
          trajectory_sample.Offer(row, chunk.traj[r], shard, table.lines[r]);
        } else {
          rows_sample.Offer(row, shard, table.lines[r]);
        }
        if (chunk.has_traj())
          owners.Record(chunk.traj[r], shard, table.lines[r]);
      }
      file.total += chunk.size();
    }
  });

  // The statistics of all shards on every process, the samples on rank 0.
  {
    std::vector<double> packed = sums.Packed();
    world.CompensatedSumToRoot(packed.data(), 2);
    std::vector<double> rounded = RoundPacked(packed, 2);
    world.Broadcast(&rounded);
    file.traces = rounded[0];
    file.squared_u = rounded[1];
  }
  std::vector<std::string> owner_lists;
  if (world.size() > 1) {
    std::vector<double> total = {static_cast<double>(file.total)};
    world.AllSum(&total);
    std::vector<double> maxima = {file.largest_u, largest_x, largest_u_entry,
                                  static_cast<double>(file.dim)};
    world.AllMax(&maxima);
    file.total = std::llround(total[0]);
    file.largest_u = maxima[0];
    largest_x = maxima[1];
    largest_u_entry = maxima[2];
    file.dim = static_cast<int>(maxima[3]);
    const std::vector<std::string> samples =
        world.GatherToRoot(by_trajectory ? trajectory_sample.Serialize()
                                         : rows_sample.Serialize());
    owner_lists = world.GatherToRoot(owners.Serialize());
    for (size_t r = 1; r < samples.size(); ++r) {
      if (by_trajectory) {
        trajectory_sample.Merge(samples[r]);
      } else {
        rows_sample.Merge(samples[r]);
      }
    }
  }
  world.Agree([&] {
    if (!root) return;
    // One process' reader checked its own shards; here across processes.
    for (size_t r = 1; r < owner_lists.size(); ++r)
      owners.Merge(owner_lists[r]);
    if (owner_lists.size() > 1) owners.Check(file.files);
    if (file.total == 0) ThrowInputError(spec.data, "no samples");
    // The rules of the in-memory path (datasets/training_checks.h): the
    // magnitudes over all the data, the rest on the sample.
    CheckDataScale(spec.data, largest_u_entry, largest_x);
    // The sample in data order (keeps trajectories together).
    CsvTable kept;
    kept.path = spec.data;
    kept.columns = file.columns;
    kept.header_line = header_line;
    if (by_trajectory) {
      trajectory_sample.InDataOrder(&kept.values, &kept.lines);
    } else {
      rows_sample.InDataOrder(&kept.values, &kept.lines);
    }
    file.sample = ChunkDataset(kept, file.required, file.robot.get(), threads);
    if (!file.sample.has_u()) {
      ThrowInputError(spec.data,
                      "no action columns u1…uD (needed for training)");
    }
  });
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
  TrainingChecks checks;
  checks.known_projection = known;
  CheckTrainingData(file->sample, checks);
  return known;
}

void UseProjection(bool* known, StreamedFile* file) {
  if (World().size() > 1) {
    std::vector<double> shared = {*known ? 1.0 : 0.0};
    World().Broadcast(&shared);
    *known = shared[0] != 0.0;
  }
  if (*known && !file->robot) file->required.projection = true;
}

std::string DescribeProcesses(const StreamedFile& file) {
  const Communicator& world = World();
  if (world.size() == 1) return "";
  return "processes: " + std::to_string(world.size()) + " (mpirun), " +
         std::to_string(file.files.size()) + " shards, rank 0 reads " +
         std::to_string(file.mine.second - file.mine.first) + "\n";
}

std::string StreamedReason() {
  const int processes = World().size();
  return processes > 1
             ? "mpirun: spread over " + std::to_string(processes) + " processes"
             : "auto: large file, no robust loss";
}

void RecordStreamedTraining(const StreamedFile& file,
                            nlohmann::json* training) {
  (*training)["solver"] = "normal_equations";
  (*training)["path"] = "streaming_normal_equations";
  (*training)["path_reason"] = StreamedReason();
  (*training)["chunk_rows"] = file.chunk_rows;
  (*training)["reservoir"] = file.sample.size();
  (*training)["samples"] = file.total;
  (*training)["converged"] = true;
  if (World().size() > 1) (*training)["processes"] = World().size();
}

ChunkStream::ChunkStream(const ProblemSpec& spec, const StreamedFile& file)
    : file_(file), threads_(spec.solver.threads) {
  if (file.mine.first == file.mine.second) return;  // no shards here
  reader_ = std::make_unique<ShardReader>(
      std::vector<std::string>(file.files.begin() + file.mine.first,
                               file.files.begin() + file.mine.second),
      spec.columns, file.columns, file.files.front());
  reader_->set_threads(threads_);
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
                     file_.chunk_rows, &file_.required, file_.robot.get(),
                     threads_);
}

std::unique_ptr<Dataset> ChunkStream::Next() {
  if (!next_.valid()) return nullptr;
  std::unique_ptr<Dataset> chunk = next_.get();
  if (chunk != nullptr) Prefetch();
  return chunk;
}

}  // namespace nullspace
