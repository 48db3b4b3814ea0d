// `method: potential` on data files too large to hold: two streaming passes
// over the CSV file, so memory stays a small multiple of the model (P² per
// thread plus one chunk of rows and a bounded reservoir), not of the data.
//
//   pass 1: read the file in chunks (datasets/io/csv.h CsvReader), validate
//           every row, keep a fixed-seed sample of at most `reservoir` rows
//           (datasets/priority_sample.h: the same rows however the data are
//           split into shards or processes) and the global statistics
//           (samples, Σ trace N, largest ‖u‖). Centres (k-means++) and the
//           width / ridge search (held-out validation) run on the reservoir.
//   pass 2: read again; each chunk's truncated-RBF rows
//           (problems/rows/truncated_rbf_rows.h) are added into the normal
//           equations (solvers/linalg/sparse_normal_equations.h) while the next
//           chunk is parsed on another thread. One Cholesky solve at the end.
//
// Under mpirun (base/communicator.h) each process reads its share of the
// shards (ShardsOfProcess) in both passes (solvers/streamed_file.h, shared
// with the streamed policy and integrate fits); the statistics, the samples
// and the normal equations are reduced to rank 0 in a fixed order, and rank
// 0 places the centres, searches, and solves (docs/scaling.md).
//
// No robust loss (that needs iterations over the data). When the file has
// at most `reservoir` rows, the reservoir is the whole file and the result
// equals the in-memory FitPotential with linear_solver: normal_equations
// (tests/scale/ checks 1e-8).
//
//   if (ShouldStream(spec)) result = SolvePotentialStreaming(spec);
#ifndef NULLSPACE_SOLVERS_STREAMING_SOLVE_H_
#define NULLSPACE_SOLVERS_STREAMING_SOLVE_H_

#include <cstdint>

#include <nullspace/problems/problem_file.h>
#include <nullspace/solvers/solve.h>

namespace nullspace {

struct StreamingOptions {
  // Rows parsed per chunk.
  int64_t chunk_rows = 32768;
  // Rows kept for centre placement and the hyper-parameter search.
  int64_t reservoir = 50000;
  // ShouldStream: data files at least this large (bytes) are streamed.
  int64_t min_bytes = int64_t{200} << 20;
};

// True when the problem can and should be streamed: method potential,
// policy (solvers/methods/policy_streaming.h) or integrate
// (solvers/methods/integrate_streaming.h), model rbf, loss none, linear_solver
// auto or normal_equations, and CSV data (one file or shards) of at least
// options.min_bytes in all.
bool ShouldStream(const ProblemSpec& spec,
                  const StreamingOptions& options = {});

// The streamed solvers, one per method, all of one shape: solve `spec` by
// streaming spec.data; throw InputError like the in-memory fit (bad rows
// name the file and line).
//   potential  (above; like FitPotential)
//   policy     model rbf (solvers/methods/policy_streaming.h; like SolvePolicy)
//   integrate  (solvers/methods/integrate_streaming.h; like FitIntegrate, and a
//              trajectory whose rows are not consecutive names its line)
SolveResult SolvePotentialStreaming(const ProblemSpec& spec,
                                    const StreamingOptions& options = {});
SolveResult SolvePolicyStreaming(const ProblemSpec& spec,
                                 const StreamingOptions& options = {});
SolveResult SolveIntegrateStreaming(const ProblemSpec& spec,
                                    const StreamingOptions& options = {});

}  // namespace nullspace

#endif  // NULLSPACE_SOLVERS_STREAMING_SOLVE_H_
