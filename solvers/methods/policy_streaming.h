// `method: policy` (model rbf) on data files too large to hold: the two
// passes of solvers/streamed_file.h. Pass 1 keeps a reservoir sample on which
// the centres (k-means++) and the width/ridge search run, as FitPolicy's
// ChooseRbfPolicy (solvers/methods/policy_fit.h); pass 2 adds every chunk's
// residuals (known projection N_n a − u_n, or the norm-weighted
// inconsistency ûᵀa − ‖u‖ with the weights c_n = ‖u_n‖ / max ‖u‖ over the
// whole data) to the Kronecker-structured normal equations
// (solvers/linalg/kronecker_normal_equations.h). One Cholesky solve at the end.
// Under mpirun each process reads its share of the shards and the sums are
// reduced exactly to rank 0 (docs/scaling.md).
//
// Memory: (K·D)² per accumulation thread, one chunk being summed and one
// being parsed, the reservoir; independent of the number of samples. No
// robust loss, no local linear model (they go to the in-memory path). A
// file of at most `reservoir` rows gives the in-memory fit with
// linear_solver: normal_equations to rounding (tests/scale/).
//
//   if (ShouldStream(spec)) result = SolvePolicyStreaming(spec);
#ifndef NULLSPACE_SOLVERS_METHODS_POLICY_STREAMING_H_
#define NULLSPACE_SOLVERS_METHODS_POLICY_STREAMING_H_

// SolvePolicyStreaming is declared with the other streamed solvers, in one
// shape.
#include <nullspace/solvers/streaming_solve.h>

#endif  // NULLSPACE_SOLVERS_METHODS_POLICY_STREAMING_H_
