#include "solvers/methods/component_fit.h"

#include <ceres/ceres.h>

#include <Eigen/Cholesky>
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <functional>
#include <limits>

#include "problems/rows/component_residual.h"
#include "problems/rows/ridge_cost.h"
#include "solvers/linalg/ceres_options.h"
#include "solvers/selection/hyperparameter_search.h"
#include "solvers/selection/rbf_centres.h"
#include <nullspace/base/error.h>

namespace nullspace::internal {
namespace {

// Samples per Ceres residual block without a robust loss.
constexpr int64_t kBatch = 64;

constexpr double kInfinity = std::numeric_limits<double>::infinity();

// One width/λ pair of the held-out search.
struct Candidate {
  double width = 0.0, ridge = 0.0, error = kInfinity;
  int iterations = 0;
  RowMatrix w;  // fitted on the training part
};

struct Trial {
  RowMatrix w;
  int iterations = 0;
  bool converged = true;
};

// W = argmin (1/S)Σ‖Wᵀb_n − u_n‖² + λ‖W‖².
RowMatrix RidgeRegression(const RowMatrix& features, const RowMatrix& u,
                          double ridge) {
  const int64_t s = features.rows();
  Eigen::MatrixXd normal = features.transpose() * features;
  normal.diagonal().array() += ridge * static_cast<double>(s) + 1e-14;
  return Eigen::LDLT<Eigen::MatrixXd>(normal).solve(features.transpose() * u);
}

// Σ r_n² of the component residual.
double ComponentObjective(const RowMatrix& features, const RowMatrix& u,
                          const RowMatrix& w, double epsilon) {
  const RowMatrix v = features * w;
  double sum = 0.0;
  for (int64_t n = 0; n < u.rows(); ++n) {
    const double r = ComponentResidual(u.row(n).data(), v.row(n).data(),
                                       static_cast<int>(u.cols()),
                                       epsilon * epsilon, nullptr);
    sum += r * r;
  }
  return sum;
}

// Iterations of a candidate of the held-out search (ranking candidates
// needs no more: the final fit, started from the choice, finishes the job);
// a width's first fit starts from the ridge regression and gets more.
constexpr int kSearchIterations = 15;
constexpr int kFirstSearchIterations = 30;

// `search_iterations` > 0: a candidate of the search, at most that many
// iterations and a looser tolerance; 0: the final fit.
Trial FitFrom(const RowMatrix& features, const RowMatrix& u, RowMatrix w,
              double ridge, double epsilon, const SolverSpec& solver,
              int search_iterations) {
  const int64_t s = features.rows();
  const int p = static_cast<int>(w.size());
  ceres::Problem::Options problem_options;
  problem_options.cost_function_ownership = ceres::TAKE_OWNERSHIP;
  problem_options.loss_function_ownership = ceres::TAKE_OWNERSHIP;
  ceres::Problem problem(problem_options);
  const bool robust = solver.loss != LossKind::kNone;
  const int64_t batch = robust ? 1 : kBatch;
  for (int64_t begin = 0; begin < s; begin += batch) {
    problem.AddResidualBlock(
        new ComponentCost(features, u, begin, std::min(s, begin + batch),
                          epsilon),
        robust ? MakeLoss(solver) : nullptr, w.data());
  }
  if (ridge > 0.0) {
    problem.AddResidualBlock(
        new RidgeCost(p, std::sqrt(ridge * static_cast<double>(s))), nullptr,
        w.data());
  }
  ProblemShape shape{s, p, false};
  ceres::Solver::Options options = MakeNonlinearSolverOptions(solver, shape);
  options.function_tolerance = search_iterations > 0 ? 1e-8 : 1e-10;
  if (search_iterations > 0) {
    options.max_num_iterations =
        std::min(options.max_num_iterations, search_iterations);
  }
  ceres::Solver::Summary summary;
  ceres::Solve(options, &problem, &summary);  // glog: QuietCeresLogging
  Trial trial;
  trial.w = std::move(w);
  trial.iterations = static_cast<int>(summary.iterations.size());
  trial.converged = summary.termination_type == ceres::CONVERGENCE;
  return trial;
}

RowMatrix Rows(const RowMatrix& m, const std::vector<int64_t>& rows) {
  RowMatrix out(static_cast<int64_t>(rows.size()), m.cols());
  for (size_t i = 0; i < rows.size(); ++i) out.row(i) = m.row(rows[i]);
  return out;
}

}  // namespace

RowMatrix NormalisedFeatureMatrix(const GaussianRbf& basis,
                                  const RowMatrix& x) {
  const RbfPolicy features(basis, RowMatrix::Zero(basis.size(), basis.dim()),
                           true);
  RowMatrix f(x.rows(), basis.size());
  for (int64_t n = 0; n < x.rows(); ++n) {
    features.Features(x.row(n).data(), f.row(n).data());
  }
  return f;
}

nlohmann::json ComponentFit::Hyperparameters() const {
  nlohmann::json out = {{"type", "rbf_policy"},
                        {"normalised", true},
                        {"centres", centres},
                        {"width", width},
                        {"regularization", regularization},
                        {"centres_auto", centres_auto},
                        {"width_auto", width_auto},
                        {"regularization_auto", regularization_auto},
                        {"length_scale", length_scale}};
  // No held-out error when the width and λ were both given (nothing searched).
  if (std::isfinite(validation_error)) {
    out["validation_error"] = validation_error;
  }
  return out;
}

ComponentFit FitComponent(const ProblemSpec& spec, const Dataset& data,
                          const ComponentFitOptions& options) {
  const int64_t s = data.size();
  if (s < 2) {
    ThrowInputError(data.path, "component learning needs at least 2 samples");
  }
  const double largest = data.u.rowwise().norm().maxCoeff();
  if (!(largest > 0.0)) {
    ThrowInputError(data.path,
                    "every raw command u is zero: there is no null-space "
                    "component to learn");
  }
  // ε of the residual's smoothing: far below any command worth fitting.
  const double epsilon = 1e-9 * largest;
  RbfCentresOptions centre_options;
  centre_options.centres = options.centres;
  const RbfCentres placed = PlaceRbfCentres(spec, data.x, s, centre_options);
  const double u_energy = data.u.squaredNorm();

  ComponentFit fit;
  fit.centres = static_cast<int>(placed.centres.rows());
  fit.centres_auto = !spec.model.centres && !options.centres;
  fit.length_scale = placed.length_scale;
  std::vector<double> widths;
  if (spec.model.width) {
    widths = {*spec.model.width};
  } else {
    for (double f : options.width_factors)
      widths.push_back(f * placed.length_scale);
    fit.width_auto = true;
  }
  fit.regularization_auto = !spec.model.regularization;

  // Held-out split (same helper as the linear fits' search).
  const std::vector<char> held =
      HeldOutMask(s, options.validation_fraction, spec.seed);
  std::vector<int64_t> train, validation;
  for (int64_t n = 0; n < s; ++n) (held[n] ? validation : train).push_back(n);
  const RowMatrix u_train = Rows(data.u, train);
  const RowMatrix u_validation = Rows(data.u, validation);
  const double validation_energy = std::max(u_validation.squaredNorm(), 1e-300);

  std::vector<double> ridges;  // as factors of the feature scale, descending
  if (spec.model.regularization) {
    ridges = {*spec.model.regularization};
  } else {
    ridges = options.ridge_factors;
    std::sort(ridges.begin(), ridges.end(), std::greater<double>());
  }
  // The search: widths from the widest down; at each width λ from the
  // largest down, the first fit started from the ridge regression of u and
  // each later one from the last (a continuation: the smoother fit is close
  // to the next, which then needs few iterations). Chaining the widths too
  // (the last width's v̂ regressed onto the new features) was tried and
  // kept the limit-cycle toy in the wide widths' poor local minimum
  // (held-out 7e-3 where a fresh start reaches 2e-5).
  const QuietCeresLogging quiet;
  std::string search;
  Candidate best;
  int search_iterations = 0, widths_tried = 0, since_best = 0;
  const bool search_needed = widths.size() > 1 || fit.regularization_auto;
  if (search_needed) {
    const RowMatrix x_train = Rows(data.x, train);
    const RowMatrix x_validation = Rows(data.x, validation);
    for (int index = static_cast<int>(widths.size()) - 1; index >= 0; --index) {
      const double width = widths[index];
      const GaussianRbf basis(placed.centres, width);
      const RowMatrix f_train = NormalisedFeatureMatrix(basis, x_train);
      const RowMatrix f_validation =
          NormalisedFeatureMatrix(basis, x_validation);
      const double scale =
          f_train.squaredNorm() / (f_train.rows() * f_train.cols());
      ++widths_tried;
      bool improved = false;
      RowMatrix w;
      for (size_t r = 0; r < ridges.size(); ++r) {
        const double ridge =
            spec.model.regularization ? ridges[r] : ridges[r] * scale;
        const bool first = r == 0;
        if (first) w = RidgeRegression(f_train, u_train, ridge);
        Trial trial =
            FitFrom(f_train, u_train, w, ridge, epsilon, spec.solver,
                    first ? kFirstSearchIterations : kSearchIterations);
        Candidate c;
        c.width = width;
        c.ridge = ridge;
        c.iterations = trial.iterations;
        c.error =
            ComponentObjective(f_validation, u_validation, trial.w, epsilon) /
            validation_energy;
        if (!std::isfinite(c.error)) c.error = kInfinity;
        if (trial.w.allFinite()) w = trial.w;
        char line[200];
        std::snprintf(line, sizeof line,
                      "    width %.4g, λ %.3g: held-out Σr²/Σ‖u‖² %.4e (%d "
                      "iterations)\n",
                      c.width, c.ridge, c.error, c.iterations);
        search += line;
        search_iterations += c.iterations;
        // Ties keep the earlier: the wider width, the larger λ.
        if (c.error < best.error) {
          c.w = std::move(trial.w);
          best = std::move(c);
          improved = true;
        }
      }
      since_best = improved ? 0 : since_best + 1;
      if (since_best >= options.width_patience) break;
    }
    if (!std::isfinite(best.error)) {
      ThrowInputError(data.path,
                      "component learning: no width and regularization gave "
                      "a finite held-out error (degenerate data)");
    }
  } else {
    best.width = widths.front();
    best.ridge = *spec.model.regularization;
    best.error = std::numeric_limits<double>::quiet_NaN();
  }
  const double best_width = best.width, best_ridge = best.ridge,
               best_error = best.error;
  const GaussianRbf basis(placed.centres, best_width);
  const RowMatrix features = NormalisedFeatureMatrix(basis, data.x);
  const RowMatrix ridge_start = RidgeRegression(features, data.u, best_ridge);
  // The final fit on every sample starts from the chosen candidate's weights
  // (fitted on 80 % of them: a few iterations finish it).
  const RowMatrix& start = best.w.size() > 0 ? best.w : ridge_start;
  const Trial final_fit =
      FitFrom(features, data.u, start, best_ridge, epsilon, spec.solver, 0);
  fit.width = best_width;
  fit.regularization = best_ridge;
  fit.validation_error = best_error;
  fit.initial_error =
      ComponentObjective(features, data.u, ridge_start, epsilon) / u_energy;
  fit.training_error =
      ComponentObjective(features, data.u, final_fit.w, epsilon) / u_energy;
  fit.iterations = final_fit.iterations;
  fit.converged = final_fit.converged;
  fit.model = std::make_shared<RbfPolicy>(basis, final_fit.w, true);
  if (!final_fit.w.allFinite()) {
    ThrowInputError(data.path,
                    "component learning diverged (non-finite weights)");
  }
  char line[400];
  std::snprintf(line, sizeof line,
                "  component fit: %d centres (%s), width %.4g%s, λ %.3g%s, "
                "loss %s\n"
                "  Σr²/Σ‖u‖²: ridge-regression start %.4e → %.4e after %d "
                "LM iterations on every sample%s\n",
                fit.centres, placed.source.c_str(), fit.width,
                fit.width_auto ? " (auto)" : "", fit.regularization,
                fit.regularization_auto ? " (auto)" : "",
                ToString(spec.solver.loss), fit.initial_error,
                fit.training_error, fit.iterations,
                fit.converged ? "" : " (stopped before converging)");
  fit.report = line;
  if (search_needed) {
    std::snprintf(line, sizeof line,
                  "  held-out (%zu of %lld samples) Σr²/Σ‖u‖² of the choice: "
                  "%.4e (%d of %zu widths tried, %d LM iterations; the "
                  "final fit starts from the choice's weights)\n",
                  validation.size(), static_cast<long long>(s), best_error,
                  widths_tried, widths.size(), search_iterations);
    fit.report += line + search;
  }
  return fit;
}

}  // namespace nullspace::internal
