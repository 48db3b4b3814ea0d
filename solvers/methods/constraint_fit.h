// Constraint learning (method: constraint): from null-space motions
// u_n = N(x_n) a(x_n) learn k unit, mutually orthogonal rows A(x) with
//   min Σ_n ‖A(x_n) u_n‖²         (problems/rows/constraint_residual.h)
// and the projection N̂(x) = I − AᵀA (models/constraint_model.h).
//
// Forms (`constraint: {form: …}`):
//   constant — A constant: Σ‖A u‖² = tr(A S Aᵀ) with S = Σ u uᵀ, minimised
//              exactly by S's eigenvectors of the k smallest eigenvalues
//              (closed form; the data must span D − k dimensions, else the
//              k rows are not determined and this is an error).
//   state    — Λ(x) = Σ_j b_j(x) W_j over normalised Gaussian RBFs, A the
//              orthonormalised rows of Λ(x). Starts: local eigenvectors at
//              every centre (Σ_n b_j(x_n) u_n u_nᵀ, signs and rotations
//              aligned between neighbouring centres by Procrustes), the
//              constant solution, and random perturbations of the first
//              (`constraint.starts` in all); each refined by Ceres'
//              Levenberg–Marquardt with the analytic Jacobian, the lowest
//              objective kept. Prior λ S ‖W − W₀‖² towards the constant
//              solution W₀; width and λ chosen on held-out samples by the
//              same objective.
//   task     — the same with M(x) = Λ(x) J(x): a selection (weighting) of
//              the rows of a known task Jacobian, J from the data's J columns
//              (a robot model's J can be put in those columns).
// `rows: auto` fits k = 1 … min(D, m) − 1 and keeps the largest k whose
// held-out Σ‖Au‖²/Σ‖u‖² is at most kRowsAutoThreshold.
#ifndef NULLSPACE_SOLVERS_METHODS_CONSTRAINT_FIT_H_
#define NULLSPACE_SOLVERS_METHODS_CONSTRAINT_FIT_H_

#include <memory>
#include <nlohmann/json.hpp>
#include <optional>
#include <string>
#include <vector>

#include <nullspace/datasets/dataset.h>
#include <nullspace/models/constraint_model.h>
#include <nullspace/problems/problem_file.h>

namespace nullspace::internal {

// rows: auto keeps rows that leave at most this fraction of the motions'
// energy unannihilated on held-out samples.
inline constexpr double kRowsAutoThreshold = 0.05;

struct ConstraintFitOptions {
  std::vector<double> width_factors = {2.0, 4.0, 8.0};
  std::vector<double> ridge_factors = {1e-4, 1e-6};
  double validation_fraction = 0.2;
};

struct ConstraintFit {
  std::shared_ptr<const ConstraintModel> model;
  int rows = 0;
  bool rows_auto = false;
  std::vector<double> rows_errors;  // held-out error per k tried (k = 1…)
  int centres = 0;
  double width = 0.0, regularization = 0.0;
  double validation_error = 0.0;  // held-out Σ‖Au‖²/Σ‖u‖² of the choice
  double training_error = 0.0;  // Σ‖Au‖²/Σ‖u‖² over every sample
  int64_t samples = 0, zero_motions = 0;
  // Revisited states (exactly equal x, two or more motions) whose motions
  // span more than m − k dimensions: one A(x) cannot annihilate them, the
  // constraint differs between the visits (reported as a warning).
  int64_t revisited_states = 0, inconsistent_states = 0;
  bool converged = true;
  std::string report;
  nlohmann::json Hyperparameters() const;
};

// Energy share of a revisited state's motions outside their best
// (m − k)-dimensional subspace above which the visits are inconsistent.
inline constexpr double kInconsistentShare = 0.05;

// `motions`: the null-space motions (data.u, or a learnt component v̂ at
// data.x). Throws InputError naming data.path on degenerate data (every
// motion zero, k ≥ D, rows not determined, no J columns for form task).
ConstraintFit FitConstraint(const ProblemSpec& spec, const Dataset& data,
                            const ConstRowMatrixRef& motions,
                            const ConstraintFitOptions& options = {});

}  // namespace nullspace::internal

#endif  // NULLSPACE_SOLVERS_METHODS_CONSTRAINT_FIT_H_
