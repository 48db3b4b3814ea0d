#include "solvers/methods/component_fit.h"

#include <ceres/ceres.h>

#include <Eigen/Cholesky>
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>

#include "problems/rows/component_residual.h"
#include "problems/rows/ridge_cost.h"
#include "solvers/linalg/ceres_options.h"
#include "solvers/selection/hyperparameter_search.h"
#include "solvers/selection/rbf_centres.h"
#include <nullspace/base/error.h>

namespace nullspace {
namespace {

// Samples per Ceres residual block without a robust loss.
constexpr int64_t kBatch = 64;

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

// `search`: a candidate of the held-out search, fitted to a looser tolerance
// and at most kSearchIterations (ranking candidates needs no more).
constexpr int kSearchIterations = 25;

Trial FitFrom(const RowMatrix& features, const RowMatrix& u, RowMatrix w,
              double ridge, double epsilon, const SolverSpec& solver,
              bool search) {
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
  ceres::Solver::Options options = MakeSolverOptions(solver, shape);
  // A nonlinear problem: an ordinary first trust region, not the
  // Gauss–Newton step the linear fits use.
  options.initial_trust_region_radius = 1e4;
  options.function_tolerance = search ? 1e-8 : 1e-10;
  if (search) {
    options.max_num_iterations =
        std::min(options.max_num_iterations, kSearchIterations);
  }
  ceres::Solver::Summary summary;
  ceres::Solve(options, &problem, &summary);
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
  return {{"type", "rbf_policy"},
          {"normalised", true},
          {"centres", centres},
          {"width", width},
          {"regularization", regularization},
          {"centres_auto", centres_auto},
          {"width_auto", width_auto},
          {"regularization_auto", regularization_auto},
          {"length_scale", length_scale},
          {"validation_error", validation_error}};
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
  std::vector<double> widths, ridge_factors;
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

  std::string search;
  double best_error = std::numeric_limits<double>::infinity();
  double best_width = widths.front(), best_ridge = 0.0;
  const bool search_needed = widths.size() > 1 || fit.regularization_auto;
  for (const double width : widths) {
    const GaussianRbf basis(placed.centres, width);
    const RowMatrix features = NormalisedFeatureMatrix(basis, data.x);
    if (!search_needed) break;
    const RowMatrix f_train = Rows(features, train);
    const RowMatrix f_validation = Rows(features, validation);
    const double scale =
        f_train.squaredNorm() / (f_train.rows() * f_train.cols());
    std::vector<double> ridges;
    if (spec.model.regularization) {
      ridges = {*spec.model.regularization};
    } else {
      for (double f : options.ridge_factors) ridges.push_back(f * scale);
    }
    for (const double ridge : ridges) {
      const Trial trial =
          FitFrom(f_train, u_train, RidgeRegression(f_train, u_train, ridge),
                  ridge, epsilon, spec.solver, true);
      const double error =
          ComponentObjective(f_validation, u_validation, trial.w, epsilon) /
          validation_energy;
      char line[160];
      std::snprintf(line, sizeof line,
                    "    width %.4g, λ %.3g: held-out Σr²/Σ‖u‖² %.4e\n", width,
                    ridge, error);
      search += line;
      if (std::isfinite(error) && error < best_error) {
        best_error = error;
        best_width = width;
        best_ridge = ridge;
      }
    }
  }
  if (!search_needed) {
    best_ridge = *spec.model.regularization;
    best_error = std::numeric_limits<double>::quiet_NaN();
  } else if (!std::isfinite(best_error)) {
    ThrowInputError(data.path,
                    "component learning: no width and regularization gave a "
                    "finite held-out error (degenerate data)");
  }
  const GaussianRbf basis(placed.centres, best_width);
  const RowMatrix features = NormalisedFeatureMatrix(basis, data.x);
  const RowMatrix start = RidgeRegression(features, data.u, best_ridge);
  const Trial final_fit =
      FitFrom(features, data.u, start, best_ridge, epsilon, spec.solver, false);
  fit.width = best_width;
  fit.regularization = best_ridge;
  fit.validation_error = best_error;
  fit.initial_error =
      ComponentObjective(features, data.u, start, epsilon) / u_energy;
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
                "LM iterations%s\n",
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
                  "%.4e\n",
                  validation.size(), static_cast<long long>(s), best_error);
    fit.report += line + search;
  }
  return fit;
}

}  // namespace nullspace
