// Placeholders until each method's solver lands; each is removed by the
// change that implements its method.
#include "base/error.h"
#include "solvers/method_solvers.h"

namespace nullspace {

SolveResult SolvePotential(const ProblemSpec& spec, const Dataset&,
                           ProjectionMode) {
  ThrowInputError(spec.path, "method 'potential' is not available yet");
}
SolveResult SolveIntegrate(const ProblemSpec& spec, const Dataset&) {
  ThrowInputError(spec.path, "method 'integrate' is not available yet");
}

}  // namespace nullspace
