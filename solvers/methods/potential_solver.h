// method: potential — fits a Gaussian RBF potential φ(x) = Σ_k w_k ψ_k(x)
// so that its projected gradient explains the observations:
//
//   projection known:   N_n ∇φ(x_n) − u_n                (D rows / sample)
//   projection unknown: û_nᵀ ∇φ(x_n) − ‖u_n‖             (1 row / sample;
//                       samples with u_n = 0 left out and counted)
//
// minimising (1/R) Σ ρ(‖r_n‖²) + λ·penalty (R scalar rows, ρ the loss).
// The penalty is the RKHS norm ‖φ‖²_H = wᵀΨw of the potential
// (solvers/selection/rkhs_penalty.h) on problems of up to kRkhsMaxCentres
// centres and kRkhsMaxJacobian Jacobian entries (UseRkhsPenalty), fitted in
// whitened coordinates; above (and when λ is fixed at 0) the plain ridge ‖w‖²
// on the large-data paths (solvers/selection/solver_path.h); `model.penalty`
// forces either. The model file records which ("penalty"). Steps: centres by
// k-means++ (solvers/selection/rbf_centres.h); width and ridge by held-out
// validation on the normal equations (solvers/ hyperparameter_search.h) when
// `auto`; the final fit on all samples through Ceres with the analytic cost
// functions (solvers/linalg/ceres_linear_fit.h), or on the normal equations
// when `linear_solver: normal_equations`.
//
// `FitPotential` is the C++ entry with extra options (fixed centres, search
// grid); `SolvePotential` (solvers/methods/method_solvers.h) calls it with
// defaults.
#ifndef NULLSPACE_SOLVERS_METHODS_POTENTIAL_SOLVER_H_
#define NULLSPACE_SOLVERS_METHODS_POTENTIAL_SOLVER_H_

#include "solvers/methods/rbf_fit_options.h"
#include "solvers/selection/hyperparameter_search.h"
#include "solvers/selection/rbf_centres.h"
#include <nullspace/datasets/dataset.h>
#include <nullspace/problems/problem_file.h>
#include <nullspace/solvers/solve.h>

namespace nullspace::internal {

// `projection` must be resolved (known or unknown). Throws InputError when
// the data cannot determine the model.
SolveResult FitPotential(const ProblemSpec& spec, const Dataset& data,
                         ProjectionMode projection,
                         const RbfFitOptions& options);

}  // namespace nullspace::internal

#endif  // NULLSPACE_SOLVERS_METHODS_POTENTIAL_SOLVER_H_
