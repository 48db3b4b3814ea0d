#include "solvers/streaming_solve.h"

#include <glog/logging.h>
#include <sys/stat.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <future>
#include <memory>
#include <numeric>

#include "base/communicator.h"
#include "base/compensated_sum.h"
#include "base/parallel_for.h"
#include "base/progress.h"
#include "base/stopwatch.h"
#include "datasets/priority_sample.h"
#include "datasets/training_checks.h"
#include "problems/rows/potential_rows.h"
#include "problems/rows/projection_factors.h"
#include "problems/rows/truncated_rbf_rows.h"
#include "problems/rows/whitened_rows.h"
#include "solvers/chunk_dataset.h"
#include "solvers/linalg/linear_least_squares.h"
#include "solvers/linalg/sparse_normal_equations.h"
#include "solvers/methods/rbf_hyperparameters.h"
#include "solvers/selection/hyperparameter_search.h"
#include "solvers/selection/rbf_centres.h"
#include "solvers/selection/rkhs_penalty.h"
#include "solvers/selection/solver_path.h"
#include <nullspace/base/error.h>
#include <nullspace/datasets/dataset.h>
#include <nullspace/datasets/io/csv.h>
#include <nullspace/datasets/io/hdf5_reader.h>
#include <nullspace/datasets/io/recording.h>
#include <nullspace/datasets/io/shards.h>
#include <nullspace/datasets/robot/robot_projector.h>
#include <nullspace/models/rbf_potential.h>

