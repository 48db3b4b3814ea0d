// method: integrate — the paper's Proposition 3.1. The potential is
// integrated along each trajectory (problems/rows/trajectory_potential.h: Euler
// or the modified Euler rule) and a Gaussian RBF potential is fitted to those
// values, each trajectory carrying its own unknown offset:
//
//   minimise (1/R) Σ_t ρ(r_t²) + λ‖w‖²,  r_t = ψ(x_t)ᵀw − (φ̃_t + c_j)
//
// Centres by k-means++; width and ridge by held-out validation over whole
// trajectories on the normal equations with the offsets eliminated; the final
// fit through Ceres with one weight block and one offset block per
// trajectory (DENSE_SCHUR by default, offsets eliminated), or on the normal
// equations for `linear_solver: normal_equations`. Assumes orthogonal
// projections and motion only in the null space (u_task = 0), as the
// proposition does.
//
// `FitIntegrate` is the C++ entry with extra options; `SolveIntegrate`
// (solvers/methods/method_solvers.h) calls it with defaults.
#ifndef NULLSPACE_SOLVERS_METHODS_INTEGRATE_SOLVER_H_
#define NULLSPACE_SOLVERS_METHODS_INTEGRATE_SOLVER_H_

#include "problems/rows/trajectory_potential.h"
#include "solvers/methods/rbf_fit_options.h"
#include "solvers/selection/hyperparameter_search.h"
#include "solvers/selection/rbf_centres.h"
#include <nullspace/datasets/dataset.h>
#include <nullspace/problems/problem_file.h>
#include <nullspace/solvers/solve.h>

namespace nullspace::internal {

// The first half of FitIntegrate: the trajectories, the integrated values
// φ̃, the centres and the width/ridge search. `file_rows` and
// `file_equations` (> 0) are the whole file's when `data` is a sample of it
// (the streamed fit, solvers/methods/integrate_streaming.h): they set the auto
// centre count and the penalty as the whole data would.
struct IntegrateChoice {
  std::vector<TrajectoryRange> all_trajectories;  // SplitTrajectories
  std::vector<TrajectoryRange> trajs;             // those with >= 2 samples
  int64_t rows = 0;                               // samples in `trajs`
  VectorXd values;                                // φ̃
  RbfCentres centres;
  bool rkhs = false;  // the RKHS penalty (solvers/selection/rkhs_penalty.h)
  HyperparameterChoice choice;
  double search_seconds = 0.0;
  std::string report;  // lines for `solve`
};
IntegrateChoice ChooseIntegrate(const ProblemSpec& spec, const Dataset& data,
                                const RbfFitOptions& options,
                                int64_t file_rows = 0,
                                int64_t file_equations = 0);
// The model file's "hyperparameters" of a fit from `chosen`.
nlohmann::json IntegrateHyperparameters(const ProblemSpec& spec,
                                        const RbfFitOptions& options,
                                        const IntegrateChoice& chosen);

// Throws InputError when the data cannot determine the model (no traj
// column, no trajectory with two samples, singular system).
SolveResult FitIntegrate(const ProblemSpec& spec, const Dataset& data,
                         const RbfFitOptions& options);

}  // namespace nullspace::internal

#endif  // NULLSPACE_SOLVERS_METHODS_INTEGRATE_SOLVER_H_
