// Placeholders until each method's solver lands; each is removed by the
// change that implements its method.
#include "base/error.h"
#include "solvers/method_solvers.h"

namespace nullspace {

SolveResult SolvePolicy(const ProblemSpec& spec, const Dataset&,
                        ProjectionMode) {
  ThrowInputError(spec.path, "method 'policy' is not available yet");
}
SolveResult SolveEuclid(const ProblemSpec& spec, const Dataset&) {
  ThrowInputError(spec.path, "method 'euclid' is not available yet");
}

}  // namespace nullspace
