// One function per method of the problem file; solvers/solve.cc dispatches
// to them after the data has been read and `projection` resolved.
#ifndef NULLSPACE_SOLVERS_METHODS_METHOD_SOLVERS_H_
#define NULLSPACE_SOLVERS_METHODS_METHOD_SOLVERS_H_

#include <nullspace/solvers/solve.h>

namespace nullspace {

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

// v̂(x_n) of a component model at the rows of x.
RowMatrix PredictComponent(const PolicyModel& model, const RowMatrix& x);
// N̂(x_n) of a constraint model at the samples (N×D², as the N columns).
// Throws InputError when a task-row model meets data without J columns or
// the rows are rank deficient at a sample.
RowMatrix PredictProjections(const ConstraintModel& model,
                             const Dataset& points);
// Report lines (and training entries) of nPOE on `motions` and, when the
// data has a and N columns, nPPE.
std::string DescribeConstraintMetrics(const Dataset& data,
                                      const RowMatrix& motions,
                                      const RowMatrix& projections,
                                      nlohmann::json* training);

}  // namespace nullspace

#endif  // NULLSPACE_SOLVERS_METHODS_METHOD_SOLVERS_H_
