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
#include "solvers/linalg/blas.h"
#include "solvers/linalg/ceres_options.h"
#include "solvers/selection/rbf_centres.h"
#include <nullspace/base/error.h>
#include <nullspace/base/random.h>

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
  double cost = kInfinity;  // the fitted objective
};

// W = argmin (1/S)Σ‖Wᵀb_n − u_n‖² + λ‖W‖².
RowMatrix RidgeRegression(const RowMatrix& features, const ConstRowMatrixRef& u,
                          double ridge) {
  const int64_t s = features.rows();
  Eigen::MatrixXd normal = features.transpose() * features;
  normal.diagonal().array() += ridge * static_cast<double>(s) + 1e-14;
  return Eigen::LDLT<Eigen::MatrixXd>(normal).solve(features.transpose() * u);
}

// Σ r_n² of the component residual.
double ComponentObjective(const RowMatrix& features, const ConstRowMatrixRef& u,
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

// Iterations of a candidate of the search (ranking candidates needs no
// more: the chosen one is polished afterwards).
constexpr int kSearchIterations = 10;
// The final fit's iterations when it starts from the chosen candidate
// (fitted on the same samples, or on the search subsample).
constexpr int kPolishIterations = 30;
// Folds of the approximate cross-validation.
constexpr int kFolds = 10;
// At most this many samples (a fixed-seed random subset) take part in the
// search, so that its cost does not grow with the data; the final fit uses
// every sample.
constexpr int64_t kMaxSearchSamples = 2000;

// `search_iterations` > 0: a candidate of the search, at most that many
// iterations and a looser tolerance; 0: the final fit.
Trial FitFrom(const RowMatrix& features, const ConstRowMatrixRef& u,
              RowMatrix w, double ridge, double epsilon,
              const SolverSpec& solver, int search_iterations) {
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
  options.function_tolerance = search_iterations > 0 ? 1e-6 : 1e-10;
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
  trial.cost = 2.0 * summary.final_cost;  // Σr² + λS‖w‖² (robust: Σρ)
  return trial;
}

// The Gauss–Newton system of Σr² at w: JᵀJ (full, symmetric) and Jᵀr, with
// the residuals r; optionally the Jacobian itself (row n = b_nᵀ ⊗ g_nᵀ,
// g_n = ∂r_n/∂v, weights in w's row-major order). JᵀJ by the project's
// normal-equations block (solvers/linalg/blas.h: the AVX-512 rank-k kernel
// where the CPU has it), 512 rows at a time.
void GaussNewtonSystem(const RowMatrix& features, const ConstRowMatrixRef& u,
                       const RowMatrix& w, double epsilon, Eigen::MatrixXd* jtj,
                       Eigen::VectorXd* jtr, Eigen::VectorXd* r,
                       RowMatrix* jacobian_out) {
  const int64_t s = features.rows();
  const int k = static_cast<int>(features.cols());
  const int dim = static_cast<int>(u.cols());
  const int p = k * dim;
  const RowMatrix v = features * w;
  r->resize(s);
  jtj->setZero(p, p);
  jtr->setZero(p);
  constexpr int64_t kRows = 512;
  RowMatrix local;
  RowMatrix* jacobian = jacobian_out;
  if (jacobian != nullptr) {
    jacobian->resize(s, p);
  } else {
    local.resize(std::min(s, kRows), p);
  }
  Eigen::VectorXd g(dim);
  for (int64_t begin = 0; begin < s; begin += kRows) {
    const int64_t end = std::min(s, begin + kRows);
    RowMatrix& rows = jacobian != nullptr ? *jacobian : local;
    const int64_t offset =
        jacobian != nullptr ? 0 : begin;  // row of n − offset
    for (int64_t n = begin; n < end; ++n) {
      (*r)[n] = ComponentResidual(u.row(n).data(), v.row(n).data(), dim,
                                  epsilon * epsilon, g.data());
      double* row = rows.row(n - offset).data();
      for (int j = 0; j < k; ++j) {
        for (int d = 0; d < dim; ++d) row[j * dim + d] = features(n, j) * g[d];
      }
    }
    AddNormalEquationsBlock(rows.row(begin - offset).data(),
                            static_cast<int>(end - begin), p, p,
                            r->data() + begin, jtj->data(), p, jtr->data());
  }
  jtj->triangularView<Eigen::StrictlyUpper>() = jtj->transpose();
}

// Levenberg–Marquardt of our own for the unweighted objective
// Σr² + λS‖w‖² (no robust loss), with MATLAB's damping
//   (H + μ diag(H)) δ = −(Jᵀr + λS w),   H = JᵀJ + λS I,
// μ divided by 10 after an accepted step and multiplied by 10 after a
// rejected one. JᵀJ is formed from its Kronecker structure, J_n =
// b_nᵀ ⊗ (∂r/∂v)_nᵀ (GaussNewtonSystem). On the CCL toy
// Ceres' trust-region LM stalled on the wide widths (20 iterations left
// the held-out error 10–100× above this method's).
double ObjectiveWithRidge(const RowMatrix& features, const ConstRowMatrixRef& u,
                          const RowMatrix& w, double ridge, double epsilon) {
  return ComponentObjective(features, u, w, epsilon) +
         ridge * static_cast<double>(features.rows()) * w.squaredNorm();
}

Trial LevenbergMarquardt(const RowMatrix& features, const ConstRowMatrixRef& u,
                         RowMatrix w, double ridge, double epsilon,
                         int max_iterations, double tolerance) {
  const int64_t s = features.rows();
  const int k = static_cast<int>(features.cols());
  const int dim = static_cast<int>(u.cols());
  const int p = k * dim;
  const double prior = ridge * static_cast<double>(s);
  Trial trial;
  trial.converged = false;
  double cost = ObjectiveWithRidge(features, u, w, ridge, epsilon);
  double mu = 1e-3;
  Eigen::VectorXd r(s);
  Eigen::MatrixXd hessian(p, p);
  bool fresh = false;  // hessian/gradient belong to the current w
  Eigen::VectorXd gradient(p);
  int iteration = 0;
  for (; iteration < max_iterations; ++iteration) {
    if (!fresh) {
      Eigen::VectorXd jtr;
      GaussNewtonSystem(features, u, w, epsilon, &hessian, &jtr, &r, nullptr);
      gradient = jtr + prior * Eigen::Map<const Eigen::VectorXd>(w.data(), p);
      hessian.diagonal().array() += prior;
      fresh = true;
    }
    Eigen::MatrixXd damped = hessian;
    damped.diagonal() += mu * (hessian.diagonal().array() + 1e-12).matrix();
    const Eigen::LLT<Eigen::MatrixXd> llt(damped);
    RowMatrix trial_w = w;
    bool accepted = false;
    double trial_cost = kInfinity;
    if (llt.info() == Eigen::Success) {
      const Eigen::VectorXd step = llt.solve(-gradient);
      Eigen::Map<Eigen::VectorXd>(trial_w.data(), p) += step;
      trial_cost = ObjectiveWithRidge(features, u, trial_w, ridge, epsilon);
      accepted = std::isfinite(trial_cost) && trial_cost < cost;
    }
    if (accepted) {
      const bool done = cost - trial_cost < tolerance * cost;
      w = std::move(trial_w);
      cost = trial_cost;
      mu = std::max(mu / 10.0, 1e-12);
      fresh = false;
      if (done) {
        trial.converged = true;
        ++iteration;
        break;
      }
    } else {
      mu *= 10.0;
      if (mu > 1e12) {
        trial.converged = true;  // no descent left at this precision
        ++iteration;
        break;
      }
    }
  }
  trial.w = std::move(w);
  trial.iterations = iteration;
  trial.cost = cost;
  return trial;
}

// A candidate's or the final fit: our LM without a robust loss, Ceres'
// (FitFrom) with one. `search_iterations` > 0: a candidate of the search
// (at most that many iterations, looser tolerance); 0: the final fit.
Trial Fit(const RowMatrix& features, const ConstRowMatrixRef& u, RowMatrix w,
          double ridge, double epsilon, const SolverSpec& solver,
          int search_iterations) {
  if (solver.loss != LossKind::kNone) {
    return FitFrom(features, u, std::move(w), ridge, epsilon, solver,
                   search_iterations);
  }
  return search_iterations > 0
             ? LevenbergMarquardt(features, u, std::move(w), ridge, epsilon,
                                  search_iterations, 1e-6)
             : LevenbergMarquardt(features, u, std::move(w), ridge, epsilon,
                                  solver.max_iterations, 1e-10);
}

// P_v u row by row: the part of each command along its v (zero where v is).
RowMatrix ProjectOntoComponent(const RowMatrix& v, const ConstRowMatrixRef& u) {
  RowMatrix out(u.rows(), u.cols());
  for (int64_t n = 0; n < u.rows(); ++n) {
    const double vv = v.row(n).squaredNorm();
    if (vv > 0.0) {
      out.row(n) = (v.row(n).dot(u.row(n)) / vv) * v.row(n);
    } else {
      out.row(n).setZero();
    }
  }
  return out;
}

// Fold k of sample n: a fixed-seed random deal of the samples into `folds`
// nearly equal folds.
std::vector<int> FoldIds(int64_t samples, int folds, unsigned seed) {
  std::vector<int> ids(samples);
  for (int64_t n = 0; n < samples; ++n) ids[n] = static_cast<int>(n % folds);
  Random rng(seed);
  rng.Shuffle(&ids);
  return ids;
}

// Approximate k-fold cross-validation of a fit w (fitted on every sample of
// `features`, `u`) at ridge λ: for each fold f one Gauss–Newton step from w
// on the objective without that fold's samples,
//   w_f = w + (H − J_fᵀJ_f)⁻¹ J_fᵀ r_f,   H = JᵀJ + λS I,
// (at the optimum Jᵀr + λS w = 0, so −J_fᵀr_f is the fold-out gradient),
// then the fold's samples are scored with w_f by the same objective. Returns
// Σ_f Σ_{n∈f} r_n(w_f)², or +∞ when a fold's system is not definite. Every
// sample is held out once at the cost of one fit (instead of k).
double CrossValidatedObjective(const RowMatrix& features,
                               const ConstRowMatrixRef& u, const RowMatrix& w,
                               double ridge, double epsilon,
                               double score_epsilon,
                               const std::vector<int>& folds, int fold_count) {
  const int64_t s = features.rows();
  const int k = static_cast<int>(features.cols());
  const int dim = static_cast<int>(u.cols());
  const int p = k * dim;
  Eigen::MatrixXd full;
  Eigen::VectorXd jtr, r;
  RowMatrix jacobian;
  GaussNewtonSystem(features, u, w, epsilon, &full, &jtr, &r, &jacobian);
  full.diagonal().array() += ridge * static_cast<double>(s) + 1e-14;
  double total = 0.0;
  for (int f = 0; f < fold_count; ++f) {
    std::vector<int64_t> rows;
    for (int64_t n = 0; n < s; ++n)
      if (folds[n] == f) rows.push_back(n);
    if (rows.empty()) continue;
    Eigen::MatrixXd jf(static_cast<int64_t>(rows.size()), p);
    Eigen::VectorXd rf(jf.rows());
    for (size_t i = 0; i < rows.size(); ++i) {
      jf.row(i) = jacobian.row(rows[i]);
      rf[i] = r[rows[i]];
    }
    Eigen::MatrixXd out = full;
    out.selfadjointView<Eigen::Lower>().rankUpdate(jf.transpose(), -1.0);
    const Eigen::LLT<Eigen::MatrixXd, Eigen::Lower> llt(out);
    if (llt.info() != Eigen::Success) return kInfinity;
    const Eigen::VectorXd step = llt.solve(jf.transpose() * rf);
    RowMatrix wf = w;
    Eigen::Map<Eigen::VectorXd>(wf.data(), p) += step;
    for (int64_t n : rows) {
      const Eigen::RowVectorXd vn = features.row(n) * wf;
      const double rn =
          ComponentResidual(u.row(n).data(), vn.data(), dim,
                            score_epsilon * score_epsilon, nullptr);
      total += rn * rn;
    }
  }
  return total;
}

// The smoothed objective's trivial minimiser: v̂ = 0 makes every r_n = 0
// once ‖v̂_n‖ ≪ ε (a model too stiff for v shrinks there). A fit whose rms
// ‖v̂‖ is below the smoothing ε has collapsed and is not a component.
bool Collapsed(const RowMatrix& features, const RowMatrix& w, double epsilon) {
  return (features * w).squaredNorm() <
         epsilon * epsilon * static_cast<double>(features.rows());
}

RowMatrix Rows(const ConstRowMatrixRef& m, const std::vector<int64_t>& rows) {
  RowMatrix out(static_cast<int64_t>(rows.size()), m.cols());
  for (size_t i = 0; i < rows.size(); ++i) out.row(i) = m.row(rows[i]);
  return out;
}

}  // namespace

