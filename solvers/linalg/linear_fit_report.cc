#include "solvers/linalg/linear_fit_report.h"

#include <algorithm>
#include <cmath>
#include <cstdio>

#include "base/progress.h"
#include "models/json_fields.h"
#include "solvers/linalg/ceres_linear_fit.h"
#include "solvers/linalg/ceres_options.h"
#include "solvers/linalg/linear_least_squares.h"
#include "solvers/selection/solver_choice.h"
#include <nullspace/base/error.h>

namespace nullspace::internal {

FinalLinearFit FitLinearRowsFinal(const LinearRows& rows, double ridge,
                                  const SolverSpec& solver,
                                  const std::string& path,
                                  bool ceres_from_zero) {
  FinalLinearFit fit;
  char line[512];
  NormalEquations all;
  RidgeSolution least_squares;
  {
    ProgressTicker ticker("solve: final fit (normal equations)");
    all = AccumulateNormalEquations(rows, solver.threads);
    if (all.rows == 0) ThrowInputError(path, "no equations to fit");
    least_squares = SolveRidge(all, ridge);
  }
  if (!least_squares.ok && solver.loss != LossKind::kNone) {
    // Only a starting point / fallback for the robust fit: regularise it
    // enough to exist.
    const double floor =
        1e-12 * all.lhs.trace() /
        (static_cast<double>(rows.num_parameters()) * all.rows);
    if (floor > ridge) least_squares = SolveRidge(all, floor);
  }
  if (UsesNormalEquations(solver, path)) {
    if (!least_squares.ok) ThrowInputError(path, least_squares.message);
    fit.w = least_squares.w;
    fit.converged = true;
    fit.report += "solver: normal equations (Cholesky), " +
                  std::to_string(all.rows) + " rows, " +
                  std::to_string(rows.num_parameters()) + " weights\n";
    fit.training["solver"] = "normal_equations";
  } else {
    // Ceres starts from the normal-equations solution (it then only
    // polishes plain least squares, and reweights from there for a robust
    // loss), or from zero when asked, to solve the problem on its own.
    VectorXd initial;
    if (!ceres_from_zero && least_squares.ok) initial = least_squares.w;
    const CeresLinearFit ceres_fit =
        FitLinearRowsWithCeres(rows, ridge, solver, initial);
    bool kept_start = false;
    fit.w = ceres_fit.w;
    fit.converged = ceres_fit.converged;
    if (!ceres_fit.converged && least_squares.ok && initial.size() > 0 &&
        solver.loss == LossKind::kNone) {
      // Ceres only polishes plain least squares from its exact minimiser
      // (e.g. a nearly singular system makes every step invalid): that
      // start is the answer, not a failure.
      fit.w = least_squares.w;
      fit.converged = true;
      kept_start = true;
      fit.report +=
          DescribeSummary(ceres_fit.summary, CeresOutcome::kKeptStart);
      fit.training["kept_normal_equations_solution"] = true;
    } else {
      fit.report += ceres_fit.report;
    }
    if (!fit.converged && least_squares.ok &&
        (ceres_fit.summary.termination_type == ceres::FAILURE ||
         !std::isfinite(ceres_fit.summary.final_cost) || !fit.w.allFinite())) {
      fit.w = least_squares.w;
      fit.report +=
          "WARNING: Ceres failed; the model is the plain least-squares "
          "solution (the loss was not applied)\n";
    }
    fit.training["solver"] = "ceres";
    fit.training["linear_solver"] = ceres::LinearSolverTypeToString(
        ceres_fit.summary.linear_solver_type_used);
    fit.training["termination"] =
        ceres::TerminationTypeToString(ceres_fit.summary.termination_type);
    fit.training["iterations"] =
        static_cast<int>(ceres_fit.summary.iterations.size()) - 1;
    fit.training["initial_cost"] = FiniteOrNull(ceres_fit.summary.initial_cost);
    fit.training["final_cost"] = FiniteOrNull(ceres_fit.summary.final_cost);
    fit.training["seconds"] = ceres_fit.summary.total_time_in_seconds;
    if (solver.loss == LossKind::kNone && least_squares.ok && !kept_start &&
        fit.w.allFinite()) {
      const double difference = (fit.w - least_squares.w).cwiseAbs().maxCoeff();
      const double scale =
          std::max(least_squares.w.cwiseAbs().maxCoeff(), 1e-300);
      std::snprintf(line, sizeof(line),
                    "check: Ceres vs normal equations (%s), largest weight "
                    "difference %.3e (relative %.3e)\n",
                    ceres_from_zero ? "Ceres from zero" : "Ceres started there",
                    difference, difference / scale);
      fit.report += line;
      fit.training["normal_equations_difference"] = difference / scale;
    }
  }
  ReportTrainingFit(fit.w, SquaredResidual(rows, fit.w, solver.threads),
                    all.rows, all.yy, path, &fit);
  return fit;
}

double RobustWeight(double squared, const SolverSpec& solver) {
  const double a = solver.loss_scale;
  switch (solver.loss) {
    case LossKind::kNone:
      return 1.0;
    case LossKind::kHuber:
      return squared <= a * a ? 1.0 : a / std::sqrt(squared);
    case LossKind::kCauchy:
      return 1.0 / (1.0 + squared / (a * a));
  }
  return 1.0;
}

void ReportTrainingFit(const VectorXd& w, double squared_residual, int64_t rows,
                       double yy, const std::string& path,
                       FinalLinearFit* fit) {
  if (!w.allFinite()) {
    ThrowInputError(path,
                    "the fit produced non-finite weights: the data do "
                    "not determine the model");
  }
  const double rms = std::sqrt(squared_residual / static_cast<double>(rows));
  const double relative = yy > 0.0 ? squared_residual / yy : 0.0;
  char line[256];
  std::snprintf(line, sizeof(line),
                "training fit: RMS residual %.6e, relative squared residual "
                "%.6e over %lld rows\n",
                rms, relative, static_cast<long long>(rows));
  fit->report += line;
  if (!fit->converged) {
    fit->report += "WARNING: not converged; the model may be inaccurate\n";
  }
  fit->training["converged"] = fit->converged;
  fit->training["rows"] = rows;
  fit->training["rms_residual"] = rms;
  fit->training["relative_residual"] = relative;
}

std::vector<double> RobustSampleWeights(const LinearRows& rows,
                                        const VectorXd& w,
                                        const SolverSpec& solver,
                                        double* largest_out) {
  if (largest_out != nullptr) *largest_out = 1.0;
  const int64_t s = rows.num_samples();
  std::vector<double> weights(s, 1.0);
  if (solver.loss == LossKind::kNone) return weights;
  RowMatrix b(std::max(rows.max_rows(), 1), rows.num_parameters());
  VectorXd y(std::max(rows.max_rows(), 1));
  for (int64_t n = 0; n < s; ++n) {
    const int m = rows.NumRows(n);
    if (m == 0) continue;
    rows.Rows(n, b.data(), y.data());
    weights[n] = RobustWeight(
        (b.topRows(m) * w - y.head(m)).squaredNorm() + rows.ResidualOffset(n),
        solver);
  }
  // Only relative weights matter (the ridge grid follows the data's scale);
  // normalising keeps them far from underflow for tiny loss scales.
  const double largest = *std::max_element(weights.begin(), weights.end());
  if (largest_out != nullptr) *largest_out = largest;
  if (!(largest > 0.0) || !std::isfinite(largest)) {
    // Every weight underflowed (a loss scale far below every residual): no
    // sample stands out, so weigh them equally.
    std::fill(weights.begin(), weights.end(), 1.0);
  } else {
    // A floor keeps the reweighted system well posed when the loss scale
    // is tiny next to the residuals (every weight then ~ equal).
    for (double& w : weights) w = std::max(w / largest, 1e-6);
  }
  return weights;
}

}  // namespace nullspace::internal
