#include "solvers/methods/policy_streaming.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <memory>
#include <string>

#include "base/communicator.h"
#include "base/progress.h"
#include "base/stopwatch.h"
#include "datasets/training_checks.h"
#include "solvers/linalg/linear_least_squares.h"
#include "solvers/linalg/reduced_normal_equations.h"
#include "solvers/methods/policy_fit.h"
#include "solvers/methods/policy_residuals.h"
#include "solvers/selection/rbf_centres.h"
#include <nullspace/base/error.h>
#include <nullspace/models/rbf_policy.h>
#include <nullspace/solvers/selection/model_size_check.h>
#include <nullspace/solvers/streamed_file.h>

namespace nullspace {

using internal::AccumulateNormalEquations;
using internal::ChooseRbfPolicy;
using internal::Communicator;
using internal::HyperparameterChoice;
using internal::InconsistencyResiduals;
using internal::InconsistencyWeighting;
using internal::KnownProjectionResiduals;
using internal::KroneckerRows;
using internal::NormalEquations;
using internal::OrthogonalProjectionNote;
using internal::PolicyCentreCount;
using internal::PolicyFit;
using internal::PolicyFitOptions;
using internal::PolicyFitOptionsFromSpec;
using internal::PolicyResiduals;
using internal::Progress;
using internal::RbfPolicyChoice;
using internal::RbfPolicyRows;
using internal::ReducedNormalEquations;
using internal::RidgeSolution;
using internal::SecondsSince;
using internal::SolveRidge;
using internal::SquaredResidual;
using internal::World;

namespace {

// On rank 0: the solve of the reduced sums, the model and the report.
SolveResult PolicyResult(const ProblemSpec& spec,
                         const StreamingOptions& options,
                         const StreamedFile& file, bool known,
                         const RbfPolicyChoice& chosen,
                         const NormalEquations& sums, int64_t fitted,
                         int64_t left_out, int64_t chunks, double pass2_seconds,
                         double reduction_bytes, double seconds) {
  const Dataset& sample = file.sample;
  const int dim = file.dim;
  const HyperparameterChoice& choice = chosen.choice;
  const int k = static_cast<int>(chosen.centres.rows());
  const PolicyFitOptions fit_options = PolicyFitOptionsFromSpec(spec);
  if (sums.rows == 0) ThrowInputError(spec.data, "no equations to fit");
  const RidgeSolution solution = SolveRidge(sums, choice.ridge);
  if (!solution.ok) ThrowInputError(spec.data, solution.message);
  const double squared = SquaredResidual(sums, solution.w);
  const double rms = std::sqrt(squared / static_cast<double>(sums.rows));
  const double relative = sums.yy > 0.0 ? squared / sums.yy : 0.0;

  PolicyFit fit;  // for its Hyperparameters()
  fit.type = ModelType::kRbf;
  fit.normalised = fit_options.normalised;
  fit.loss = spec.solver.loss;
  fit.centres = k;
  fit.width = choice.width;
  fit.regularization = choice.ridge;
  fit.length_scale = chosen.length_scale;
  fit.centres_auto = !spec.model.centres.has_value();
  fit.width_auto = choice.width_searched;
  fit.regularization_auto = choice.ridge_searched;
  fit.validated = choice.validated;
  fit.validation_error = choice.validation_error;

  SolveResult result;
  result.converged = true;
  result.model.method = Method::kPolicy;
  result.model.projection =
      known ? ProjectionMode::kKnown : ProjectionMode::kUnknown;
  result.model.model = std::make_shared<RbfPolicy>(
      GaussianRbf(chosen.centres, choice.width),
      RowMatrix(Eigen::Map<const RowMatrix>(solution.w.data(), k, dim)),
      fit_options.normalised);
  result.model.hyperparameters = fit.Hyperparameters();
  nlohmann::json& training = result.model.training;
  RecordStreamedTraining(file, &training);
  training["fitted_samples"] = fitted;
  training["zero_actions_left_out"] = left_out;
  training["rows"] = sums.rows;
  training["rms_residual"] = rms;
  training["training_rms"] = rms;
  training["relative_residual"] = relative;
  training["fit_seconds"] = seconds;

  std::string report =
      std::string("method: policy, projection ") +
      (known ? "known (residual N a − u)" : "unknown (residual ûᵀa − ‖u‖)") +
      ", " + std::to_string(file.total) + " samples in " + spec.data + "\n";
  report += DescribeProcesses(file);
  if (!known) report += OrthogonalProjectionNote(sample);
  if (left_out > 0) {
    report += "  warning: " + std::to_string(left_out) +
              " samples have u = 0 (no direction) and were left out\n";
  }
  char line[512];
  std::snprintf(line, sizeof(line),
                "policy fit: rbf_policy, streamed (%lld rows per chunk, "
                "reservoir of %lld), %lld samples, %lld residual rows\n"
                "  centres: %d%s, length scale %.4g\n",
                static_cast<long long>(options.chunk_rows),
                static_cast<long long>(sample.size()),
                static_cast<long long>(fitted),
                static_cast<long long>(sums.rows), k,
                fit.centres_auto ? " (auto, k-means++ on the reservoir)"
                                 : " (k-means++ on the reservoir)",
                chosen.length_scale);
  report += line;
  std::string described = choice.Describe();
  for (size_t at = 0; at < described.size();) {  // indented by two spaces
    const size_t end = described.find('\n', at);
    report += "  " + described.substr(at, end - at) + "\n";
    if (end == std::string::npos) break;
    at = end + 1;
  }
  std::snprintf(
      line, sizeof(line),
      "  solver path: streaming_normal_equations (%s), %d weights\n"
      "  passes: 1 (validate + reservoir) %.2f s, centres %.2f s, search "
      "%.2f s, 2 (normal equations, %lld chunks) %.2f s\n"
      "  training RMS residual: %.4g (relative squared residual %.4e)\n",
      StreamedReason().c_str(), k * dim, file.seconds, chosen.centres_seconds,
      chosen.search_seconds, static_cast<long long>(chunks), pass2_seconds, rms,
      relative);
  report += line;
  if (World().size() > 1) {
    std::snprintf(line, sizeof(line),
                  "  reduction: %.4g bytes per process (2 (K² + K + 1) + 5 "
                  "doubles, K = %d)\n",
                  reduction_bytes, k * dim);
    report += line;
  }
  result.report = report;
  if (file.robot) RecordRobotProjection(spec, &result);
  return result;
}

}  // namespace

SolveResult SolvePolicyStreaming(const ProblemSpec& spec,
                                 const StreamingOptions& options) {
  const auto start = std::chrono::steady_clock::now();
  // On P processes (base/communicator.h) each reads its own shards; rank 0
  // places the centres, searches and solves.
  Communicator& world = World();
  const bool root = world.rank() == 0;
  StreamedFile file = ReadReservoir(spec, options);
  const Dataset& sample = file.sample;
  const int dim = file.dim;
  const PolicyFitOptions fit_options = PolicyFitOptionsFromSpec(spec);
  bool known = false;
  // The in-memory residuals (solvers/methods/policy_solver.cc), with the
  // inconsistency weights of all the data.
  auto residuals_of = [&](const Dataset& data) {
    return known ? KnownProjectionResiduals(data)
                 : InconsistencyResiduals(data, InconsistencyWeighting::kByNorm,
                                          file.largest_u);
  };
  RbfPolicyChoice chosen;
  world.Agree([&] {
    if (!root) return;
    known = ResolveStreamedProjection(
        spec, "every observation u is zero: the data cannot determine a policy",
        &file);
    const PolicyResiduals reservoir = residuals_of(sample);
    if (reservoir.size() == 0) {
      ThrowInputError(spec.data, "the reservoir sample has no u ≠ 0");
    }
    // Residual rows of all the data, for `centres: auto` (scaled up from the
    // sample when u = 0 rows are left out).
    const int64_t equations =
        known
            ? int64_t{dim} * file.total
            : std::max<int64_t>(
                  1, std::llround(static_cast<double>(file.total) /
                                  static_cast<double>(sample.size()) *
                                  static_cast<double>(reservoir.rows.rows())));
    CheckNormalEquationsFit(spec,
                            PolicyCentreCount(fit_options, equations, dim),
                            reservoir.size(), dim);
    chosen = ChooseRbfPolicy(reservoir, fit_options, equations);
  });
  UseProjection(&known, &file);
  BroadcastMatrix(&chosen.centres);
  if (world.size() > 1) {
    std::vector<double> shared = {chosen.choice.width};
    world.Broadcast(&shared);
    chosen.choice.width = shared[0];
  }
  const HyperparameterChoice& choice = chosen.choice;
  const int k = static_cast<int>(chosen.centres.rows());

  // Pass 2: every chunk's Kronecker normal equations, summed exactly; the
  // next chunk is parsed meanwhile.
  const auto pass2_start = std::chrono::steady_clock::now();
  ReducedNormalEquations exact(int64_t{k} * dim);
  int64_t left_out = 0, chunks = 0, fitted = 0;
  world.Agree([&] {
    ChunkStream stream(spec, file);
    Progress progress("solve: pass 2 (normal equations)", file.total, "rows");
    while (std::unique_ptr<Dataset> chunk = stream.Next()) {
      progress.Advance(chunk->size());
      const PolicyResiduals r = residuals_of(*chunk);
      left_out += r.left_out;
      if (r.size() == 0) continue;
      const std::unique_ptr<KroneckerRows> rows = RbfPolicyRows(
          r, chosen.centres, choice.width, fit_options.normalised);
      exact.Add(AccumulateNormalEquations(*rows, spec.solver.threads));
      fitted += r.size();
      ++chunks;
    }
  });
  std::vector<double> counters = {static_cast<double>(left_out),
                                  static_cast<double>(chunks),
                                  static_cast<double>(fitted)};
  double reduction_bytes = 0.0;
  const NormalEquations sums = exact.ReduceToRoot(&counters, &reduction_bytes);
  left_out = std::llround(counters[0]);
  chunks = std::llround(counters[1]);
  fitted = std::llround(counters[2]);
  const double pass2_seconds = SecondsSince(pass2_start);
  SolveResult result;
  world.Agree([&] {
    if (!root) return;
    result = PolicyResult(spec, options, file, known, chosen, sums, fitted,
                          left_out, chunks, pass2_seconds, reduction_bytes,
                          SecondsSince(start));
  });
  return result;
}

}  // namespace nullspace
