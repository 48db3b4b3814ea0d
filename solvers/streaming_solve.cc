#include "solvers/streaming_solve.h"

#include <glog/logging.h>
#include <sys/stat.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <memory>
#include <numeric>

#include "base/communicator.h"
#include "base/progress.h"
#include "base/stopwatch.h"
#include "problems/rows/potential_rows.h"
#include "problems/rows/projection_factors.h"
#include "problems/rows/truncated_rbf_rows.h"
#include "problems/rows/whitened_rows.h"
#include "solvers/linalg/linear_least_squares.h"
#include "solvers/linalg/reduced_normal_equations.h"
#include "solvers/linalg/sparse_normal_equations.h"
#include "solvers/methods/rbf_hyperparameters.h"
#include "solvers/selection/hyperparameter_search.h"
#include "solvers/selection/rbf_centres.h"
#include "solvers/selection/rkhs_penalty.h"
#include "solvers/selection/solver_path.h"
#include <nullspace/base/error.h>
#include <nullspace/datasets/dataset.h>
#include <nullspace/datasets/io/hdf5_reader.h>
#include <nullspace/models/rbf_potential.h>
#include <nullspace/solvers/streamed_file.h>

namespace nullspace {

using internal::AccumulateNormalEquations;
using internal::AccumulateSparseNormalEquations;
using internal::Communicator;
using internal::DescribePenalty;
using internal::FactorProjections;
using internal::HyperparameterChoice;
using internal::HyperparameterSearchOptions;
using internal::InPenaltyCoordinates;
using internal::kRbfCutoff;
using internal::LinearRows;
using internal::MakePotentialRows;
using internal::NormalEquations;
using internal::PlaceRbfCentres;
using internal::Progress;
using internal::ProjectionFactors;
using internal::RbfCentres;
using internal::RbfCentresOptions;
using internal::RbfHyperparameters;
using internal::ReducedNormalEquations;
using internal::RidgeSolution;
using internal::RkhsWhitening;
using internal::SearchHyperparameters;
using internal::SearchSampleBudget;
using internal::SecondsSince;
using internal::SolveRidge;
using internal::SparseAccumulationStats;
using internal::SpatialOrder;
using internal::SquaredResidual;
using internal::TruncatedPotentialRows;
using internal::TruncationRadius;
using internal::UseRkhsPenalty;
using internal::WhitenedRows;
using internal::WhitenRbfBasis;
using internal::World;

namespace {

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
  // On P processes (base/communicator.h) each reads its own shards; rank 0
  // places the centres, searches and solves. ReadReservoir checks the options.
  Communicator& world = World();
  const bool root = world.rank() == 0;
  // Pass 1: validation, statistics and the sample (solvers/streamed_file.h).
  StreamedFile file = ReadReservoir(spec, options);
  const int64_t total = file.total;
  const double traces = file.traces;
  const double largest_u = file.largest_u;
  const double squared_u = file.squared_u;
  const int dim = file.dim;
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
    const Dataset& sample = file.sample;
    sample_size = sample.size();
    known = ResolveStreamedProjection(
        spec,
        "every action u is zero: the data carry no information about the "
        "policy",
        &file);
    std::snprintf(line, sizeof(line),
                  "method: potential, projection %s, %lld samples, D = %d "
                  "(streamed: %lld rows per chunk, reservoir of %lld)\n",
                  known ? "known" : "unknown", static_cast<long long>(total),
                  dim, static_cast<long long>(options.chunk_rows),
                  static_cast<long long>(sample.size()));
    report += line;
    report += DescribeProcesses(file);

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
  UseProjection(&known, &file);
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
  // Each chunk's sums are added exactly
  // (solvers/linalg/reduced_normal_equations.h), so that any split over
  // processes gives the same totals.
  const int64_t k = rkhs ? white.kept : p;
  ReducedNormalEquations exact(k);
  SparseAccumulationStats stats;
  int64_t left_out = 0;
  double near_total = 0.0;
  int64_t chunks = 0;
  world.Agree([&] {
    ChunkStream stream(spec, file);
    Progress progress("solve: pass 2 (normal equations)", total, "rows");
    while (std::unique_ptr<Dataset> chunk = stream.Next()) {
      progress.Advance(chunk->size());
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
        exact.Add(AccumulateNormalEquations(rows, spec.solver.threads));
        ++chunks;
        continue;
      }
      const TruncatedPotentialRows rows(&ordered, chunk.get(), known, active,
                                        kRbfCutoff, action_scale, &factors);
      SparseAccumulationStats chunk_stats;
      NormalEquations part(static_cast<int>(k));
      AccumulateSparseNormalEquations(rows, spec.solver.threads, &part,
                                      &chunk_stats);
      exact.Add(part);
      near_total += chunk_stats.mean_near * rows.num_samples();
      stats.jacobian_nonzeros += chunk_stats.jacobian_nonzeros;
      stats.batches += chunk_stats.batches;
      ++chunks;
    }
  });
  // The reduction: 2 (K² + K + 1) doubles per process (docs/scaling.md).
  std::vector<double> counts = {static_cast<double>(left_out), near_total,
                                static_cast<double>(stats.jacobian_nonzeros),
                                static_cast<double>(stats.batches),
                                static_cast<double>(chunks)};
  double reduction_bytes = 0.0;
  const double before = SecondsSince(start);
  const NormalEquations sums = exact.ReduceToRoot(&counts, &reduction_bytes);
  // Rank 0's wait: the slowest process' pass 2 and the messages.
  const double reduction_seconds = SecondsSince(start) - before;
  left_out = std::llround(counts[0]);
  near_total = counts[1];
  stats.jacobian_nonzeros = std::llround(counts[2]);
  stats.batches = std::llround(counts[3]);
  chunks = std::llround(counts[4]);
  // The solve and the model on rank 0.
  auto finish = [&]() -> SolveResult {
    const std::string reason = StreamedReason();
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
    result.model.method = Method::kPotential;
    result.model.projection =
        known ? ProjectionMode::kKnown : ProjectionMode::kUnknown;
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
    if (file.robot) RecordRobotProjection(spec, &result);
    return result;
  };
  SolveResult result;
  world.Agree([&] {
    if (root) result = finish();
  });
  return result;
}

}  // namespace nullspace
