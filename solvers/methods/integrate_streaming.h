// `method: integrate` on data files too large to hold: the two passes of
// solvers/streamed_file.h, the sample made of whole trajectories
// (datasets/trajectory_sample.h), on one process or spread over the
// processes of mpirun (each reads whole shards, so whole trajectories, and
// eliminates their offsets itself). The centres and the width/ridge search run
// on the reservoir (ChooseIntegrate, solvers/methods/integrate_solver.h); pass
// 2 integrates every complete trajectory as it is read (a trajectory cut by a
// chunk boundary is carried into the next chunk) and adds its rows with the
// trajectory's offset eliminated — the Schur complement of the offsets,
// problems/rows/trajectory_potential.h CentredTrajectoryRows — to the K×K
// normal equations. The offsets are never unknowns: memory is K² per thread
// plus a chunk and the reservoir, whatever the number of trajectories.
//
// No robust loss (that needs iterations over the data). A file of at most
// `reservoir` rows gives the in-memory fit with linear_solver:
// normal_equations to rounding (tests/scale/).
//
//   if (ShouldStream(spec)) result = SolveIntegrateStreaming(spec);
#ifndef NULLSPACE_SOLVERS_METHODS_INTEGRATE_STREAMING_H_
#define NULLSPACE_SOLVERS_METHODS_INTEGRATE_STREAMING_H_

// SolveIntegrateStreaming is declared with the other streamed solvers, in one
// shape.
#include <nullspace/solvers/streaming_solve.h>

#endif  // NULLSPACE_SOLVERS_METHODS_INTEGRATE_STREAMING_H_
