// What a solve did, typed: the method and projection used, the data, the
// solver path and its convergence, the training fit and the times, with two
// readable forms. Solve() (solvers/solve.h) fills it for every method.
//
//   const SolveResult result = Solve(spec);
//   std::puts(result.summary.BriefReport().c_str());   // one line
//   std::fputs(result.summary.FullReport().c_str(), stdout);  // as `solve`
//
// The model file keeps its own "training" JSON (docs/interface.md); these
// fields are read from it where the solver put them there.
#ifndef NULLSPACE_SOLVERS_SOLVE_SUMMARY_H_
#define NULLSPACE_SOLVERS_SOLVE_SUMMARY_H_

#include <cstdint>
#include <limits>
#include <string>

#include <nullspace/problems/problem_file.h>

namespace nullspace {

struct ModelFile;

struct SolveSummary {
  Method method = Method::kPotential;
  // As used: auto resolved to known or unknown.
  ProjectionMode projection = ProjectionMode::kUnknown;
  std::string data_path;
  // Samples used in the final fit (-1: the solver did not say).
  int64_t samples = -1;
  int dim = 0;
  // The data file was streamed in two passes (solvers/streaming_solve.h)
  // instead of read whole.
  bool streamed = false;
  // Seconds spent reading the data file (-1: not measured, e.g. streamed or
  // the data came from the caller) and in the solver.
  double read_seconds = -1.0;
  double solve_seconds = 0.0;
  // The final fit: "normal_equations", "ceres_dense_qr", … or the solver
  // named in the model's training ("ceres", "euclid", …); empty if none.
  std::string solver_path;
  std::string solver_path_reason;
  bool converged = false;
  // Training fit (NaN when the method does not report it).
  double rms_residual = std::numeric_limits<double>::quiet_NaN();
  double relative_residual = std::numeric_limits<double>::quiet_NaN();
  // The solver's own lines (chosen hyper-parameters, Ceres' summary, …).
  std::string solver_report;

  // One line: method, projection, samples, path, convergence and time.
  std::string BriefReport() const;
  // What `nullspace solve` prints: the data line (when read) and the
  // solver's lines.
  std::string FullReport() const;
};

// The typed summary of a finished solve: `model` is the result's model file
// (its "training" supplies path, residuals and sample count), `report` the
// solver's lines.
SolveSummary SummariseSolve(const ProblemSpec& spec, ProjectionMode projection,
                            const ModelFile& model, const std::string& report,
                            bool converged);

}  // namespace nullspace

#endif  // NULLSPACE_SOLVERS_SOLVE_SUMMARY_H_
