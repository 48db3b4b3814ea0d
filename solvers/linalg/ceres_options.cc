#include "solvers/linalg/ceres_options.h"

#include <glog/logging.h>

#include <algorithm>
#include <cmath>
#include <cstdio>

#include "base/parallel_for.h"
#include "base/progress.h"
#include "solvers/linalg/linear_least_squares.h"
#include "solvers/selection/solver_choice.h"

namespace nullspace::internal {

ceres::Solver::Options MakeSolverOptions(const SolverSpec& spec,
                                         const ProblemShape& shape) {
  ceres::Solver::Options options;
  options.minimizer_type = ceres::TRUST_REGION;
  options.trust_region_strategy_type = ceres::LEVENBERG_MARQUARDT;
  options.linear_solver_type = ChooseLinearSolver(spec.linear_solver, shape);
  options.sparse_linear_algebra_library_type = ceres::SUITE_SPARSE;
  // A huge trust region makes the first LM step the Gauss–Newton step: a
  // linear problem is solved in one iteration.
  options.initial_trust_region_radius = 1e16;
  options.max_trust_region_radius = 1e32;
  options.max_num_iterations = spec.max_iterations;
  options.function_tolerance = 1e-12;
  options.gradient_tolerance = 1e-16;
  options.parameter_tolerance = 1e-10;
  options.num_threads = ResolveThreads(spec.threads);
  // Ceres' Schur eliminator adds the eliminated chunks into the reduced
  // system as its threads finish them (a lock per block): with several
  // threads the sums' order, and so the last bits of the result, change
  // from run to run (integrate, 10⁴ samples, 2 threads: weights up to 3e-5
  // apart on its ill-conditioned system, docs/performance.md). One thread
  // makes the Schur paths reproducible.
  if (options.linear_solver_type == ceres::DENSE_SCHUR ||
      options.linear_solver_type == ceres::SPARSE_SCHUR ||
      options.linear_solver_type == ceres::ITERATIVE_SCHUR) {
    options.num_threads = 1;
  }
  options.minimizer_progress_to_stdout = false;
  options.logging_type = ceres::SILENT;
  return options;
}

ceres::Solver::Options MakeNonlinearSolverOptions(const SolverSpec& spec,
                                                  const ProblemShape& shape) {
  ceres::Solver::Options options = MakeSolverOptions(spec, shape);
  options.initial_trust_region_radius = 1e4;
  if (spec.linear_solver == LinearSolverKind::kAuto && !shape.block_sparse) {
    options.linear_solver_type = ceres::DENSE_NORMAL_CHOLESKY;
  }
  return options;
}

ceres::LossFunction* MakeLoss(const SolverSpec& spec) {
  switch (spec.loss) {
    case LossKind::kNone:
      return nullptr;
    case LossKind::kHuber:
      return new ceres::HuberLoss(spec.loss_scale);
    case LossKind::kCauchy:
      return new ceres::CauchyLoss(spec.loss_scale);
  }
  return nullptr;
}

double ResidualScale(const SolverSpec& spec) {
  if (spec.loss == LossKind::kNone) return 1.0;
  return 1.0 / spec.loss_scale;
}

ceres::LossFunction* MakeUnitScaleLoss(const SolverSpec& spec) {
  SolverSpec unit = spec;
  unit.loss_scale = 1.0;
  return MakeLoss(unit);
}

bool Converged(const ceres::Solver::Summary& summary) {
  return summary.termination_type == ceres::CONVERGENCE &&
         summary.IsSolutionUsable() && std::isfinite(summary.final_cost);
}

namespace {

// Advances a progress line by one per Ceres iteration.
class ProgressCallback : public ceres::IterationCallback {
 public:
  explicit ProgressCallback(Progress* progress) : progress_(progress) {}
  ceres::CallbackReturnType operator()(
      const ceres::IterationSummary&) override {
    progress_->Advance();
    return ceres::SOLVER_CONTINUE;
  }

 private:
  Progress* progress_;
};

}  // namespace

void SolveQuietly(const ceres::Solver::Options& options,
                  ceres::Problem* problem, ceres::Solver::Summary* summary,
                  const std::string& progress_label) {
  // Ceres usually stops long before max_num_iterations: no percentage.
  Progress progress(progress_label, 0, "iterations");
  ProgressCallback callback(&progress);
  ceres::Solver::Options with_progress = options;
  with_progress.callbacks.push_back(&callback);
  // Ceres logs a failed solve at ERROR; raise the floor around the call.
  QuietCeresLogging quiet;
  ceres::Solve(with_progress, problem, summary);
}

QuietCeresLogging::QuietCeresLogging() : before_(FLAGS_minloglevel) {
  if (FLAGS_v <= 0) {
    FLAGS_minloglevel = std::max(before_, google::GLOG_FATAL);
  }
}

QuietCeresLogging::~QuietCeresLogging() { FLAGS_minloglevel = before_; }

std::string DescribeSummary(const ceres::Solver::Summary& summary,
                            CeresOutcome outcome) {
  char line[512];
  std::string out;
  const int iterations =
      std::max(0, static_cast<int>(summary.iterations.size()) - 1);
  if (outcome == CeresOutcome::kKeptStart) {
    std::snprintf(line, sizeof(line),
                  "ceres: could not refine the normal-equations solution it "
                  "started from (stopped after %d iteration%s: %s)\n",
                  iterations, iterations == 1 ? "" : "s",
                  summary.message.c_str());
  } else {
    std::snprintf(line, sizeof(line), "ceres: %s after %d iterations (%s)\n",
                  ceres::TerminationTypeToString(summary.termination_type),
                  iterations, summary.message.c_str());
  }
  out += line;
  std::snprintf(line, sizeof(line),
                "ceres: cost %.6e -> %.6e, %d residual blocks, %d residuals, "
                "%d parameters\n",
                summary.initial_cost, summary.final_cost,
                summary.num_residual_blocks, summary.num_residuals,
                summary.num_parameters);
  out += line;
  std::snprintf(
      line, sizeof(line), "ceres: linear solver %s, %d thread%s, %.3f s\n",
      ceres::LinearSolverTypeToString(summary.linear_solver_type_used),
      summary.num_threads_used, summary.num_threads_used == 1 ? "" : "s",
      summary.total_time_in_seconds);
  out += line;
  if (outcome == CeresOutcome::kKeptStart) {
    out +=
        "solver: the model is the normal-equations (Cholesky) solution, the "
        "exact minimiser for loss: none\n";
  } else if (!Converged(summary)) {
    const std::string why =
        summary.termination_type == ceres::CONVERGENCE
            ? std::string(
                  "the cost is not finite: residuals overflow, e.g. "
                  "a loss_scale far below the residuals")
            : std::string(
                  ceres::TerminationTypeToString(summary.termination_type));
    out += "WARNING: the solver did not converge (" + why +
           "): the model is the last iterate and may be inaccurate\n";
  }
  return out;
}

}  // namespace nullspace::internal
