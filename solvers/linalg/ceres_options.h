// The one place that turns a problem file's `solver:` section (SolverSpec,
// problems/problem_file.h) into Ceres settings, and Ceres' summary back into
// the toolkit's report.
//
//   ProblemShape shape{residuals, parameters, /*block_sparse=*/false};
//   ceres::Solver::Options options = MakeSolverOptions(spec.solver, shape);
//   std::unique_ptr<ceres::LossFunction> loss = MakeLoss(spec.solver);
//   ceres::Solve(options, &problem, &summary);
//   bool converged = Converged(summary);
//   report += DescribeSummary(summary);
//
// Linear solver for `linear_solver: auto`: dense problems (one weight block)
// use DENSE_QR while the Jacobian is small (rows·P² below 10⁸ flops) and
// DENSE_NORMAL_CHOLESKY above; block-sparse problems (integrate: one offset
// per trajectory, each residual block touching one) use DENSE_SCHUR with the
// small blocks eliminated first — the caller sets
// options.linear_solver_ordering. (SPARSE_NORMAL_CHOLESKY, selectable, was
// measured to fail on such problems when wide bases make the unregularised
// offsets nearly collinear with the weights: "CHOLMOD: not positive
// definite"; the Schur complement is the ridge-regularised reduced system
// and stays definite.) The settings are
// tuned for problems that are linear in the parameters: Levenberg–Marquardt
// with a huge initial trust region, so the first step is the Gauss–Newton
// step and plain least squares converges in one or two iterations; a robust
// loss makes the iterations a reweighted least squares.
#ifndef NULLSPACE_SOLVERS_LINALG_CERES_OPTIONS_H_
#define NULLSPACE_SOLVERS_LINALG_CERES_OPTIONS_H_

#include <ceres/loss_function.h>
#include <ceres/problem.h>
#include <ceres/solver.h>

#include <cstdint>
#include <memory>
#include <string>

#include "solvers/selection/solver_choice.h"
#include <nullspace/problems/problem_file.h>

namespace nullspace::internal {

// Solver options: linear solver as above, iterations = max_iterations,
// threads resolved (0: all cores), tight tolerances, no console output.
ceres::Solver::Options MakeSolverOptions(const SolverSpec& spec,
                                         const ProblemShape& shape);

// For the nonlinear fits of one dense weight block with many more rows
// than weights (component and constraint learning): MakeSolverOptions with
// an ordinary first trust region (1e4, not the Gauss–Newton step of the
// linear fits) and, for `linear_solver: auto`, DENSE_NORMAL_CHOLESKY
// whatever the size — JᵀJ costs half of DENSE_QR's factorisation and the
// prior/ridge term and LM's damping keep it well conditioned (measured 2×
// faster on the CCL toys, same results to the reported digits).
ceres::Solver::Options MakeNonlinearSolverOptions(const SolverSpec& spec,
                                                  const ProblemShape& shape);

// The loss: null for `none`, HuberLoss / CauchyLoss with `loss_scale`
// otherwise. Ownership goes to the caller (or to a ceres::Problem).
ceres::LossFunction* MakeLoss(const SolverSpec& spec);

// Huber and Cauchy satisfy ρ_a(s) = a²·ρ_1(s/a²): dividing residuals by the
// loss scale a and using the unit-scale loss leaves the minimiser unchanged
// while making Ceres' absolute gradient tolerance relative to a (a tiny
// loss_scale otherwise stops the solver at once). ResidualScale is 1/a for
// a robust loss and 1 for `none`; MakeUnitScaleLoss the loss with a = 1
// (null for `none`).
double ResidualScale(const SolverSpec& spec);
ceres::LossFunction* MakeUnitScaleLoss(const SolverSpec& spec);

// True when Ceres reports CONVERGENCE (a usable solution that met a
// tolerance). NO_CONVERGENCE (iteration limit) and FAILURE are not.
bool Converged(const ceres::Solver::Summary& summary);

// What became of a Ceres solve, for its report.
enum class CeresOutcome {
  kSolved,    // Ceres' solution is the model
  kKeptStart  // loss none, started at the normal-equations solution, which
              // Ceres could not refine: that exact minimiser is the model
};

// A few readable lines: termination, iterations, cost before/after, time,
// linear solver and threads; a "WARNING: ..." line when not converged (and
// kSolved). kKeptStart says in words that the start was kept, no warning.
std::string DescribeSummary(const ceres::Solver::Summary& summary,
                            CeresOutcome outcome = CeresOutcome::kSolved);

// While alive, Ceres' glog lines are off (unless -v / GLOG_v > 0): for
// ceres::Solve calls on several threads at once (SolveQuietly's own switch
// would race), make one in the thread that starts them.
class QuietCeresLogging {
 public:
  QuietCeresLogging();
  ~QuietCeresLogging();
  QuietCeresLogging(const QuietCeresLogging&) = delete;
  QuietCeresLogging& operator=(const QuietCeresLogging&) = delete;

 private:
  int before_;
};

// ceres::Solve without Ceres' own glog lines (e.g. "E… Terminating: …"):
// the summary says it all and goes into the report. With -v / GLOG_v > 0
// Ceres' logging is left on. A solve longer than a second shows a progress
// line (base/progress.h) with `progress_label`, one step per iteration.
void SolveQuietly(const ceres::Solver::Options& options,
                  ceres::Problem* problem, ceres::Solver::Summary* summary,
                  const std::string& progress_label = "solve: Ceres fit");

}  // namespace nullspace::internal

#endif  // NULLSPACE_SOLVERS_LINALG_CERES_OPTIONS_H_
