#include "solvers/selection/solver_path.h"

#include <ceres/ceres.h>
#include <glog/logging.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <numeric>

#include "base/stopwatch.h"
#include "problems/rows/block_sparse_cost.h"
#include "problems/rows/ridge_cost.h"
#include "problems/rows/truncated_rbf_rows.h"
#include "solvers/linalg/ceres_linear_fit.h"
#include "solvers/linalg/ceres_options.h"
#include "solvers/linalg/linear_fit_report.h"
#include "solvers/linalg/linear_least_squares.h"
#include "solvers/linalg/sparse_normal_equations.h"
#include <nullspace/base/error.h>

namespace nullspace::internal {
namespace {

constexpr int kBlockSize = 8;
constexpr int kBatchRows = 256;

void Bisect(const RowMatrix& centres, std::vector<int>::iterator begin,
            std::vector<int>::iterator end) {
  if (end - begin <= kBlockSize) return;
  const int dim = static_cast<int>(centres.cols());
  int widest = 0;
  double widest_range = -1.0;
  for (int d = 0; d < dim; ++d) {
    double lo = centres(*begin, d), hi = lo;
    for (auto it = begin; it != end; ++it) {
      lo = std::min(lo, centres(*it, d));
      hi = std::max(hi, centres(*it, d));
    }
    if (hi - lo > widest_range) {
      widest_range = hi - lo;
      widest = d;
    }
  }
  const auto middle = begin + (end - begin) / 2;
  std::nth_element(begin, middle, end, [&](int a, int b) {
    return centres(a, widest) < centres(b, widest);
  });
  Bisect(centres, begin, middle);
  Bisect(centres, middle, end);
}

}  // namespace

int64_t SearchSampleBudget(int64_t max_samples, int rows_per_sample,
                           int parameters) {
  const int64_t by_rows = std::max<int64_t>(
      2000, int64_t{250} * parameters / std::max(rows_per_sample, 1));
  return max_samples > 0 ? std::min(max_samples, by_rows) : by_rows;
}

std::vector<int> SpatialOrder(const RowMatrix& centres) {
  std::vector<int> order(centres.rows());
  std::iota(order.begin(), order.end(), 0);
  Bisect(centres, order.begin(), order.end());
  return order;
}

FinalLinearFit FitPotentialWeights(const GaussianRbf& basis,
                                   const Dataset& data, bool known,
                                   const std::vector<int64_t>& samples,
                                   double ridge, const SolverSpec& solver,
                                   const std::string& path,
                                   const ProjectionFactors* factors) {
  const auto start = std::chrono::steady_clock::now();
  const int p = basis.size();
  const std::vector<int> order = SpatialOrder(basis.centres());
  RowMatrix ordered_centres(p, basis.dim());
  for (int i = 0; i < p; ++i)
    ordered_centres.row(i) = basis.centres().row(order[i]);
  const GaussianRbf ordered(ordered_centres, basis.width());
  // Shorter equivalent rows are only for least squares (a robust loss
  // sees each sample's whole squared residual).
  const TruncatedPotentialRows rows(
      &ordered, &data, known, known ? std::vector<int64_t>{} : samples,
      kRbfCutoff, 0.0, solver.loss == LossKind::kNone ? factors : nullptr);
  const double near_fraction = rows.NearFraction();
  const int64_t total_rows = rows.num_samples() * rows.max_rows();
  const SolverPathChoice choice =
      ChooseSolverPath(solver, total_rows, p, near_fraction, path);

  FinalLinearFit fit;
  char line[512];
  NormalEquations sums(p);
  SparseAccumulationStats stats;
  AccumulateSparseNormalEquations(rows, solver.threads, &sums, &stats,
                                  kBatchRows);
  const double accumulate_seconds = SecondsSince(start);
  if (sums.rows == 0) ThrowInputError(path, "no equations to fit");
  RidgeSolution least_squares = SolveRidge(sums, ridge);
  if (!least_squares.ok && solver.loss != LossKind::kNone) {
    // Only a starting point / fallback for the robust fit (as
    // FitLinearRowsFinal): regularise it enough to exist.
    const double floor =
        1e-12 * sums.lhs.trace() / (static_cast<double>(p) * sums.rows);
    if (floor > ridge) least_squares = SolveRidge(sums, floor);
  }
  const double solve_seconds = SecondsSince(start) - accumulate_seconds;
  std::snprintf(line, sizeof(line),
                "solver path: %s (%s)\n"
                "truncated RBF: radius %.4g (cut-off %.0e), %.1f centres per "
                "sample (%.1f%%), %.1f per batch of %d rows, %.4g Jacobian "
                "non-zeros (never stored)\n",
                ToString(choice.path), choice.reason.c_str(), rows.radius(),
                kRbfCutoff, stats.mean_near, 100.0 * near_fraction,
                stats.mean_union, kBatchRows,
                static_cast<double>(stats.jacobian_nonzeros));
  fit.report += line;
  VectorXd w;
  if (choice.path == SolverPath::kNormalEquations) {
    if (!least_squares.ok) ThrowInputError(path, least_squares.message);
    w = least_squares.w;
    fit.converged = true;
    std::snprintf(line, sizeof(line),
                  "normal equations: %lld rows, %d weights, accumulated in "
                  "%.3f s, Cholesky %.3f s\n",
                  static_cast<long long>(sums.rows), p, accumulate_seconds,
                  solve_seconds);
    fit.report += line;
    fit.training["solver"] = "normal_equations";
  } else {
    VectorXd initial;
    if (solver.loss != LossKind::kNone && least_squares.ok) {
      initial = least_squares.w;
    }
    ceres::Solver::Summary summary;
    if (choice.path == SolverPath::kCeresSparse) {
      w = initial.size() == p ? initial : VectorXd::Zero(p);
      ceres::Problem problem;
      const int64_t nonzeros = AddBlockSparseResiduals(
          rows, w.data(), kBlockSize, MakeLoss(solver), kBatchRows, &problem);
      if (ridge > 0.0) {
        const double scale = std::sqrt(ridge * static_cast<double>(sums.rows));
        for (int b = 0; b * kBlockSize < p; ++b) {
          problem.AddResidualBlock(
              new RidgeCost(std::min(kBlockSize, p - b * kBlockSize), scale),
              nullptr, w.data() + b * kBlockSize);
        }
      }
      const ProblemShape shape{sums.rows, p, true};
      ceres::Solver::Options options = MakeSolverOptions(solver, shape);
      options.linear_solver_type = ceres::SPARSE_NORMAL_CHOLESKY;
      SolveQuietly(options, &problem, &summary);
      fit.converged = Converged(summary) && w.allFinite();
      fit.report += DescribeSummary(summary);
      fit.training["jacobian_nonzeros"] = nonzeros;
    } else {
      SolverSpec dense = solver;
      dense.linear_solver = choice.path == SolverPath::kCeresDenseQr
                                ? LinearSolverKind::kDenseQr
                                : LinearSolverKind::kDenseNormalCholesky;
      const CeresLinearFit ceres_fit =
          FitLinearRowsWithCeres(rows, ridge, dense, initial);
      w = ceres_fit.w;
      summary = ceres_fit.summary;
      fit.converged = ceres_fit.converged;
      fit.report += ceres_fit.report;
      fit.training["jacobian_nonzeros"] = total_rows * p;
    }
    if (!fit.converged && least_squares.ok &&
        (summary.termination_type == ceres::FAILURE ||
         !std::isfinite(summary.final_cost) || !w.allFinite())) {
      // As FitLinearRowsFinal: fall back to the plain least-squares fit.
      w = least_squares.w;
      fit.report +=
          "WARNING: Ceres failed; the model is the plain least-squares "
          "fit (normal equations)\n";
      fit.training["fallback"] = "normal_equations";
    }
    fit.training["solver"] = "ceres";
    fit.training["linear_solver"] =
        ceres::LinearSolverTypeToString(summary.linear_solver_type_used);
    fit.training["termination"] =
        ceres::TerminationTypeToString(summary.termination_type);
    fit.training["iterations"] =
        static_cast<int>(summary.iterations.size()) - 1;
    fit.training["seconds"] = summary.total_time_in_seconds;
    if (solver.loss == LossKind::kNone && least_squares.ok && w.allFinite()) {
      const double difference = (w - least_squares.w).cwiseAbs().maxCoeff();
      const double scale =
          std::max(least_squares.w.cwiseAbs().maxCoeff(), 1e-300);
      std::snprintf(line, sizeof(line),
                    "check: Ceres vs normal equations, largest weight "
                    "difference %.3e (relative %.3e)\n",
                    difference, difference / scale);
      fit.report += line;
      fit.training["normal_equations_difference"] = difference / scale;
    }
  }
  ReportTrainingFit(w, SquaredResidual(sums, w), sums.rows, sums.yy, path,
                    &fit);
  fit.w = VectorXd(p);
  for (int i = 0; i < p; ++i) fit.w(order[i]) = w(i);
  fit.training["path"] = ToString(choice.path);
  fit.training["path_reason"] = choice.reason;
  fit.training["near_fraction"] = near_fraction;
  fit.training["truncation_radius"] = rows.radius();
  if (!fit.training.contains("jacobian_nonzeros")) {
    fit.training["jacobian_nonzeros"] = stats.jacobian_nonzeros;
  }
  fit.training["fit_seconds"] = SecondsSince(start);
  return fit;
}

}  // namespace nullspace::internal
