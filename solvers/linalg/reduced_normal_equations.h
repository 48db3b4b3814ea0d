// Normal equations summed over chunks and processes so that the totals do
// not depend on how the data are split: each chunk's Σ BᵀB, Σ Bᵀy, Σ‖y‖²
// are added in double-double (base/compensated_sum.h), on each process and
// in the reduction tree to rank 0 (base/communicator.h), and rounded once.
// The streamed fits (potential, policy, integrate) all sum this way, so the
// P-process model equals the one-process model (docs/scaling.md).
//
//   ReducedNormalEquations sums(k);
//   for each chunk: sums.Add(AccumulateNormalEquations(rows, threads));
//   std::vector<double> counters = {chunks, ...};
//   NormalEquations total = sums.ReduceToRoot(&counters);  // on rank 0
#ifndef NULLSPACE_SOLVERS_LINALG_REDUCED_NORMAL_EQUATIONS_H_
#define NULLSPACE_SOLVERS_LINALG_REDUCED_NORMAL_EQUATIONS_H_

#include <cstdint>
#include <vector>

#include "base/compensated_sum.h"
#include "solvers/linalg/linear_least_squares.h"

namespace nullspace::internal {

class ReducedNormalEquations {
 public:
  explicit ReducedNormalEquations(int64_t k);

  // Adds one part's sums exactly (and its samples and rows).
  void Add(const NormalEquations& part);

  // The totals over every process of World(), on rank 0 (the others get
  // unspecified values), with `counters` summed alongside (plainly: counts
  // and the like, the same on every process' list). `bytes`: the message
  // each process sends, 2 (K² + K + 1) + counters + 2 doubles.
  NormalEquations ReduceToRoot(std::vector<double>* counters,
                               double* bytes = nullptr) const;

 private:
  int64_t k_;
  CompensatedSum exact_;
  int64_t samples_ = 0, rows_ = 0;
};

}  // namespace nullspace::internal

#endif  // NULLSPACE_SOLVERS_LINALG_REDUCED_NORMAL_EQUATIONS_H_
