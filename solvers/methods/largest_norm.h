// The largest-norm rule (seed paper, Lemma 3.1) and the iterative training
// scheme it suggests.
//
// Lemma 3.1: of several observations a_i = N_i a of one policy at one state,
// the one with the largest norm lies closest to a. For an orthogonal
// projection N_i, ‖a − N_i a‖² = ‖a‖² − ‖N_i a‖², so the distance to a
// falls exactly as the norm grows (fewer constraints, larger norms). With a
// weighted pseudo-inverse (W ≠ I) N_i is oblique and the ordering can fail.
//
// `SelectLargestNorm` applies the rule directly: a row is kept when no
// other row within `radius` of its state has a larger action.
//
// `TrainWithLargestNorm` is the iterative scheme: fit a plain regression
// model f of u on x (an RBF policy, solvers/methods/policy_fit.h, residual
// f(x_n) − u_n); then repeatedly drop the samples whose observed norm is
// below the model's, ‖u_n‖ < (1 − slack)·‖f(x_n)‖ — those are more
// constrained than their neighbours' average — and refit on the rest,
// until the kept set stops changing. The model climbs towards the
// largest-norm observations around each state and so towards a; in the
// limit of one constant constraint it learns the constrained policy
// N(x)a(x), as the paper notes.
#ifndef NULLSPACE_SOLVERS_METHODS_LARGEST_NORM_H_
#define NULLSPACE_SOLVERS_METHODS_LARGEST_NORM_H_

#include <cstdint>
#include <memory>
#include <string>
#include <vector>

#include "solvers/methods/policy_fit.h"
#include <nullspace/base/matrix.h>
#include <nullspace/models/policy_model.h>

namespace nullspace::internal {

// Rows n with ‖u_n‖ >= ‖u_m‖ for every row m whose state is within `radius`
// of x_n (ties go to the smaller row index); increasing order.
std::vector<int64_t> SelectLargestNorm(const RowMatrix& x, const RowMatrix& u,
                                       double radius);

struct LargestNormOptions {
  PolicyFitOptions fit;     // the regression model (auto values chosen once)
  int max_iterations = 10;  // refits after the first
  // Keep n when ‖u_n‖ >= (1 − slack)‖f(x_n)‖; the slack absorbs the noise
  // so that unconstrained samples are not dropped for being noisy.
  double slack = 0.05;
  int min_samples = 10;  // stop before keeping fewer samples than this
};

struct LargestNormIteration {
  int64_t kept = 0;           // samples used for this fit
  double training_rms = 0.0;  // RMS of f(x_n) − u_n over them
};

struct LargestNormTraining {
  std::shared_ptr<const PolicyModel> model;
  std::vector<int64_t> kept;                  // the final training set
  std::vector<LargestNormIteration> history;  // one entry per fit
  // Every model fitted, history[i]'s in models[i] (the first is the plain
  // regression on all samples).
  std::vector<std::shared_ptr<const PolicyModel>> models;
  bool converged = false;  // the kept set stopped changing
  std::string report;
};

// x, u: N×D, N >= 1. Throws InputError (naming `path`) when no sample has a
// non-zero action.
LargestNormTraining TrainWithLargestNorm(const RowMatrix& x, const RowMatrix& u,
                                         const LargestNormOptions& options,
                                         const std::string& path = "data");

}  // namespace nullspace::internal

#endif  // NULLSPACE_SOLVERS_METHODS_LARGEST_NORM_H_