RowMatrix NormalisedFeatureMatrix(const GaussianRbf& basis,
                                  const ConstRowMatrixRef& x) {
  const RbfPolicy features(basis, RowMatrix::Zero(basis.size(), basis.dim()),
                           true);
  RowMatrix f(x.rows(), basis.size());
  for (int64_t n = 0; n < x.rows(); ++n) {
    features.Features(x.row(n).data(), f.row(n).data());
  }
  return f;
}

nlohmann::json ComponentFit::Hyperparameters() const {
  nlohmann::json out = SettingsJson();
  out["type"] = "rbf_policy";
  out["normalised"] = true;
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
  // The search's ε: kSearchSmoothing × the rms command. |r_n| has a kink
  // where v̂_n crosses zero (r = sign(ĉ)c − |ĉ| along the component's
  // line), and the null-space component does cross zero (the limit cycle's
  // v = N a vanishes on a curve): there Gauss–Newton crawls and stops in
  // minima whose zero curve is misplaced (CCL toy, limit cycle seed 11:
  // test nUPE 3.5e-3 after 1000 iterations at ε = 1e-9 max‖u‖, 3.4e-5
  // after 20 at 0.01 rms‖u‖). Smoothing changes only the residuals of
  // samples with ‖v̂‖ ≲ ε, which are at the noise level anyway.
  const double search_epsilon = std::max(
      epsilon, options.search_smoothing *
                   std::sqrt(data.u.squaredNorm() / static_cast<double>(s)));
  // The search's samples: all, or a fixed-seed subset of kMaxSearchSamples
  // (so its cost, and the automatic centre count, stop growing with S).
  std::vector<int64_t> search_rows;
  if (s > kMaxSearchSamples) {
    std::vector<int64_t> order(s);
    for (int64_t n = 0; n < s; ++n) order[n] = n;
    Random rng(spec.seed);
    rng.Shuffle(&order);
    search_rows.assign(order.begin(), order.begin() + kMaxSearchSamples);
    std::sort(search_rows.begin(), search_rows.end());
  }
  const bool subsampled = !search_rows.empty();
  const int64_t search_samples = subsampled ? kMaxSearchSamples : s;
  RbfCentresOptions centre_options;
  centre_options.centres = options.centres;
  const RbfCentres placed =
      PlaceRbfCentres(spec, data.x, search_samples, centre_options);
  const double u_energy = data.u.squaredNorm();

  ComponentFit fit;
  fit.centres = static_cast<int>(placed.centres.rows());
  fit.centres_auto = !spec.model.centres && !options.centres;
  fit.length_scale = placed.length_scale;
  std::vector<double> widths;  // descending
  if (spec.model.width) {
    widths = {*spec.model.width};
  } else {
    for (double f : options.width_factors)
      widths.push_back(f * placed.length_scale);
    std::sort(widths.begin(), widths.end(), std::greater<double>());
    fit.width_auto = true;
  }
  fit.regularization_auto = !spec.model.regularization;
  std::vector<double> ridges;  // as factors of the feature scale, descending
  if (spec.model.regularization) {
    ridges = {*spec.model.regularization};
  } else {
    ridges = options.ridge_factors;
    std::sort(ridges.begin(), ridges.end(), std::greater<double>());
  }

  // The search, on every search sample (no split): widths from the widest
  // down; at each width λ from the largest down. Each candidate is fitted
  // from two starts and keeps the one with the lower objective: the last
  // candidate of its width (a continuation; a width's first starts from the
  // ridge regression of u, as CCL) and the ridge regression of P_v̂ u, v̂ the
  // best candidate so far (the data's own component along the best
  // direction found: it escapes the poor local minima that the wide widths'
  // continuation falls into). Candidates are scored by the approximate
  // 10-fold cross-validation of the same objective (CrossValidatedObjective:
  // every sample held out once, no ground truth); the best is then polished
  // (or, on a subsample, refitted on every sample from its weights).
  const QuietCeresLogging quiet;
  const RowMatrix x_search =
      subsampled ? Rows(data.x, search_rows) : RowMatrix(data.x);
  const RowMatrix u_search =
      subsampled ? Rows(data.u, search_rows) : RowMatrix(data.u);
  const double search_energy = std::max(u_search.squaredNorm(), 1e-300);
  const std::vector<int> folds = FoldIds(search_samples, kFolds, spec.seed);
  std::string search;
  Candidate best;
  RowMatrix best_v;  // v̂ of the best candidate at the search samples
  int search_iterations = 0, widths_tried = 0, since_best = 0;
  const bool search_needed = widths.size() > 1 || fit.regularization_auto;
  if (search_needed) {
    for (const double width : widths) {
      const GaussianRbf basis(placed.centres, width);
      const RowMatrix features = NormalisedFeatureMatrix(basis, x_search);
      const double scale =
          features.squaredNorm() / (features.rows() * features.cols());
      ++widths_tried;
      bool improved = false;
      RowMatrix w;
      for (size_t r = 0; r < ridges.size(); ++r) {
        const double ridge =
            spec.model.regularization ? ridges[r] : ridges[r] * scale;
        std::vector<RowMatrix> starts;
        starts.push_back(r == 0 || w.size() == 0
                             ? RidgeRegression(features, u_search, ridge)
                             : w);
        if (best_v.size() > 0) {
          starts.push_back(RidgeRegression(
              features, ProjectOntoComponent(best_v, u_search), ridge));
        }
        Trial chosen;
        for (RowMatrix& start : starts) {
          Trial trial = Fit(features, u_search, std::move(start), ridge,
                            search_epsilon, spec.solver, kSearchIterations);
          search_iterations += trial.iterations;
          if (!trial.w.allFinite() ||
              Collapsed(features, trial.w, search_epsilon)) {
            continue;
          }
          if (trial.cost < chosen.cost) chosen = std::move(trial);
        }
        Candidate c;
        c.width = width;
        c.ridge = ridge;
        c.iterations = chosen.iterations;
        if (chosen.w.size() > 0) {
          c.error = CrossValidatedObjective(features, u_search, chosen.w, ridge,
                                            search_epsilon, search_epsilon,
                                            folds, kFolds) /
                    search_energy;
          w = chosen.w;
        }
        if (!std::isfinite(c.error)) c.error = kInfinity;
        char line[200];
        std::snprintf(line, sizeof line,
                      "    width %.4g, λ %.3g: cross-validated Σr²/Σ‖u‖² "
                      "%.4e (%d iterations)\n",
                      c.width, c.ridge, c.error, c.iterations);
        search += line;
        // Ties keep the earlier: the wider width, the larger λ.
        if (c.error < best.error) {
          best_v = features * chosen.w;
          c.w = std::move(chosen.w);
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
  RowMatrix start = best.w;
  if (start.size() == 0) {  // nothing searched: the smoothed fit first
    start = Fit(features, data.u, ridge_start, best_ridge, search_epsilon,
                spec.solver, kPolishIterations)
                .w;
  }
  SolverSpec final_solver = spec.solver;
  if (best.w.size() > 0) {  // a polish (or, subsampled, a refit from near)
    final_solver.max_iterations =
        std::min(final_solver.max_iterations, kPolishIterations);
  }
  const Trial final_fit =
      Fit(features, data.u, start, best_ridge, epsilon, final_solver, 0);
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
                  "  %d-fold cross-validated Σr²/Σ‖u‖² of the choice: %.4e "
                  "(search on %lld of %lld samples, %d of %zu widths tried, "
                  "%d LM iterations)\n",
                  kFolds, best_error, static_cast<long long>(search_samples),
                  static_cast<long long>(s), widths_tried, widths.size(),
                  search_iterations);
    fit.report += line + search;
  }
  return fit;
}

}  // namespace nullspace::internal
