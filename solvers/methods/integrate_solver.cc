#include "solvers/methods/integrate_solver.h"

#include <ceres/ceres.h>
#include <glog/logging.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <memory>

#include "base/stopwatch.h"
#include "models/json_fields.h"
#include "problems/rows/ridge_cost.h"
#include "problems/rows/trajectory_potential.h"
#include "problems/rows/whitened_cost.h"
#include "problems/rows/whitened_rows.h"
#include "solvers/linalg/ceres_linear_fit.h"
#include "solvers/linalg/ceres_options.h"
#include "solvers/linalg/linear_fit_report.h"
#include "solvers/linalg/linear_least_squares.h"
#include "solvers/methods/method_solvers.h"
#include "solvers/methods/rbf_hyperparameters.h"
#include "solvers/selection/rkhs_penalty.h"
#include "solvers/selection/solver_path.h"
#include <nullspace/base/error.h>
#include <nullspace/models/rbf_potential.h>

namespace nullspace::internal {

IntegrateChoice ChooseIntegrate(const ProblemSpec& spec, const Dataset& data,
                                const RbfFitOptions& options, int64_t file_rows,
                                int64_t file_equations) {
  if (!data.has_u()) ThrowInputError(data.path, "no action columns u1…uD");
  if (spec.model.type != ModelType::kRbf) {
    ThrowInputError(spec.path,
                    "method 'integrate' supports model type 'rbf' only");
  }
  IntegrateChoice out;
  std::string& report = out.report;
  char line[512];
  out.all_trajectories = SplitTrajectories(data);
  std::vector<TrajectoryRange>& trajs = out.trajs;
  int64_t rows_total = 0;
  for (const TrajectoryRange& traj : out.all_trajectories) {
    if (traj.size() >= 2) {
      trajs.push_back(traj);
      rows_total += traj.size();
    }
  }
  out.rows = rows_total;
  const int64_t single =
      static_cast<int64_t>(out.all_trajectories.size() - trajs.size());
  std::snprintf(line, sizeof(line),
                "method: integrate (%s rule), %lld samples in %zu "
                "trajectories, D = %d\n",
                ToString(spec.integration), static_cast<long long>(data.size()),
                out.all_trajectories.size(), data.dim);
  report += line;
  if (single > 0) {
    std::snprintf(line, sizeof(line),
                  "trajectories with a single sample left out: %lld\n",
                  static_cast<long long>(single));
    report += line;
  }
  report += OrthogonalProjectionNote(data);
  if (trajs.empty()) {
    ThrowInputError(data.path,
                    "no trajectory has two or more samples: nothing to "
                    "integrate");
  }
  out.values = IntegrateAlongTrajectories(data, trajs, spec.integration);
  const VectorXd& values = out.values;
  if (!values.allFinite() || values.cwiseAbs().maxCoeff() == 0.0) {
    ThrowInputError(data.path,
                    "the integrated potential is zero along every trajectory "
                    "(no motion along u): the data carry no information");
  }

  RowMatrix points(rows_total, data.dim);
  {
    int64_t i = 0;
    for (const TrajectoryRange& traj : trajs)
      for (int64_t t = traj.begin; t < traj.end; ++t)
        points.row(i++) = data.x.row(t);
  }
  const int64_t equations =
      file_equations > 0 ? file_equations
                         : rows_total - static_cast<int64_t>(trajs.size());
  out.centres = PlaceRbfCentres(spec, points, equations, options.centres);
  const RbfCentres& centres = out.centres;
  report += centres.Describe();

  const auto search_start = std::chrono::steady_clock::now();
  std::vector<std::unique_ptr<GaussianRbf>> bases;
  HyperparameterSearchOptions search = options.search;
  search.seed = spec.seed;
  search.threads = spec.solver.threads;
  search.unit = "trajectories";  // one row block per trajectory
  if (search.max_samples > 0) {
    // The search's samples are trajectories: bound the rows it touches.
    search.max_samples = std::max<int64_t>(
        10,
        search.max_samples * static_cast<int64_t>(trajs.size()) / rows_total);
  }
  // The penalty as for `potential` (solvers/selection/rkhs_penalty.h); the
  // offsets are not penalised.
  out.rkhs = UseRkhsPenalty(spec.model, file_rows > 0 ? file_rows : rows_total,
                            static_cast<int>(centres.centres.rows()));
  const bool rkhs = out.rkhs;
  report += DescribePenalty(rkhs);
  out.choice = SearchHyperparameters(
      [&](double width) -> std::unique_ptr<LinearRows> {
        bases.push_back(std::make_unique<GaussianRbf>(centres.centres, width));
        return InPenaltyCoordinates(
            std::make_unique<CentredTrajectoryRows>(bases.back().get(), &data,
                                                    &values, trajs),
            *bases.back(), rkhs);
      },
      centres.length_scale, spec.model.width, spec.model.regularization, search,
      data.path);
  bases.clear();
  report += out.choice.Describe();
  out.search_seconds = SecondsSince(search_start);
  return out;
}

nlohmann::json IntegrateHyperparameters(const ProblemSpec& spec,
                                        const RbfFitOptions& options,
                                        const IntegrateChoice& chosen) {
  nlohmann::json hyper = RbfHyperparameters(
      spec, chosen.choice, chosen.centres,
      /*centres_auto=*/!options.centres.centres && !spec.model.centres,
      chosen.rkhs);
  hyper["integration"] = ToString(spec.integration);
  return hyper;
}

SolveResult FitIntegrate(const ProblemSpec& spec, const Dataset& data,
                         const RbfFitOptions& options) {
  const IntegrateChoice chosen = ChooseIntegrate(spec, data, options);
  std::string report = chosen.report;
  char line[512];
  const std::vector<TrajectoryRange>& all_trajs = chosen.all_trajectories;
  const std::vector<TrajectoryRange>& trajs = chosen.trajs;
  const int64_t rows_total = chosen.rows;
  const int64_t single = static_cast<int64_t>(all_trajs.size() - trajs.size());
  const VectorXd& values = chosen.values;
  const RbfCentres& centres = chosen.centres;
  const bool rkhs = chosen.rkhs;
  const HyperparameterChoice& choice = chosen.choice;
  const auto fit_start = std::chrono::steady_clock::now();
  const GaussianRbf basis(centres.centres, choice.width);
  const int k_count = basis.size();
  const CentredTrajectoryRows centred(&basis, &data, &values, trajs);
  // Fitted coordinates: v with w = T v under the RKHS penalty, else w.
  const RkhsWhitening white = rkhs ? WhitenRbfBasis(basis) : RkhsWhitening();
  const int v_count = rkhs ? white.kept : k_count;
  if (rkhs) report += white.Describe();
  NormalEquations all;
  if (rkhs) {
    const WhitenedRows whitened(
        std::make_unique<CentredTrajectoryRows>(&basis, &data, &values, trajs),
        white.transform);
    all = AccumulateNormalEquations(whitened, spec.solver.threads);
  } else {
    all = AccumulateNormalEquations(centred, spec.solver.threads);
  }
  const RidgeSolution fitted = SolveRidge(all, choice.ridge);
  // The same solution in the weights w.
  RidgeSolution least_squares = fitted;
  if (rkhs && fitted.ok) least_squares.w = white.transform * fitted.w;
  // With a robust loss the data term shrinks by the IRLS weights; a searched
  // ridge (chosen on plain least squares) is scaled by the largest weight at
  // the least-squares fit, so a tiny loss scale does not let the ridge win.
  double ridge = choice.ridge;
  if (spec.solver.loss != LossKind::kNone && choice.ridge_searched &&
      least_squares.ok) {
    RowMatrix b(std::max(centred.max_rows(), 1), k_count);
    VectorXd y(std::max(centred.max_rows(), 1));
    double largest = 0.0;
    for (int64_t j = 0; j < centred.num_samples(); ++j) {
      const int m = centred.NumRows(j);
      if (m == 0) continue;
      centred.Rows(j, b.data(), y.data());
      const VectorXd r = b.topRows(m) * least_squares.w - y.head(m);
      for (int i = 0; i < m; ++i) {
        largest = std::max(largest, RobustWeight(r(i) * r(i), spec.solver));
      }
    }
    if (largest > 0.0) ridge *= largest;
  }

  SolveResult result;
  VectorXd w;
  nlohmann::json training;
  // Without a robust loss a large problem takes the normal equations with
  // the offsets eliminated per trajectory (CentredTrajectoryRows: each
  // trajectory's rows centred, the Schur complement of its offset), by the
  // auto rule of solvers/selection/solver_path.h; Ceres (DENSE_SCHUR)
  // otherwise.
  const bool normal_equations =
      spec.solver.linear_solver == LinearSolverKind::kNormalEquations ||
      ChooseSolverPath(spec.solver, rows_total, v_count, 1.0, data.path).path ==
          SolverPath::kNormalEquations;
  if (normal_equations) {
    if (spec.solver.loss != LossKind::kNone) {
      ThrowInputError(spec.path,
                      "linear_solver: normal_equations has no robust loss; "
                      "use loss: none or another linear solver");
    }
    if (!least_squares.ok) ThrowInputError(data.path, least_squares.message);
    w = least_squares.w;
    result.converged = true;
    report += "solver: normal equations (Cholesky, offsets eliminated)\n";
    training["solver"] = "normal_equations";
  } else {
    // Ceres: w shared, one offset per trajectory.
    // From the normal-equations solution (offsets at their optimum for it),
    // or from zero when asked.
    const bool warm = !options.ceres_from_zero && least_squares.ok;
    w = warm ? least_squares.w : VectorXd::Zero(k_count);
    VectorXd v = warm ? fitted.w : VectorXd::Zero(v_count);
    std::vector<double> offsets(trajs.size(), 0.0);
    if (warm) {
      // Start each offset at its least-squares value for the starting w.
      std::vector<double> psi(k_count);
      for (size_t j = 0; j < trajs.size(); ++j) {
        double sum = 0.0;
        for (int64_t t = trajs[j].begin; t < trajs[j].end; ++t) {
          basis.Values(data.x.row(t).data(), psi.data());
          sum += Eigen::Map<const VectorXd>(psi.data(), k_count).dot(w) -
                 values(t);
        }
        offsets[j] = sum / trajs[j].size();
      }
    }
    ceres::Problem problem;
    // Residuals / loss scale with the unit loss (see ResidualScale).
    ceres::LossFunction* loss = MakeUnitScaleLoss(spec.solver);
    const double scale = ResidualScale(spec.solver);
    const int64_t batch = loss != nullptr ? 1 : kSamplesPerResidualBlock;
    for (size_t j = 0; j < trajs.size(); ++j) {
      for (int64_t begin = trajs[j].begin; begin < trajs[j].end;
           begin += batch) {
        const int64_t end = std::min(begin + batch, trajs[j].end);
        ceres::CostFunction* cost = new TrajectoryPotentialCost(
            &basis, &data, &values, begin, end, scale);
        if (rkhs) cost = new WhitenedCost(cost, &white.transform);
        problem.AddResidualBlock(cost, loss, rkhs ? v.data() : w.data(),
                                 &offsets[j]);
      }
    }
    if (ridge > 0.0) {
      problem.AddResidualBlock(
          new RidgeCost(v_count, scale * std::sqrt(ridge * static_cast<double>(
                                                               rows_total))),
          nullptr, rkhs ? v.data() : w.data());
    }
    const ProblemShape shape{
        rows_total, v_count + static_cast<int64_t>(trajs.size()), true};
    ceres::Solver::Options ceres_options =
        MakeSolverOptions(spec.solver, shape);
    // Offsets first (eliminated by the Schur solvers), then the weights.
    auto ordering = std::make_shared<ceres::ParameterBlockOrdering>();
    for (double& offset : offsets) ordering->AddElementToGroup(&offset, 0);
    ordering->AddElementToGroup(rkhs ? v.data() : w.data(), 1);
    ceres_options.linear_solver_ordering = ordering;
    ceres::Solver::Summary summary;
    SolveQuietly(ceres_options, &problem, &summary);
    if (rkhs) w = white.transform * v;
    result.converged = Converged(summary) && w.allFinite();
    report += DescribeSummary(summary);
    if (!result.converged && least_squares.ok &&
        (summary.termination_type == ceres::FAILURE ||
         !std::isfinite(summary.final_cost) || !w.allFinite())) {
      w = least_squares.w;
      report +=
          "WARNING: Ceres failed; the model is the plain least-squares "
          "solution (the loss was not applied)\n";
    }
    training["solver"] = "ceres";
    training["linear_solver"] =
        ceres::LinearSolverTypeToString(summary.linear_solver_type_used);
    training["termination"] =
        ceres::TerminationTypeToString(summary.termination_type);
    training["iterations"] = static_cast<int>(summary.iterations.size()) - 1;
    training["initial_cost"] = FiniteOrNull(summary.initial_cost);
    training["final_cost"] = FiniteOrNull(summary.final_cost);
    training["seconds"] = summary.total_time_in_seconds;
    if (spec.solver.loss == LossKind::kNone && least_squares.ok &&
        w.allFinite()) {
      const double difference = (w - least_squares.w).cwiseAbs().maxCoeff();
      const double scale =
          std::max(least_squares.w.cwiseAbs().maxCoeff(), 1e-300);
      std::snprintf(
          line, sizeof(line),
          "check: Ceres vs normal equations (offsets eliminated, %s), "
          "largest weight difference %.3e (relative %.3e)\n",
          warm ? "Ceres started there" : "Ceres from zero", difference,
          difference / scale);
      report += line;
      training["normal_equations_difference"] = difference / scale;
    }
  }
  if (!w.allFinite()) {
    ThrowInputError(data.path,
                    "the fit produced non-finite weights: the data "
                    "do not determine the model");
  }
  // Training fit with the optimal offsets (the centred residual).
  const double squared = SquaredResidual(centred, w, spec.solver.threads);
  const double rms = std::sqrt(squared / static_cast<double>(rows_total));
  const double relative = all.yy > 0.0 ? squared / all.yy : 0.0;
  std::snprintf(line, sizeof(line),
                "training fit: RMS potential residual %.6e, relative squared "
                "residual %.6e over %lld samples\n",
                rms, relative, static_cast<long long>(rows_total));
  report += line;
  if (!result.converged) {
    report += "WARNING: not converged; the model may be inaccurate\n";
  }
  training["converged"] = result.converged;
  training["rows"] = rows_total;
  training["rms_residual"] = rms;
  training["relative_residual"] = relative;
  training["samples"] = data.size();
  training["trajectories"] = static_cast<int64_t>(all_trajs.size());
  training["trajectories_left_out"] = single;

  {
    std::snprintf(line, sizeof(line),
                  "time: hyper-parameter search %.3f s, final fit %.3f s\n",
                  chosen.search_seconds, SecondsSince(fit_start));
    report += line;
  }
  result.report = report;
  result.model.method = Method::kIntegrate;
  result.model.projection = ProjectionMode::kUnknown;
  result.model.model = std::make_shared<RbfPotential>(basis, w);
  result.model.hyperparameters =
      IntegrateHyperparameters(spec, options, chosen);
  result.model.training = training;
  return result;
}

SolveResult SolveIntegrate(const ProblemSpec& spec, const Dataset& data) {
  return FitIntegrate(spec, data, RbfFitOptions());
}

}  // namespace nullspace::internal