namespace nullspace {
namespace {

// One chunk of rows as a validated Dataset; null at the end of the data.
// Chunks come from one shard at a time (datasets/io/shards.h), so errors name
// that shard.
std::unique_ptr<Dataset> ReadChunk(ShardReader* reader, int64_t rows,
                                   const DatasetRequirements& required,
                                   const RobotProjector* robot, int threads) {
  CsvTable table;
  if (reader->Read(rows, &table.values, &table.lines) == 0) return nullptr;
  table.path = reader->path();
  table.columns = reader->columns();  // renamed by the column mapping
  table.header_line = reader->header_line();
  return std::make_unique<Dataset>(
      ChunkDataset(table, required, robot, threads));
}

// The samples of a chunk that take part: all (known, empty) or those with
// ‖u‖ above the threshold.
std::vector<int64_t> ActiveSamples(const Dataset& chunk, bool known,
                                   double threshold, int64_t* left_out) {
  std::vector<int64_t> kept;
  if (known) return kept;
  for (int64_t n = 0; n < chunk.size(); ++n) {
    if (chunk.u.row(n).norm() > threshold) {
      kept.push_back(n);
    } else {
      ++*left_out;
    }
  }
  return kept;
}

}  // namespace

bool ShouldStream(const ProblemSpec& spec, const StreamingOptions& options) {
  const bool streamable_method = spec.method == Method::kPotential ||
                                 spec.method == Method::kPolicy ||
                                 spec.method == Method::kIntegrate;
  if (!streamable_method || spec.model.type != ModelType::kRbf ||
      spec.solver.loss != LossKind::kNone) {
    return false;
  }
  // policy and integrate stream one file (solvers/streamed_file.h); only
  // potential reads shards and processes (base/communicator.h).
  if (spec.method != Method::kPotential && DataFiles(spec).size() != 1) {
    return false;
  }
  if (spec.solver.linear_solver != LinearSolverKind::kAuto &&
      spec.solver.linear_solver != LinearSolverKind::kNormalEquations) {
    return false;
  }
  // Velocities estimated along trajectories and HDF5 files are read whole.
  if (spec.columns.derivative()) return false;
  int64_t bytes = 0;  // over all shards
  for (const std::string& path : DataFiles(spec)) {
    if (IsHdf5File(path)) return false;
    struct stat info;
    if (stat(path.c_str(), &info) != 0) return false;
    bytes += static_cast<int64_t>(info.st_size);
  }
  return bytes >= options.min_bytes;
}

SolveResult SolvePotentialStreaming(const ProblemSpec& spec,
                                    const StreamingOptions& options) {
  const auto start = std::chrono::steady_clock::now();
  CHECK_GT(options.chunk_rows, 0);
  CHECK_GT(options.reservoir, 0);
  // On P processes (base/communicator.h) each reads its own shards; rank 0
  // places the centres, searches and solves.
  Communicator& world = World();
  const bool root = world.rank() == 0;
  DatasetRequirements required;
  required.u = true;
  required.projection = spec.projection == ProjectionMode::kKnown;
  required.constraint = spec.projection == ProjectionMode::kRobot;
  const int threads = spec.solver.threads;
  required.threads = threads;
  // projection: robot computes N per chunk from the URDF.
  std::unique_ptr<RobotProjector> robot;
  const std::vector<std::string> all_files = DataFiles(spec);
  const std::pair<int, int> mine =
      ShardsOfProcess(all_files, world.rank(), world.size());
  const std::vector<std::string> my_files(all_files.begin() + mine.first,
                                          all_files.begin() + mine.second);

  // Every process reads rows in the first shard's (mapped) column order.
  std::vector<std::string> mapped;
  int64_t header_line = 1;
  world.Agree([&] {
    if (required.constraint) {
      robot = std::make_unique<RobotProjector>(spec.robot, spec.constraints,
                                               spec.path, spec.robot_weight);
    }
    if (!root) return;
    CsvReader first(all_files.front());
    MapCsvReader(&first, spec.columns, &mapped);
    header_line = first.header_line();
  });
  if (world.size() > 1) {
    std::string names;
    for (const std::string& name : mapped) names += name + '\n';
    world.Broadcast(&names);
    mapped.clear();
    for (size_t at = 0, end; (end = names.find('\n', at)) != std::string::npos;
         at = end + 1)
      mapped.push_back(names.substr(at, end - at));
  }

  // Pass 1: validation, statistics and the sample, on each process' shards.
  const int columns = static_cast<int>(mapped.size());
  PrioritySample reservoir(options.reservoir, columns, spec.seed);
  int64_t total = 0;
  double traces = 0.0;
  double largest_u = 0.0;
  double squared_u = 0.0;  // Σ‖u‖², for ActionScale
  double largest_x = 0.0, largest_u_entry = 0.0;  // for CheckDataScale
  int dim = 0;
  CompensatedSum pass1_sums(2);  // Σ trace N, Σ‖u‖²
  world.Agree([&] {
    if (my_files.empty()) return;
    ShardReader reader(my_files, spec.columns, mapped, all_files.front());
    reader.set_threads(threads);
    CsvTable table;
    table.columns = mapped;
    Progress progress("solve: pass 1 (read)", 0, "rows");
    while (reader.Read(options.chunk_rows, &table.values, &table.lines) > 0) {
      table.path = reader.path();
      table.header_line = reader.header_line();
      progress.Advance(table.values.rows());
      const Dataset chunk = ChunkDataset(table, required, robot.get(), threads);
      dim = chunk.dim;
      // Σ trace N and Σ‖u‖² per chunk, summed exactly (base/compensated_sum.h).
      double part[2] = {0.0, 0.0};
      if (chunk.has_projection()) {
        for (int64_t n = 0; n < chunk.size(); ++n)
          part[0] += chunk.Projection(n).trace();
      }
      largest_x = std::max(largest_x, chunk.x.cwiseAbs().maxCoeff());
      if (chunk.has_u()) {
        largest_u_entry =
            std::max(largest_u_entry, chunk.u.cwiseAbs().maxCoeff());
        largest_u = std::max(largest_u, chunk.u.rowwise().norm().maxCoeff());
        part[1] = chunk.u.squaredNorm();
      }
      pass1_sums.Add(0, part, 2);
      const int shard = mine.first + reader.shard();
      for (int64_t r = 0; r < table.values.rows(); ++r, ++total)
        reservoir.Offer(table.values.row(r).data(), shard, table.lines[r]);
    }
  });
  {
    std::vector<double> packed = pass1_sums.Packed();
    world.CompensatedSumToRoot(packed.data(), 2);
    std::vector<double> rounded = RoundPacked(packed, 2);
    world.Broadcast(&rounded);
    traces = rounded[0];
    squared_u = rounded[1];
  }
  if (world.size() > 1) {
    std::vector<double> sums = {static_cast<double>(total)};
    world.AllSum(&sums);
    std::vector<double> maxima = {largest_u, largest_x, largest_u_entry,
                                  static_cast<double>(dim)};
    world.AllMax(&maxima);
    total = std::llround(sums[0]);
    largest_u = maxima[0];
    largest_x = maxima[1];
    largest_u_entry = maxima[2];
    dim = static_cast<int>(maxima[3]);
    // The union of the samples, cut to the reservoir size, on rank 0.
    const std::vector<std::string> samples =
        world.GatherToRoot(reservoir.Serialize());
    for (size_t r = 1; r < samples.size(); ++r) reservoir.Merge(samples[r]);
  }
  const double pass1_seconds = SecondsSince(start);
  const double threshold = 1e-12 * largest_u;
  // The unknown residual's weight scale over the whole file, as ActionScale
  // gives in memory (problems/rows/potential_rows.h).
  const double action_scale =
      total > 0 ? std::sqrt(squared_u / static_cast<double>(total)) : 0.0;

  // Centres and the search on the sample (rank 0), then shared.
  std::string report;
  char line[512];
  bool known = false;
  bool rkhs = false;
  RbfCentres centres;
  HyperparameterChoice choice;
  RkhsWhitening white;
  int64_t sample_size = 0;
  world.Agree([&] {
    if (!root) return;
    if (total == 0) ThrowInputError(spec.data, "no samples");
    // The rules of the in-memory path (datasets/training_checks.h): the
    // magnitudes over the whole data, the rest on the sample.
    CheckDataScale(spec.data, largest_u_entry, largest_x);
    // The sample in data order (keeps trajectories together).
    CsvTable kept;
    kept.path = spec.data;
    kept.columns = mapped;
    kept.header_line = header_line;
    reservoir.InDataOrder(&kept.values, &kept.lines);
    const Dataset sample = ChunkDataset(kept, required, robot.get(), threads);
    sample_size = sample.size();
    if (!sample.has_u()) {
      ThrowInputError(spec.data,
                      "no action columns u1…uD (needed for training)");
    }
    const ProjectionMode projection = ResolveProjection(spec, sample);
    known = projection == ProjectionMode::kKnown ||
            projection == ProjectionMode::kRobot;
    if (known && !sample.has_projection()) {
      ThrowInputError(spec.data, "'projection: known' needs the N columns");
    }
    if (!(largest_u > 0.0)) {
      ThrowInputError(spec.data,
                      "every action u is zero: the data carry no information "
                      "about the policy");
    }
    {
      TrainingChecks checks;
      checks.known_projection = known;
      CheckTrainingData(sample, checks);
    }
    std::snprintf(line, sizeof(line),
                  "method: potential, projection %s, %lld samples, D = %d "
                  "(streamed: %lld rows per chunk, reservoir of %lld)\n",
                  known ? "known" : "unknown", static_cast<long long>(total),
                  dim, static_cast<long long>(options.chunk_rows),
                  static_cast<long long>(sample.size()));
    report += line;
    if (world.size() > 1) {
      std::snprintf(line, sizeof(line),
                    "processes: %d (mpirun), %d shards, rank 0 reads %d\n",
                    world.size(), static_cast<int>(all_files.size()),
                    mine.second - mine.first);
      report += line;
    }

    int64_t sample_left_out = 0;
    const std::vector<int64_t> sample_active =
        ActiveSamples(sample, known, threshold, &sample_left_out);
    RowMatrix points;
    if (known) {
      points = sample.x;
    } else {
      if (sample_active.empty()) {
        ThrowInputError(spec.data, "the reservoir sample has no u ≠ 0");
      }
      points.resize(static_cast<int64_t>(sample_active.size()), dim);
      for (size_t i = 0; i < sample_active.size(); ++i)
        points.row(i) = sample.x.row(sample_active[i]);
    }
    // Equations for the auto centre count: scaled up from the reservoir.
    const double scale_up =
        static_cast<double>(total) / static_cast<double>(sample.size());
    const int64_t equations =
        known ? std::max<int64_t>(1, std::llround(traces))
              : std::max<int64_t>(
                    1, std::llround(scale_up * sample_active.size()));
    centres = PlaceRbfCentres(spec, points, equations, RbfCentresOptions());
    report += centres.Describe();
    const int p = static_cast<int>(centres.centres.rows());
    std::vector<std::unique_ptr<GaussianRbf>> bases;
    HyperparameterSearchOptions search;
    search.seed = spec.seed;
    search.threads = spec.solver.threads;
    search.max_samples =
        SearchSampleBudget(search.max_samples, known ? dim : 1, p);
    if (sample.has_traj()) {
      // Hold out whole trajectories, as FitPotential does.
      if (known) {
        search.groups = sample.traj;
      } else {
        for (int64_t n : sample_active) search.groups.push_back(sample.traj[n]);
      }
    }
    // The same penalty as FitPotential would use
    // (solvers/selection/rkhs_penalty.h).
    rkhs = UseRkhsPenalty(spec.model, equations, p);
    // Known projections in rank(N_n) rows (problems/rows/projection_factors.h),
    // as FitPotential does.
    const ProjectionFactors sample_factors =
        known ? FactorProjections(sample, spec.solver.threads)
              : ProjectionFactors();
    choice = SearchHyperparameters(
        [&](double width) -> std::unique_ptr<LinearRows> {
          bases.push_back(
              std::make_unique<GaussianRbf>(centres.centres, width));
          return InPenaltyCoordinates(
              MakePotentialRows(bases.back().get(), &sample, known,
                                known ? std::vector<int64_t>{} : sample_active,
                                action_scale, &sample_factors),
              *bases.back(), rkhs);
        },
        centres.length_scale, spec.model.width, spec.model.regularization,
        search, spec.data);
    bases.clear();
    report += DescribePenalty(rkhs);
    report += choice.Describe();
    if (rkhs) {
      white = WhitenRbfBasis(GaussianRbf(centres.centres, choice.width));
      report += white.Describe();
    }
  });
  if (world.size() > 1) {
    // known, rkhs, width, K, D, the centres, T's shape and T.
    std::vector<double> shared = {static_cast<double>(known),
                                  static_cast<double>(rkhs),
                                  choice.width,
                                  static_cast<double>(centres.centres.rows()),
                                  static_cast<double>(centres.centres.cols()),
                                  static_cast<double>(white.transform.rows()),
                                  static_cast<double>(white.transform.cols())};
    shared.insert(shared.end(), centres.centres.data(),
                  centres.centres.data() + centres.centres.size());
    shared.insert(shared.end(), white.transform.data(),
                  white.transform.data() + white.transform.size());
    world.Broadcast(&shared);
    known = shared[0] != 0.0;
    rkhs = shared[1] != 0.0;
    choice.width = shared[2];
    const double* at = shared.data() + 7;
    centres.centres = Eigen::Map<const RowMatrix>(
        at, static_cast<int64_t>(shared[3]), static_cast<int64_t>(shared[4]));
    at += centres.centres.size();
    white.transform = Eigen::Map<const MatrixXd>(
        at, static_cast<int64_t>(shared[5]), static_cast<int64_t>(shared[6]));
    white.kept = static_cast<int>(white.transform.cols());
  }
  if (known && !robot) required.projection = true;
  const int p = static_cast<int>(centres.centres.rows());
  const double search_seconds = SecondsSince(start) - pass1_seconds;

  // Pass 2: the normal equations, chunk by chunk; the next chunk is parsed
  // while this one is accumulated.
  const std::vector<int> order = SpatialOrder(centres.centres);
  RowMatrix ordered_centres(p, dim);
  for (int i = 0; i < p; ++i)
    ordered_centres.row(i) = centres.centres.row(order[i]);
  const GaussianRbf ordered(ordered_centres, choice.width);
  const GaussianRbf plain(centres.centres, choice.width);
  NormalEquations sums(rkhs ? white.kept : p);
  // Each chunk's sums are added exactly (base/compensated_sum.h), so that
  // any split over processes gives the same totals: Σ BᵀB, Σ Bᵀy, Σ‖y‖².
  const int64_t k = sums.rhs.size();
  CompensatedSum exact(k * k + k + 1);
  auto add_exactly = [&](const NormalEquations& part) {
    exact.Add(0, part.lhs.data(), k * k);
    exact.Add(k * k, part.rhs.data(), k);
    exact.Add(k * k + k, &part.yy, 1);
    sums.samples += part.samples;
    sums.rows += part.rows;
  };
  SparseAccumulationStats stats;
  int64_t left_out = 0;
  double near_total = 0.0;
  int64_t chunks = 0;
  world.Agree([&] {
    if (my_files.empty()) return;
    ShardReader again(my_files, spec.columns, mapped, all_files.front());
    again.set_threads(threads);
    auto next = std::async(OverlapLaunch(threads), ReadChunk, &again,
                           options.chunk_rows, required, robot.get(), threads);
    Progress progress("solve: pass 2 (normal equations)", total, "rows");
    while (true) {
      std::unique_ptr<Dataset> chunk = next.get();
      if (chunk == nullptr) break;
      progress.Advance(chunk->size());
      next = std::async(OverlapLaunch(threads), ReadChunk, &again,
                        options.chunk_rows, required, robot.get(), threads);
      const std::vector<int64_t> active =
          ActiveSamples(*chunk, known, threshold, &left_out);
      if (!known && active.empty()) continue;
      const ProjectionFactors factors =
          known ? FactorProjections(*chunk, spec.solver.threads)
                : ProjectionFactors();
      if (rkhs) {
        // The in-memory fit's rows exactly (FitPotential), whitened.
        const WhitenedRows rows(
            MakePotentialRows(&plain, chunk.get(), known, active, action_scale,
                              &factors),
            white.transform);
        add_exactly(AccumulateNormalEquations(rows, spec.solver.threads));
        ++chunks;
        continue;
      }
      const TruncatedPotentialRows rows(&ordered, chunk.get(), known, active,
                                        kRbfCutoff, action_scale, &factors);
      SparseAccumulationStats chunk_stats;
      NormalEquations part(static_cast<int>(k));
      AccumulateSparseNormalEquations(rows, spec.solver.threads, &part,
                                      &chunk_stats);
      add_exactly(part);
      near_total += chunk_stats.mean_near * rows.num_samples();
      stats.jacobian_nonzeros += chunk_stats.jacobian_nonzeros;
      stats.batches += chunk_stats.batches;
      ++chunks;
    }
  });
  double reduction_seconds = 0.0, reduction_bytes = 0.0;
  {
    // The reduction: 2 (K² + K + 1) doubles per process (docs/scaling.md).
    std::vector<double> packed = exact.Packed();
    const double before = SecondsSince(start);
    world.CompensatedSumToRoot(packed.data(), exact.size());
    std::vector<double> counts = {static_cast<double>(sums.samples),
                                  static_cast<double>(sums.rows),
                                  static_cast<double>(left_out),
                                  near_total,
                                  static_cast<double>(stats.jacobian_nonzeros),
                                  static_cast<double>(stats.batches),
                                  static_cast<double>(chunks)};
    world.SumToRoot(counts.data(), static_cast<int64_t>(counts.size()));
    // Rank 0's wait: the slowest process' pass 2 and the messages.
    reduction_seconds = SecondsSince(start) - before;
    reduction_bytes =
        static_cast<double>((packed.size() + counts.size()) * sizeof(double));
    const std::vector<double> total_sums = RoundPacked(packed, exact.size());
    sums.lhs = Eigen::Map<const MatrixXd>(total_sums.data(), k, k);
    sums.rhs = Eigen::Map<const VectorXd>(total_sums.data() + k * k, k);
    sums.yy = total_sums[static_cast<size_t>(k * k + k)];
    sums.samples = std::llround(counts[0]);
    sums.rows = std::llround(counts[1]);
    left_out = std::llround(counts[2]);
    near_total = counts[3];
    stats.jacobian_nonzeros = std::llround(counts[4]);
    stats.batches = std::llround(counts[5]);
    chunks = std::llround(counts[6]);
  }
  // The solve and the model on rank 0.
  auto finish = [&]() -> SolveResult {
    const std::string reason =
        world.size() > 1 ? "mpirun: spread over " +
                               std::to_string(world.size()) + " processes"
                         : "auto: large file, no robust loss";
    const double pass2_seconds =
        SecondsSince(start) - pass1_seconds - search_seconds;
    if (sums.rows == 0) ThrowInputError(spec.data, "no equations to fit");
    const RidgeSolution solution = SolveRidge(sums, choice.ridge);
    if (!solution.ok) ThrowInputError(spec.data, solution.message);
    const double near_mean = near_total / std::max<int64_t>(sums.samples, 1);
    const double squared = SquaredResidual(sums, solution.w);
    const double rms = std::sqrt(squared / static_cast<double>(sums.rows));
    const double relative = sums.yy > 0.0 ? squared / sums.yy : 0.0;
    if (!known) {
      std::snprintf(line, sizeof(line),
                    "samples with u = 0 left out: %lld (no direction)\n",
                    static_cast<long long>(left_out));
      report += line;
    }
    std::snprintf(
        line, sizeof(line),
        "solver path: streaming_normal_equations (%s)\ntruncated RBF: radius "
        "%.4g (cut-off %.0e), %.1f centres per "
        "sample, %.4g Jacobian non-zeros (never stored)\n"
        "passes: 1 (validate + reservoir) %.2f s, search %.2f s, 2 (normal "
        "equations, %lld chunks) %.2f s\n",
        reason.c_str(), TruncationRadius(choice.width, kRbfCutoff), kRbfCutoff,
        near_mean, static_cast<double>(stats.jacobian_nonzeros), pass1_seconds,
        search_seconds, static_cast<long long>(chunks), pass2_seconds);
    report += line;
    if (world.size() > 1) {
      std::snprintf(
          line, sizeof(line),
          "reduction: %.4g bytes per process (2 (K² + K + 1) + 7 doubles), "
          "%.3f s on rank 0 (waiting for the slowest included)\n",
          reduction_bytes, reduction_seconds);
      report += line;
    }
    std::snprintf(line, sizeof(line),
                  "training fit: RMS residual %.6e, relative squared residual "
                  "%.6e over %lld rows\n",
                  rms, relative, static_cast<long long>(sums.rows));
    report += line;

    VectorXd w(p);
    if (rkhs) {
      w = white.transform * solution.w;
    } else {
      for (int i = 0; i < p; ++i) w(order[i]) = solution.w(i);
    }
    SolveResult result;
    result.converged = true;
    result.report = report;
    result.model.method = "potential";
    result.model.projection = known ? "known" : "unknown";
    result.model.model = std::make_shared<RbfPotential>(
        GaussianRbf(centres.centres, choice.width), w);
    result.model.hyperparameters =
        RbfHyperparameters(spec, choice, centres,
                           /*centres_auto=*/!spec.model.centres, rkhs);
    nlohmann::json& training = result.model.training;
    training["solver"] = "normal_equations";
    training["path"] = "streaming_normal_equations";
    training["path_reason"] = reason;
    training["chunk_rows"] = options.chunk_rows;
    training["reservoir"] = sample_size;
    training["truncation_radius"] = TruncationRadius(choice.width, kRbfCutoff);
    training["near_fraction"] = near_mean / p;
    training["jacobian_nonzeros"] = stats.jacobian_nonzeros;
    training["converged"] = true;
    training["rows"] = sums.rows;
    training["rms_residual"] = rms;
    training["relative_residual"] = relative;
    training["samples"] = total;
    training["samples_left_out"] = left_out;
    training["fit_seconds"] = SecondsSince(start);
    if (robot) RecordRobotProjection(spec, &result);
    return result;
  };
  SolveResult result;
  world.Agree([&] {
    if (root) result = finish();
  });
  return result;
}

}  // namespace nullspace
