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
#include <random>

#include "base/error.h"
#include "base/progress.h"
#include "base/stopwatch.h"
#include "datasets/csv.h"
#include "datasets/dataset.h"
#include "datasets/hdf5_reader.h"
#include "datasets/recording.h"
#include "datasets/robot/robot_projector.h"
#include "datasets/training_checks.h"
#include "models/rbf_potential.h"
#include "problems/potential_rows.h"
#include "problems/projection_factors.h"
#include "problems/truncated_rbf_rows.h"
#include "problems/whitened_rows.h"
#include "solvers/hyperparameter_search.h"
#include "solvers/linear_least_squares.h"
#include "solvers/rbf_centres.h"
#include "solvers/rkhs_penalty.h"
#include "solvers/solver_path.h"
#include "solvers/sparse_normal_equations.h"

namespace nullspace {
namespace {

// A table as a validated Dataset, with every sample's N from the robot
// when the projection is `robot`.
Dataset ChunkDataset(const CsvTable& table, const DatasetRequirements& required,
                     const RobotProjector* robot, int threads) {
  Dataset data = DatasetFromCsv(table, required);
  if (robot != nullptr) robot->Fill(&data, threads);
  return data;
}

// One chunk of rows as a validated Dataset; null at the end of the file.
std::unique_ptr<Dataset> ReadChunk(CsvReader* reader,
                                   const std::vector<std::string>* columns,
                                   int64_t rows,
                                   const DatasetRequirements& required,
                                   const RobotProjector* robot, int threads) {
  CsvTable table;
  table.path = reader->path();
  table.columns = *columns;  // renamed by the column mapping
  table.header_line = reader->header_line();
  if (reader->Read(rows, &table.values, &table.lines) == 0) return nullptr;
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
  if (spec.method != Method::kPotential || spec.model.type != ModelType::kRbf ||
      spec.solver.loss != LossKind::kNone) {
    return false;
  }
  if (spec.solver.linear_solver != LinearSolverKind::kAuto &&
      spec.solver.linear_solver != LinearSolverKind::kNormalEquations) {
    return false;
  }
  // Velocities estimated along trajectories and HDF5 files are read whole.
  if (spec.columns.derivative() || IsHdf5File(spec.data)) return false;
  struct stat info;
  if (stat(spec.data.c_str(), &info) != 0) return false;
  return static_cast<int64_t>(info.st_size) >= options.min_bytes;
}

SolveResult SolvePotentialStreaming(const ProblemSpec& spec,
                                    const StreamingOptions& options) {
  const auto start = std::chrono::steady_clock::now();
  CHECK_GT(options.chunk_rows, 0);
  CHECK_GT(options.reservoir, 0);
  DatasetRequirements required;
  required.u = true;
  required.projection = spec.projection == ProjectionMode::kKnown;
  required.constraint = spec.projection == ProjectionMode::kRobot;
  // projection: robot computes N per chunk from the URDF.
  std::unique_ptr<RobotProjector> robot;
  if (required.constraint) {
    robot = std::make_unique<RobotProjector>(spec.robot, spec.constraints,
                                             spec.path, spec.robot_weight);
  }
  const int threads = spec.solver.threads;

  // Pass 1: validation, statistics and the reservoir.
  CsvReader reader(spec.data);
  std::vector<std::string> mapped;  // the header renamed by spec.columns
  MapCsvReader(&reader, spec.columns, &mapped);
  const int columns = static_cast<int>(reader.columns().size());
  RowMatrix reservoir(0, columns);
  std::vector<int64_t> reservoir_lines;
  std::mt19937_64 rng(spec.seed);
  int64_t total = 0;
  double traces = 0.0;
  double largest_u = 0.0;
  double squared_u = 0.0;  // Σ‖u‖², for ActionScale
  double largest_x = 0.0, largest_u_entry = 0.0;  // for CheckDataScale
  int dim = 0;
  {
    CsvTable table;
    table.path = reader.path();
    table.columns = mapped;
    table.header_line = reader.header_line();
    Progress progress("solve: pass 1 (read)", 0, "rows");
    while (reader.Read(options.chunk_rows, &table.values, &table.lines) > 0) {
      progress.Advance(table.values.rows());
      const Dataset chunk =
          ChunkDataset(table, required, robot.get(), threads);
      dim = chunk.dim;
      if (chunk.has_projection()) {
        for (int64_t n = 0; n < chunk.size(); ++n)
          traces += chunk.Projection(n).trace();
      }
      largest_x = std::max(largest_x, chunk.x.cwiseAbs().maxCoeff());
      if (chunk.has_u()) {
        largest_u_entry =
            std::max(largest_u_entry, chunk.u.cwiseAbs().maxCoeff());
        largest_u = std::max(largest_u, chunk.u.rowwise().norm().maxCoeff());
        squared_u += chunk.u.squaredNorm();
      }
      for (int64_t r = 0; r < table.values.rows(); ++r, ++total) {
        if (total < options.reservoir) {
          if (total >= reservoir.rows())
            reservoir.conservativeResize(
                std::min<int64_t>(
                    options.reservoir,
                    std::max<int64_t>(2 * reservoir.rows(), 1024)),
                columns);
          reservoir.row(total) = table.values.row(r);
          reservoir_lines.push_back(table.lines[r]);
        } else {
          std::uniform_int_distribution<int64_t> pick(0, total);
          const int64_t j = pick(rng);
          if (j < options.reservoir) {
            reservoir.row(j) = table.values.row(r);
            reservoir_lines[j] = table.lines[r];
          }
        }
      }
    }
  }
  if (total == 0) ThrowInputError(spec.data, "no samples");
  // The rules of the in-memory path (datasets/training_checks.h): the
  // magnitudes over the whole file, the rest on the reservoir.
  CheckDataScale(spec.data, largest_u_entry, largest_x);
  const double pass1_seconds = SecondsSince(start);

  // The reservoir in file order (keeps trajectories together).
  CsvTable kept;
  kept.path = spec.data;
  kept.columns = mapped;
  kept.header_line = reader.header_line();
  {
    const int64_t m = std::min<int64_t>(total, options.reservoir);
    std::vector<int64_t> order(m);
    std::iota(order.begin(), order.end(), 0);
    std::sort(order.begin(), order.end(), [&](int64_t a, int64_t b) {
      return reservoir_lines[a] < reservoir_lines[b];
    });
    kept.values.resize(m, columns);
    kept.lines.resize(m);
    for (int64_t i = 0; i < m; ++i) {
      kept.values.row(i) = reservoir.row(order[i]);
      kept.lines[i] = reservoir_lines[order[i]];
    }
  }
  reservoir.resize(0, 0);
  const Dataset sample = ChunkDataset(kept, required, robot.get(), threads);
  if (!sample.has_u()) {
    ThrowInputError(spec.data, "no action columns u1…uD (needed for training)");
  }
  const ProjectionMode projection = ResolveProjection(spec, sample);
  const bool known = projection == ProjectionMode::kKnown ||
                     projection == ProjectionMode::kRobot;
  if (known && !sample.has_projection()) {
    ThrowInputError(spec.data, "'projection: known' needs the N columns");
  }
  if (!(largest_u > 0.0)) {
    ThrowInputError(spec.data,
                    "every action u is zero: the data carry no information "
                    "about the policy");
  }
  const double threshold = 1e-12 * largest_u;
  // The unknown residual's weight scale over the whole file, as ActionScale
  // gives in memory (problems/potential_rows.h).
  const double action_scale = std::sqrt(squared_u / static_cast<double>(total));
  if (known && !robot) required.projection = true;
  {
    TrainingChecks checks;
    checks.known_projection = known;
    CheckTrainingData(sample, checks);
  }

  std::string report;
  char line[512];
  std::snprintf(line, sizeof(line),
                "method: potential, projection %s, %lld samples, D = %d "
                "(streamed: %lld rows per chunk, reservoir of %lld)\n",
                known ? "known" : "unknown", static_cast<long long>(total), dim,
                static_cast<long long>(options.chunk_rows),
                static_cast<long long>(sample.size()));
  report += line;

  // Centres and the search on the reservoir.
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
      known
          ? std::max<int64_t>(1, std::llround(traces))
          : std::max<int64_t>(1, std::llround(scale_up * sample_active.size()));
  const RbfCentres centres =
      PlaceRbfCentres(spec, points, equations, RbfCentresOptions());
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
  // The same penalty as FitPotential would use (solvers/rkhs_penalty.h).
  const bool rkhs = UseRkhsPenalty(spec.model, equations, p);
  // Known projections in rank(N_n) rows (problems/projection_factors.h), as
  // FitPotential does.
  const ProjectionFactors sample_factors =
      known ? FactorProjections(sample, spec.solver.threads)
            : ProjectionFactors();
  const HyperparameterChoice choice = SearchHyperparameters(
      [&](double width) -> std::unique_ptr<LinearRows> {
        bases.push_back(std::make_unique<GaussianRbf>(centres.centres, width));
        return InPenaltyCoordinates(
            MakePotentialRows(bases.back().get(), &sample, known,
                              known ? std::vector<int64_t>{} : sample_active,
                              action_scale, &sample_factors),
            *bases.back(), rkhs);
      },
      centres.length_scale, spec.model.width, spec.model.regularization, search,
      spec.data);
  bases.clear();
  report += DescribePenalty(rkhs);
  report += choice.Describe();
  const double search_seconds = SecondsSince(start) - pass1_seconds;

  // Pass 2: the normal equations, chunk by chunk; the next chunk is parsed
  // while this one is accumulated.
  const std::vector<int> order = SpatialOrder(centres.centres);
  RowMatrix ordered_centres(p, dim);
  for (int i = 0; i < p; ++i)
    ordered_centres.row(i) = centres.centres.row(order[i]);
  const GaussianRbf ordered(ordered_centres, choice.width);
  const GaussianRbf plain(centres.centres, choice.width);
  const RkhsWhitening white = rkhs ? WhitenRbfBasis(plain) : RkhsWhitening();
  NormalEquations sums(rkhs ? white.kept : p);
  if (rkhs) report += white.Describe();
  SparseAccumulationStats stats;
  int64_t left_out = 0;
  double near_total = 0.0;
  int64_t chunks = 0;
  {
    CsvReader again(spec.data);
    MapCsvReader(&again, spec.columns, &mapped);
    auto next = std::async(std::launch::async, ReadChunk, &again, &mapped,
                           options.chunk_rows, required, robot.get(), threads);
    Progress progress("solve: pass 2 (normal equations)", total, "rows");
    while (true) {
      std::unique_ptr<Dataset> chunk = next.get();
      if (chunk == nullptr) break;
      progress.Advance(chunk->size());
      next = std::async(std::launch::async, ReadChunk, &again, &mapped,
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
        sums.Add(AccumulateNormalEquations(rows, spec.solver.threads));
        ++chunks;
        continue;
      }
      const TruncatedPotentialRows rows(&ordered, chunk.get(), known, active,
                                        kRbfCutoff, action_scale, &factors);
      SparseAccumulationStats chunk_stats;
      AccumulateSparseNormalEquations(rows, spec.solver.threads, &sums,
                                      &chunk_stats);
      near_total += chunk_stats.mean_near * rows.num_samples();
      stats.jacobian_nonzeros += chunk_stats.jacobian_nonzeros;
      stats.batches += chunk_stats.batches;
      ++chunks;
    }
  }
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
      "solver path: streaming_normal_equations (auto: large file, no robust "
      "loss)\ntruncated RBF: radius %.4g (cut-off %.0e), %.1f centres per "
      "sample, %.4g Jacobian non-zeros (never stored)\n"
      "passes: 1 (validate + reservoir) %.2f s, search %.2f s, 2 (normal "
      "equations, %lld chunks) %.2f s\n",
      TruncationRadius(choice.width, kRbfCutoff), kRbfCutoff, near_mean,
      static_cast<double>(stats.jacobian_nonzeros), pass1_seconds,
      search_seconds, static_cast<long long>(chunks), pass2_seconds);
  report += line;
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
  nlohmann::json hyper = choice.ToJson();
  hyper["centres"] = p;
  hyper["centres_auto"] = !spec.model.centres;
  hyper["centres_source"] = centres.source;
  hyper["penalty"] = PenaltyName(rkhs);
  hyper["loss"] = ToString(spec.solver.loss);
  hyper["loss_scale"] = spec.solver.loss_scale;
  hyper["seed"] = spec.seed;
  result.model.hyperparameters = hyper;
  nlohmann::json& training = result.model.training;
  training["solver"] = "normal_equations";
  training["path"] = "streaming_normal_equations";
  training["path_reason"] = "auto: large file, no robust loss";
  training["chunk_rows"] = options.chunk_rows;
  training["reservoir"] = sample.size();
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
}

}  // namespace nullspace
