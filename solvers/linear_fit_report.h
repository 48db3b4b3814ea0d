// Shared by the RBF solvers: the final fit of a LinearRows problem (Ceres or
// normal equations, as the problem file's solver section says), its report
// lines and the JSON it leaves in the model file's "training".
#ifndef NULLSPACE_SOLVERS_LINEAR_FIT_REPORT_H_
#define NULLSPACE_SOLVERS_LINEAR_FIT_REPORT_H_

#include <nlohmann/json.hpp>
#include <string>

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

// Fits `rows` with ridge λ as `solver` asks: through Ceres (the default; a
// robust loss starts from the least-squares solution), or on the normal
// equations for `linear_solver: normal_equations` (no robust loss: an
// InputError naming `path`). Reports iterations, termination, RMS residual
// and, for plain Ceres fits, the largest difference to the normal-equations
// solution. Throws InputError when the weights are not determined.
FinalLinearFit FitLinearRowsFinal(const LinearRows& rows, double ridge,
                                  const SolverSpec& solver,
                                  const std::string& path);

}  // namespace nullspace

#endif  // NULLSPACE_SOLVERS_LINEAR_FIT_REPORT_H_
