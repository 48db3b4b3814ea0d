// The normal-equations path for linear least-squares problems given as
// `LinearRows` (problems/rows/linear_rows.h):
//
//     minimise (1/R) Σ_n ‖B_n w − y_n‖² + λ‖w‖²     (R: total rows)
//
// `AccumulateNormalEquations` forms BᵀB, Bᵀy and yᵀy in one pass over the
// samples, in parallel (each thread its own partial sums, blocks of rows
// folded in with a rank update), optionally split into a training and a
// held-out part by a per-sample mask, or into any number of parts (the
// search's cross-validation folds) by `AccumulatePartNormalEquations`.
// `SolveRidge` solves the ridge system by Cholesky (LDLT when λ = 0 and the
// system is only semi-definite);
// `SquaredResidual` gives Σ‖B w − y‖² of a part from its normal equations in
// O(P²), which makes held-out validation of many candidates cheap.
//
// This path has no robust loss; robust fits go through Ceres
// (solvers/linalg/ceres_linear_fit.h), which must agree with it on plain least
// squares.
#ifndef NULLSPACE_SOLVERS_LINALG_LINEAR_LEAST_SQUARES_H_
#define NULLSPACE_SOLVERS_LINALG_LINEAR_LEAST_SQUARES_H_

#include <cstdint>
#include <functional>
#include <string>
#include <vector>

#include "problems/rows/linear_rows.h"
#include <nullspace/base/matrix.h>

namespace nullspace::internal {

// Sums over a set of samples. Invariant: lhs is P×P symmetric (both
// triangles filled), rhs has P entries.
struct NormalEquations {
  MatrixXd lhs;         // Σ B_nᵀ B_n
  VectorXd rhs;         // Σ B_nᵀ y_n
  double yy = 0.0;      // Σ ‖y_n‖²
  int64_t samples = 0;  // samples summed
  int64_t rows = 0;     // scalar rows summed (R)

  explicit NormalEquations(int p = 0)
      : lhs(MatrixXd::Zero(p, p)), rhs(VectorXd::Zero(p)) {}
  // Adds another part's sums.
  void Add(const NormalEquations& other);
  // Removes a part's sums that Add put in (e.g. one cross-validation fold).
  void Subtract(const NormalEquations& other);
};

// A held-out mask value that leaves a sample out of both parts.
inline constexpr char kSkipSample = 2;

// One pass over all samples of `rows`. With an empty `held_out`, everything
// goes to `*train`; otherwise held_out[n] == kSkipSample leaves sample n
// out entirely and any other non-zero value sends it to
// `*validation` (which may then not be null). `threads` as in
// base/parallel_for.h (0: every core).
void AccumulateNormalEquations(const LinearRows& rows,
                               const std::vector<char>& held_out, int threads,
                               NormalEquations* train,
                               NormalEquations* validation);
// One pass over the samples of `rows`, split into `parts` parts: sample n
// goes to part[n] in [0, parts), or nowhere when part[n] < 0 (an empty
// `part`: everything to part 0). Returns each part's sums (empty parts
// too). For a given thread count they are the same bit for bit run after
// run: the threads add their slices in a fixed order.
std::vector<NormalEquations> AccumulatePartNormalEquations(
    const LinearRows& rows, const std::vector<int>& part, int parts,
    int threads);
// The driver of the accumulations above, for any way of summing samples:
// `make_adder` is called once per thread; the adder it returns adds the
// samples [begin, end) (indices, ascending) into a NormalEquations (at
// least its lower triangle, which is mirrored at the end). Parts, threads
// and the fixed merge order as for AccumulatePartNormalEquations.
using SampleAdder = std::function<void(const int64_t* begin, const int64_t* end,
                                       NormalEquations* sums)>;
std::vector<NormalEquations> SumPartsOnThreads(
    int64_t samples, int parameters, const std::vector<int>& part, int parts,
    int threads, const std::function<SampleAdder()>& make_adder);

// Convenience: all samples.
NormalEquations AccumulateNormalEquations(const LinearRows& rows,
                                          int threads = 0);

struct RidgeSolution {
  VectorXd w;
  bool ok = false;      // false: the system was singular or not finite
  std::string message;  // why not ok
};

// Solves (lhs + λ·R·I) w = rhs, i.e. minimises the objective above with
// R = equations.rows. λ >= 0.
RidgeSolution SolveRidge(const NormalEquations& equations, double ridge);

// Σ‖B_n w − y_n‖² over the samples of `equations`, from its sums (clamped at
// 0 against rounding).
double SquaredResidual(const NormalEquations& equations, const VectorXd& w);

// Σ‖B_n w − y_n‖² over all samples, evaluated row by row (exact, slower).
double SquaredResidual(const LinearRows& rows, const VectorXd& w,
                       int threads = 0);

}  // namespace nullspace::internal

#endif  // NULLSPACE_SOLVERS_LINALG_LINEAR_LEAST_SQUARES_H_
