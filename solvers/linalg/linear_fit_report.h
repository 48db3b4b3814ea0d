// Shared by the RBF solvers: the final fit of a LinearRows problem (Ceres or
// normal equations, as the problem file's solver section says), its report
// lines and the JSON it leaves in the model file's "training".
#ifndef NULLSPACE_SOLVERS_LINALG_LINEAR_FIT_REPORT_H_
#define NULLSPACE_SOLVERS_LINALG_LINEAR_FIT_REPORT_H_

#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "problems/rows/linear_rows.h"
#include <nullspace/base/matrix.h>
#include <nullspace/problems/problem_file.h>

namespace nullspace::internal {

struct FinalLinearFit {
  VectorXd w;
  bool converged = false;
  std::string report;       // lines for the solve report
  nlohmann::json training;  // for ModelFile::training
};

// Fits `rows` with ridge λ as `solver` asks: through Ceres (the default,
// started from the normal-equations solution, or from zero with
// `ceres_from_zero`), or on the normal
// equations for `linear_solver: normal_equations` (no robust loss: an
// InputError naming `path`). Reports iterations, termination, RMS residual
// and, for plain Ceres fits, the largest difference to the normal-equations
// solution. Throws InputError when the weights are not determined.
FinalLinearFit FitLinearRowsFinal(const LinearRows& rows, double ridge,
                                  const SolverSpec& solver,
                                  const std::string& path,
                                  bool ceres_from_zero = false);

// The end of every final fit: throws InputError naming `path` unless `w` is
// finite, then appends the "training fit" line (RMS and relative squared
// residual from `squared_residual` over `rows` rows with Σ‖y‖² = `yy`), the
// not-converged warning, and the same figures to `fit->training`.
void ReportTrainingFit(const VectorXd& w, double squared_residual, int64_t rows,
                       double yy, const std::string& path, FinalLinearFit* fit);

// The iteratively-reweighted-least-squares weight of every sample of `rows`
// at parameters w under the solver's loss: ρ'(‖r_n‖²), i.e. 1 for `none`,
// min(1, a/‖r_n‖) for Huber and 1/(1 + ‖r_n‖²/a²) for Cauchy (a =
// loss_scale), divided by their largest value and floored at 10⁻⁶. Used to
// make the
// hyper-parameter search robust too.
// `*largest` (optional) receives the largest weight before normalising: a
// ridge chosen on the normalised weights corresponds to ridge·largest in the
// robust objective (whose data term a tiny loss scale shrinks).
std::vector<double> RobustSampleWeights(const LinearRows& rows,
                                        const VectorXd& w,
                                        const SolverSpec& solver,
                                        double* largest = nullptr);

// The IRLS weight ρ'(s) of a squared residual norm s under the loss.
double RobustWeight(double squared, const SolverSpec& solver);

}  // namespace nullspace::internal

#endif  // NULLSPACE_SOLVERS_LINALG_LINEAR_FIT_REPORT_H_
