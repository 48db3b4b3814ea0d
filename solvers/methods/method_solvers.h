// One function per method of the problem file; solvers/solve.cc dispatches
// to them after the data has been read and `projection` resolved.
#ifndef NULLSPACE_SOLVERS_METHODS_METHOD_SOLVERS_H_
#define NULLSPACE_SOLVERS_METHODS_METHOD_SOLVERS_H_

#include <nullspace/solvers/solve.h>

namespace nullspace::internal {

// method: potential (solvers/methods/potential_solver.cc)
SolveResult SolvePotential(const ProblemSpec& spec, const Dataset& data,
                           ProjectionMode projection);
// method: integrate (solvers/methods/integrate_solver.cc)
SolveResult SolveIntegrate(const ProblemSpec& spec, const Dataset& data);
// method: policy (solvers/methods/policy_solver.cc)
SolveResult SolvePolicy(const ProblemSpec& spec, const Dataset& data,
                        ProjectionMode projection);
// method: euclid (solvers/methods/euclid_solver.cc)
SolveResult SolveEuclid(const ProblemSpec& spec, const Dataset& data);
// method: component (solvers/methods/component_solver.cc)
SolveResult SolveComponent(const ProblemSpec& spec, const Dataset& data);
// method: constraint (solvers/methods/constraint_solver.cc)
SolveResult SolveConstraint(const ProblemSpec& spec, const Dataset& data);

// N̂(x_n) of a constraint model at the samples (N×D², as the N columns).
// Throws InputError when a task-row model meets data without J columns or
// the rows are rank deficient at a sample.
RowMatrix PredictProjections(const ConstraintModel& model,
                             const Dataset& points);
// Report lines (and `figures` entries) of a learnt component v̂ at the
// data: nNPE, Σ‖v̂‖²/Σ‖u‖², nUPE of v when the data has v columns with
// variance (else a line saying why not), and a warning when v̂ is almost
// zero (the raw commands have no null-space part) — never a NaN.
std::string DescribeComponentMetrics(const Dataset& data, const RowMatrix& v,
                                     nlohmann::json* figures);
// Σ‖v̂‖²/Σ‖u‖² below which the learnt component counts as zero.
inline constexpr double kZeroComponentShare = 1e-4;
// Report lines (and training entries) of nPOE on `motions` and, when the
// data has a and N columns, nPPE.
std::string DescribeConstraintMetrics(const Dataset& data,
                                      const ConstRowMatrixRef& motions,
                                      const RowMatrix& projections,
                                      nlohmann::json* training);

}  // namespace nullspace::internal

#endif  // NULLSPACE_SOLVERS_METHODS_METHOD_SOLVERS_H_
