#include "solvers/methods/potential_solver.h"

#include <glog/logging.h>

#include <chrono>
#include <cmath>
#include <cstdio>
#include <future>
#include <memory>
#include <optional>

#include "base/parallel_for.h"
#include "base/stopwatch.h"
#include "problems/rows/potential_rows.h"
#include "problems/rows/projection_factors.h"
#include "problems/rows/weighted_rows.h"
#include "problems/rows/whitened_rows.h"
#include "solvers/linalg/linear_fit_report.h"
#include "solvers/linalg/linear_least_squares.h"
#include "solvers/methods/method_solvers.h"
#include "solvers/methods/rbf_hyperparameters.h"
#include "solvers/selection/rkhs_penalty.h"
#include "solvers/selection/solver_path.h"
#include <nullspace/base/error.h>
#include <nullspace/models/rbf_potential.h>

namespace nullspace::internal {

SolveResult FitPotential(const ProblemSpec& spec, const Dataset& data,
                         ProjectionMode projection,
                         const RbfFitOptions& options) {
  CHECK(projection != ProjectionMode::kAuto);
  const bool known = projection == ProjectionMode::kKnown;
  if (!data.has_u()) ThrowInputError(data.path, "no action columns u1…uD");
  if (known && !data.has_projection()) {
    ThrowInputError(data.path, "'projection: known' needs the N columns");
  }
  if (spec.model.type != ModelType::kRbf) {
    ThrowInputError(spec.path,
                    "method 'potential' supports model type 'rbf' only");
  }
  std::string report;
  char line[512];
  std::snprintf(line, sizeof(line),
                "method: potential, projection %s, %lld samples, D = %d\n",
                known ? "known" : "unknown",
                static_cast<long long>(data.size()), data.dim);
  report += line;

  // Which samples take part, and how many equations they give.
  int64_t left_out = 0;
  std::vector<int64_t> samples = SamplesWithAction(data, &left_out);
  int64_t equations = 0;
  if (known) {
    // Every sample counts in the known residual (u = 0 still says N∇φ = 0);
    // rank(N_n) = trace(N_n) for a projection.
    samples.clear();
    double traces = 0.0;
    for (int64_t n = 0; n < data.size(); ++n)
      traces += data.Projection(n).trace();
    equations = std::max<int64_t>(1, std::llround(traces));
    left_out = 0;
  } else {
    equations = static_cast<int64_t>(samples.size());
    std::snprintf(line, sizeof(line),
                  "samples with u = 0 left out: %lld (no direction)\n",
                  static_cast<long long>(left_out));
    report += line;
    report += OrthogonalProjectionNote(data);
  }

  // Centres over the states that take part.
  RowMatrix taking_part;  // the unknown residual's samples only
  if (!known) {
    taking_part.resize(static_cast<int64_t>(samples.size()), data.dim);
    for (size_t i = 0; i < samples.size(); ++i)
      taking_part.row(i) = data.x.row(samples[i]);
  }
  const ConstRowMatrixRef points =
      known ? ConstRowMatrixRef(data.x) : ConstRowMatrixRef(taking_part);
  const auto centres_start = std::chrono::steady_clock::now();
  // Known projections in rank(N_n) rows each
  // (problems/rows/projection_factors.h; least squares only), factored while
  // the centres are placed: k-means' serial steps leave a core free.
  std::future<ProjectionFactors> factoring;
  if (known && spec.solver.loss == LossKind::kNone) {
    factoring = std::async(OverlapLaunch(spec.solver.threads), [&data, &spec] {
      return FactorProjections(data, spec.solver.threads);
    });
  }
  const RbfCentres centres =
      PlaceRbfCentres(spec, points, equations, options.centres);
  report += centres.Describe();

  // The penalty: λ‖φ‖²_H (solvers/selection/rkhs_penalty.h) unless the problem
  // is too large to whiten its rows, or has no penalty at all (λ fixed at 0,
  // which must recover exact weights, so nothing is truncated).
  const int k = static_cast<int>(centres.centres.rows());
  const bool rkhs = UseRkhsPenalty(spec.model, equations, k);
  // (`samples` is empty for the known residual: every sample counts.)
  std::optional<ProjectionFactors> factors;
  if (factoring.valid()) factors = factoring.get();
  const ProjectionFactors* factors_used = factors ? &*factors : nullptr;
  auto make_rows =
      [&](const GaussianRbf* basis) -> std::unique_ptr<LinearRows> {
    return InPenaltyCoordinates(
        MakePotentialRows(basis, &data, known, samples, 0.0, factors_used),
        *basis, rkhs);
  };
  report += DescribePenalty(rkhs);
  const auto search_start = std::chrono::steady_clock::now();
  // The search builds one basis per width; it must outlive the rows.
  std::vector<std::unique_ptr<GaussianRbf>> bases;
  HyperparameterSearchOptions search = options.search;
  search.seed = spec.seed;
  search.threads = spec.solver.threads;
  // Bounded by rows per weight (solvers/selection/solver_path.h, issue 6).
  search.max_samples =
      SearchSampleBudget(search.max_samples, known ? data.dim : 1,
                         static_cast<int>(centres.centres.rows()));
  if (search.groups.empty() && data.has_traj()) {
    // Hold out whole trajectories.
    if (known) {
      search.groups = data.traj;
    } else {
      for (int64_t n : samples) search.groups.push_back(data.traj[n]);
    }
  }
  // With a robust loss this least-squares search only gives the fit at
  // which outliers are weighed (below). Its held-out error, dominated by the
  // outliers, favours ever smoother fits, which hide them: it stays on the
  // grid (measured: seed sinusoid, unknown projection, 5% outliers: test
  // nUPE 0.47 with wider widths here, 0.12 without).
  HyperparameterSearchOptions first_search = search;
  if (spec.solver.loss != LossKind::kNone) first_search.wider_widths = 0;
  HyperparameterChoice choice = SearchHyperparameters(
      [&](double width) {
        bases.push_back(std::make_unique<GaussianRbf>(centres.centres, width));
        return make_rows(bases.back().get());
      },
      centres.length_scale, spec.model.width, spec.model.regularization,
      first_search, data.path);
  bases.clear();
  report += choice.Describe();
  // A searched ridge was chosen against normalised robust weights; the
  // robust objective's data term carries their true size.
  double robust_ridge_factor = 1.0;
  if (spec.solver.loss != LossKind::kNone &&
      (choice.width_searched || choice.ridge_searched)) {
    // A robust loss: search again with the loss' reweighting at the
    // least-squares fit, so that outliers steer neither the fit nor the
    // validation error.
    const GaussianRbf first_basis(centres.centres, choice.width);
    const std::unique_ptr<LinearRows> first_rows = make_rows(&first_basis);
    const RidgeSolution first =
        SolveRidge(AccumulateNormalEquations(*first_rows, spec.solver.threads),
                   choice.ridge);
    if (first.ok) {
      const std::vector<double> weights = RobustSampleWeights(
          *first_rows, first.w, spec.solver, &robust_ridge_factor);
      try {
        choice = SearchHyperparameters(
            [&](double width) -> std::unique_ptr<LinearRows> {
              bases.push_back(
                  std::make_unique<GaussianRbf>(centres.centres, width));
              return std::make_unique<WeightedRows>(
                  make_rows(bases.back().get()), weights);
            },
            centres.length_scale, spec.model.width, spec.model.regularization,
            search, data.path);
        report += "robust search (" + std::string(ToString(spec.solver.loss)) +
                  " weights at the least-squares fit): " + choice.Describe();
      } catch (const InputError& e) {
        robust_ridge_factor = 1.0;
        report += std::string("robust search failed (") + e.what() +
                  "); keeping the least-squares choice\n";
      }
      bases.clear();
    }
  }

  const auto fit_start = std::chrono::steady_clock::now();
  const GaussianRbf basis(centres.centres, choice.width);
  // The path (normal equations, Ceres sparse or dense) is chosen by size,
  // sparsity and loss (solvers/selection/solver_path.h).
  const double final_ridge =
      choice.ridge_searched ? choice.ridge * robust_ridge_factor : choice.ridge;
  FinalLinearFit fit;
  if (rkhs) {
    const RkhsWhitening white = WhitenRbfBasis(basis);
    const WhitenedRows rows(
        MakePotentialRows(&basis, &data, known, samples, 0.0, factors_used),
        white.transform);
    fit = FitLinearRowsFinal(rows, final_ridge, spec.solver, data.path,
                             options.ceres_from_zero);
    fit.w = white.transform * fit.w;
    fit.report = white.Describe() + fit.report;
    fit.training["whitened_directions"] = white.kept;
    fit.training["kernel_condition"] = white.condition;
  } else if (options.ceres_from_zero) {
    const std::unique_ptr<LinearRows> rows = make_rows(&basis);
    fit = FitLinearRowsFinal(*rows, final_ridge, spec.solver, data.path,
                             options.ceres_from_zero);
  } else {
    fit = FitPotentialWeights(basis, data, known, samples, final_ridge,
                              spec.solver, data.path, factors_used);
  }
  report += fit.report;

  const auto fit_end = std::chrono::steady_clock::now();
  {
    std::snprintf(line, sizeof(line),
                  "time: centres %.3f s, hyper-parameter search %.3f s, final "
                  "fit %.3f s\n",
                  SecondsBetween(centres_start, search_start),
                  SecondsBetween(search_start, fit_start),
                  SecondsBetween(fit_start, fit_end));
    report += line;
  }
  SolveResult result;
  result.converged = fit.converged;
  result.report = report;
  result.model.method = Method::kPotential;
  result.model.projection =
      known ? ProjectionMode::kKnown : ProjectionMode::kUnknown;
  result.model.model = std::make_shared<RbfPotential>(basis, fit.w);
  result.model.hyperparameters = RbfHyperparameters(
      spec, choice, centres,
      /*centres_auto=*/!options.centres.centres && !spec.model.centres, rkhs);
  result.model.training = fit.training;
  result.model.training["samples"] = data.size();
  result.model.training["samples_left_out"] = left_out;
  return result;
}

SolveResult SolvePotential(const ProblemSpec& spec, const Dataset& data,
                           ProjectionMode projection) {
  return FitPotential(spec, data, projection, RbfFitOptions());
}

}  // namespace nullspace::internal
