// Shared by the RBF solvers: the final fit of a LinearRows problem (Ceres or
// normal equations, as the problem file's solver section says), its report
// lines and the JSON it leaves in the model file's "training".
#ifndef NULLSPACE_SOLVERS_LINEAR_FIT_REPORT_H_
#define NULLSPACE_SOLVERS_LINEAR_FIT_REPORT_H_

#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "base/matrix.h"
#include "problems/linear_rows.h"
#include "problems/problem_file.h"

namespace nullspace {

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

// The iteratively-reweighted-least-squares weight of every sample of `rows`
// at parameters w under the solver's loss: ρ'(‖r_n‖²), i.e. 1 for `none`,
// min(1, a/‖r_n‖) for Huber and 1/(1 + ‖r_n‖²/a²) for Cauchy (a =
// loss_scale). Used to make the hyper-parameter search robust too.
std::vector<double> RobustSampleWeights(const LinearRows& rows,
                                        const VectorXd& w,
                                        const SolverSpec& solver);

}  // namespace nullspace

#endif  // NULLSPACE_SOLVERS_LINEAR_FIT_REPORT_H_
