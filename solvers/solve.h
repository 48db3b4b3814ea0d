// The entry point that turns a problem and its data into a model file:
// Solve(spec) reads the data (or streams it: solvers/streaming_solve.h
// ShouldStream), picks the method's solver, runs it and returns the model
// with a typed summary (solvers/solve_summary.h).
//
//   const ProblemSpec spec = ReadProblemFile("problem.yaml");
//   const SolveResult result = Solve(spec);
//   WriteModelFile(spec.output, result.model);
//   std::fputs(result.summary.FullReport().c_str(), stdout);
//
// Each method has its own solver file (potential_solver.h, …); this file only
// dispatches, so the command-line app and embedding code share one path.
#ifndef NULLSPACE_SOLVERS_SOLVE_H_
#define NULLSPACE_SOLVERS_SOLVE_H_

#include <string>

#include <nullspace/datasets/dataset.h>
#include <nullspace/models/model_file.h>
#include <nullspace/problems/problem_file.h>
#include <nullspace/solvers/solve_summary.h>

namespace nullspace {

struct SolveResult {
  ModelFile model;
  // Deprecated: the solver's lines, the same as summary.solver_report (use
  // summary.FullReport()). Kept while method solvers still fill it.
  std::string report;
  bool converged = false;  // false: the solver stopped early (reported)
  // euclid only: the per-point reconstruction, written to
  // `ProblemSpec::reconstructed` when set (columns x…, a…, rank, count).
  std::vector<std::string> reconstruction_columns;
  RowMatrix reconstruction;
  // Filled by Solve() from the fields above and the model's "training".
  SolveSummary summary;
};

// What the data must contain for this problem (u; N when the projection is
// known; traj for integrate).
DatasetRequirements RequirementsFor(const ProblemSpec& spec);

// Resolves `projection: auto` against the data: known when N is present.
ProjectionMode ResolveProjection(const ProblemSpec& spec, const Dataset& data);

// Marks a model as trained with `projection: robot` (its model file records
// the robot and the constraint names).
void RecordRobotProjection(const ProblemSpec& spec, SolveResult* result);

// Runs the problem on spec.data: streamed when ShouldStream(spec) (large
// files, method potential without a robust loss), else read whole and passed
// to the overload below. Throws InputError for bad files and data.
SolveResult Solve(const ProblemSpec& spec);

// Runs the problem on data already in memory. Throws InputError when the
// data cannot determine the model (named with the data file).
SolveResult Solve(const ProblemSpec& spec, const Dataset& data);

}  // namespace nullspace

#endif  // NULLSPACE_SOLVERS_SOLVE_H_
