// One function per method of the problem file; solvers/solve.cc dispatches
// to them after the data has been read and `projection` resolved.
#ifndef NULLSPACE_SOLVERS_METHOD_SOLVERS_H_
#define NULLSPACE_SOLVERS_METHOD_SOLVERS_H_

#include "solvers/solve.h"

namespace nullspace {

// method: potential (solvers/potential_solver.cc)
SolveResult SolvePotential(const ProblemSpec& spec, const Dataset& data,
                           ProjectionMode projection);
// method: integrate (solvers/integrate_solver.cc)
SolveResult SolveIntegrate(const ProblemSpec& spec, const Dataset& data);
// method: policy (solvers/policy_solver.cc)
SolveResult SolvePolicy(const ProblemSpec& spec, const Dataset& data,
                        ProjectionMode projection);
// method: euclid (solvers/euclid_solver.cc)
SolveResult SolveEuclid(const ProblemSpec& spec, const Dataset& data);

}  // namespace nullspace

#endif  // NULLSPACE_SOLVERS_METHOD_SOLVERS_H_
