#include "solvers/methods/integrate_streaming.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <memory>
#include <string>
#include <unordered_set>

#include "base/communicator.h"
#include "base/progress.h"
#include "base/stopwatch.h"
#include "problems/rows/trajectory_potential.h"
#include "problems/rows/whitened_rows.h"
#include "solvers/linalg/linear_least_squares.h"
#include "solvers/linalg/reduced_normal_equations.h"
#include "solvers/methods/integrate_solver.h"
#include "solvers/selection/rkhs_penalty.h"
#include <nullspace/base/error.h>
#include <nullspace/models/rbf_potential.h>
#include <nullspace/solvers/streamed_file.h>

namespace nullspace {

using internal::AccumulateNormalEquations;
using internal::CentredTrajectoryRows;
using internal::ChooseIntegrate;
using internal::Communicator;
using internal::IntegrateAlongTrajectories;
using internal::IntegrateChoice;
using internal::IntegrateHyperparameters;
using internal::NormalEquations;
using internal::Progress;
using internal::RbfFitOptions;
using internal::ReducedNormalEquations;
using internal::RidgeSolution;
using internal::RkhsWhitening;
using internal::SecondsSince;
using internal::SolveRidge;
using internal::SplitTrajectories;
using internal::SquaredResidual;
using internal::TrajectoryRange;
using internal::WhitenedRows;
using internal::WhitenRbfBasis;
using internal::World;

namespace {

// The rows of `a` followed by those of `b` (the same columns).
Dataset JoinRows(const Dataset& a, const Dataset& b) {
  if (a.size() == 0) return b;
  Dataset out = b;
  auto join = [](const auto& top, const auto& bottom, auto* to) {
    if (bottom.rows() == 0) return;
    to->resize(top.rows() + bottom.rows(), bottom.cols());
    to->topRows(top.rows()) = top;
    to->bottomRows(bottom.rows()) = bottom;
  };
  join(a.x, b.x, &out.x);
  join(a.u, b.u, &out.u);
  join(a.projection, b.projection, &out.projection);
  join(a.a, b.a, &out.a);
  auto join_vector = [](const VectorXd& top, const VectorXd& bottom,
                        VectorXd* to) {
    if (bottom.size() == 0) return;
    to->resize(top.size() + bottom.size());
    *to << top, bottom;
  };
  join_vector(a.t, b.t, &out.t);
  join_vector(a.phi, b.phi, &out.phi);
  auto join_ids = [](const std::vector<int64_t>& top,
                     const std::vector<int64_t>& bottom,
                     std::vector<int64_t>* to) {
    if (bottom.empty()) return;
    to->assign(top.begin(), top.end());
    to->insert(to->end(), bottom.begin(), bottom.end());
  };
  join_ids(a.traj, b.traj, &out.traj);
  join_ids(a.constraint, b.constraint, &out.constraint);
  join_ids(a.lines, b.lines, &out.lines);
  return out;
}

}  // namespace

SolveResult SolveIntegrateStreaming(const ProblemSpec& spec,
                                    const StreamingOptions& options) {
  const auto start = std::chrono::steady_clock::now();
  if (spec.model.type != ModelType::kRbf) {
    ThrowInputError(spec.path,
                    "method 'integrate' supports model type 'rbf' only");
  }
  // On P processes (base/communicator.h) each reads its own shards (whole
  // trajectories); rank 0 places the centres, searches and solves.
  Communicator& world = World();
  const bool root = world.rank() == 0;
  StreamedFile file = ReadReservoir(spec, options);  // whole trajectories
  const Dataset& sample = file.sample;

  const RbfFitOptions fit_options;
  IntegrateChoice chosen;
  RkhsWhitening white;
  size_t sample_trajectories = 0;
  world.Agree([&] {
    if (!root) return;
    // All the data's residual rows and equations (trajectories of one
    // sample left out), for the auto centre count and the penalty. Pass 1
    // counted samples only: the trajectories are counted on pass 2, so the
    // sample's share stands in for them here.
    const std::vector<TrajectoryRange> sample_trajs = SplitTrajectories(sample);
    sample_trajectories = sample_trajs.size();
    int64_t sample_rows = 0, sample_used = 0;
    for (const TrajectoryRange& t : sample_trajs) {
      if (t.size() < 2) continue;
      sample_rows += t.size();
      ++sample_used;
    }
    const double scale_up =
        static_cast<double>(file.total) / static_cast<double>(sample.size());
    const int64_t file_rows =
        std::max<int64_t>(1, std::llround(scale_up * sample_rows));
    const int64_t file_equations = std::max<int64_t>(
        1, std::llround(scale_up *
                        static_cast<double>(sample_rows - sample_used)));
    chosen =
        ChooseIntegrate(spec, sample, fit_options, file_rows, file_equations);
    if (chosen.rkhs) {
      white = WhitenRbfBasis(
          GaussianRbf(chosen.centres.centres, chosen.choice.width));
    }
  });
  BroadcastMatrix(&chosen.centres.centres);
  BroadcastMatrix(&white.transform);
  if (world.size() > 1) {
    std::vector<double> shared = {chosen.choice.width, chosen.rkhs ? 1.0 : 0.0};
    world.Broadcast(&shared);
    chosen.choice.width = shared[0];
    chosen.rkhs = shared[1] != 0.0;
    white.kept = static_cast<int>(white.transform.cols());
  }
  const double choice_seconds = SecondsSince(start) - file.seconds;

  // Pass 2: complete trajectories chunk by chunk, summed exactly. A
  // trajectory lies in one shard, and a chunk in one shard.
  const auto pass2_start = std::chrono::steady_clock::now();
  const GaussianRbf basis(chosen.centres.centres, chosen.choice.width);
  ReducedNormalEquations exact(chosen.rkhs ? white.kept : basis.size());
  int64_t trajectories = 0, single = 0, rows_total = 0, chunks = 0;
  world.Agree([&] {
    std::unordered_set<int64_t> finished;  // ids of the trajectories summed
    ChunkStream stream(spec, file);
    Progress progress("solve: pass 2 (normal equations)", file.total, "rows");
    Dataset carry;  // the last trajectory read, perhaps not complete
    std::unique_ptr<Dataset> chunk = stream.Next();
    while (chunk != nullptr || carry.size() > 0) {
      std::unique_ptr<Dataset> next;
      if (chunk != nullptr) {
        progress.Advance(chunk->size());
        next = stream.Next();
      }
      const Dataset batch =
          chunk != nullptr ? JoinRows(carry, *chunk) : std::move(carry);
      carry = Dataset();
      std::vector<TrajectoryRange> trajs = SplitTrajectories(batch);
      if (next != nullptr && next->path == batch.path) {
        // The batch's last trajectory may continue in the next chunk of
        // its shard.
        std::vector<int64_t> rows;
        for (int64_t r = trajs.back().begin; r < trajs.back().end; ++r)
          rows.push_back(r);
        carry = batch.Subset(rows);
        trajs.pop_back();
      }
      std::vector<TrajectoryRange> used;
      for (const TrajectoryRange& t : trajs) {
        if (!finished.insert(t.id).second) {
          ThrowInputError(batch.path, batch.LineOf(t.begin), 0,
                          "trajectory " + std::to_string(t.id) +
                              " continues after another trajectory: the rows "
                              "of one trajectory must be consecutive");
        }
        ++trajectories;
        if (t.size() < 2) {
          ++single;
          continue;
        }
        used.push_back(t);
        rows_total += t.size();
      }
      chunk = std::move(next);
      if (used.empty()) continue;
      const VectorXd values =
          IntegrateAlongTrajectories(batch, used, spec.integration);
      if (chosen.rkhs) {
        const WhitenedRows rows(std::make_unique<CentredTrajectoryRows>(
                                    &basis, &batch, &values, used),
                                white.transform);
        exact.Add(AccumulateNormalEquations(rows, spec.solver.threads));
      } else {
        const CentredTrajectoryRows rows(&basis, &batch, &values, used);
        exact.Add(AccumulateNormalEquations(rows, spec.solver.threads));
      }
      ++chunks;
    }
  });
  std::vector<double> counters = {
      static_cast<double>(trajectories), static_cast<double>(single),
      static_cast<double>(rows_total), static_cast<double>(chunks)};
  double reduction_bytes = 0.0;
  const NormalEquations sums = exact.ReduceToRoot(&counters, &reduction_bytes);
  trajectories = std::llround(counters[0]);
  single = std::llround(counters[1]);
  rows_total = std::llround(counters[2]);
  chunks = std::llround(counters[3]);
  const double pass2_seconds = SecondsSince(pass2_start);

  SolveResult result;
  world.Agree([&] {
    if (!root) return;
    if (sums.rows == 0) ThrowInputError(spec.data, "no equations to fit");
    const RidgeSolution solution = SolveRidge(sums, chosen.choice.ridge);
    if (!solution.ok) ThrowInputError(spec.data, solution.message);
    const VectorXd w =
        chosen.rkhs ? VectorXd(white.transform * solution.w) : solution.w;
    if (!w.allFinite()) {
      ThrowInputError(spec.data,
                      "the fit produced non-finite weights: the data do not "
                      "determine the model");
    }
    const double squared = SquaredResidual(sums, solution.w);
    const double rms = std::sqrt(squared / static_cast<double>(rows_total));
    const double relative = sums.yy > 0.0 ? squared / sums.yy : 0.0;

    std::string report = DescribeProcesses(file) + chosen.report;
    if (chosen.rkhs) report += white.Describe();
    char line[768];
    std::snprintf(
        line, sizeof(line),
        "streamed: %lld samples in %lld trajectories (%lld with a single "
        "sample left out), reservoir of %lld samples in %zu trajectories\n"
        "solver path: streaming_normal_equations (%s; offsets eliminated "
        "per trajectory)\n"
        "passes: 1 (validate + reservoir) %.2f s, centres and search %.2f s, "
        "2 (normal equations, %lld chunks) %.2f s\n"
        "training fit: RMS potential residual %.6e, relative squared "
        "residual %.6e over %lld samples\n",
        static_cast<long long>(file.total),
        static_cast<long long>(trajectories), static_cast<long long>(single),
        static_cast<long long>(sample.size()), sample_trajectories,
        StreamedReason().c_str(), file.seconds, choice_seconds,
        static_cast<long long>(chunks), pass2_seconds, rms, relative,
        static_cast<long long>(rows_total));
    report += line;
    if (world.size() > 1) {
      std::snprintf(line, sizeof(line),
                    "reduction: %.4g bytes per process (2 (K² + K + 1) + 6 "
                    "doubles)\n",
                    reduction_bytes);
      report += line;
    }

    result.converged = true;
    result.report = report;
    result.model.method = Method::kIntegrate;
    result.model.projection = ProjectionMode::kUnknown;
    result.model.model = std::make_shared<RbfPotential>(basis, w);
    result.model.hyperparameters =
        IntegrateHyperparameters(spec, fit_options, chosen);
    nlohmann::json& training = result.model.training;
    RecordStreamedTraining(file, &training);
    training["rows"] = rows_total;
    training["rms_residual"] = rms;
    training["relative_residual"] = relative;
    training["trajectories"] = trajectories;
    training["trajectories_left_out"] = single;
    training["fit_seconds"] = SecondsSince(start);
  });
  return result;
}

}  // namespace nullspace
