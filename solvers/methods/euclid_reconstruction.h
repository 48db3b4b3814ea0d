// Euclid reconstruction (seed paper, Theorem 3.1): recovering the
// unconstrained policy a at one state from its projections a_i = N_i a.
//
// For an orthogonal projection N_i (symmetric, N_i² = N_i), a_i is the foot
// of the perpendicular from a onto the null space, so (a − a_i) ⊥ a_i and
//   a_iᵀ a = ‖a_i‖²        (Euclid: the triangle 0, a_i, a is right-angled).
// Stacking the observations at one state gives the linear system A a = d
// with rows a_iᵀ and d_i = ‖a_i‖² (unscaled, so that noise in the
// observations weighs the same in every equation). It is solved in the
// least-squares sense with a singular value decomposition and a relative
// rank threshold:
//   - rank D (the constraints span the space): a is recovered exactly on
//     noise-free data;
//   - rank r < D: the minimum-norm solution, which is a's component in the
//     span of the observations. Such points are flagged (`rank < D`) and are
//     never passed off as the full policy.
// Each point reports its rank, its condition number and its residual.
// With a weighted pseudo-inverse (W ≠ I) the projections are not
// orthogonal and the identity above does not hold: the residual shows it.
//
// Rows "at the same state" are grouped by solvers/methods/state_index.h (k-d
// tree, `tolerance`). Observations u = 0 carry no equation (0ᵀa = 0) and are
// counted, not used.
//
// Usage:
//   EuclidReconstruction r = ReconstructPolicy(data.x, data.u, options);
//   for (const EuclidPoint& p : r.points) if (p.full_rank()) ... p.policy ...
//   std::cout << r.Report();
#ifndef NULLSPACE_SOLVERS_METHODS_EUCLID_RECONSTRUCTION_H_
#define NULLSPACE_SOLVERS_METHODS_EUCLID_RECONSTRUCTION_H_

#include <cstdint>
#include <string>
#include <vector>

#include <nullspace/base/matrix.h>

namespace nullspace::internal {

struct EuclidOptions {
  // Rows whose states differ by at most this (Euclidean) are one point.
  double tolerance = 0.0;
  // Singular values below rank_threshold × the largest count as zero.
  double rank_threshold = 1e-10;
  // Points whose condition number exceeds this are reported as
  // ill-conditioned (near-parallel constraints amplify noise by about κ).
  double ill_conditioned = 1e6;
  // Threads for the per-point least squares (0: all cores). The result does
  // not depend on it: each point is solved alone, the totals summed in
  // point order.
  int threads = 0;
};

// The reconstruction at one point. Invariants: policy and state have D
// entries; span is D×rank with orthonormal columns; 0 <= rank <= D.
struct EuclidPoint {
  VectorXd state;            // the point's state (mean of its rows)
  VectorXd policy;           // reconstructed a (component in span if rank < D)
  int rank = 0;              // numerical rank of the observations
  int64_t count = 0;         // rows at the point (including u = 0 rows)
  int64_t zero_actions = 0;  // rows with u = 0 (no equation)
  int64_t duplicates = 0;    // rows repeating an earlier observation
  // σ_max / σ_rank of the stacked observations a_iᵀ (the conditioning of
  // the resolved part; for rank < D the full system is singular). 1 when
  // rank <= 1. Large for near-parallel constraints and for observations
  // much shorter than the others (a nearly along a constraint).
  double condition = 1.0;
  // RMS over the non-zero observations of (a_iᵀa − ‖a_i‖²)/‖a_i‖, in the
  // units of a: 0 for consistent data, noise-sized with noise, large when
  // the projections are not orthogonal or the states are not the same.
  double residual = 0.0;
  RowMatrix span;             // D×rank basis of the observed span
  VectorXd singular_values;   // the retained singular values of A, decreasing
  std::vector<int64_t> rows;  // the data rows of the point
  double extent = 0.0;        // spread of the rows' states

  bool full_rank() const { return rank == static_cast<int>(policy.size()); }
};

// The number of rows among `rows` of `m` that exactly repeat another of
// them (a sort of the row indices, O(m log m)).
int64_t CountRepeatedRows(const ConstRowMatrixRef& m,
                          const std::vector<Eigen::Index>& rows);

// Solves one point's system from its observations (rows a_iᵀ, m×D).
EuclidPoint SolveEuclidPoint(const RowMatrix& observations,
                             const EuclidOptions& options = {});

struct EuclidReconstruction {
  int dim = 0;
  double tolerance = 0.0;
  std::vector<EuclidPoint> points;

  // Summary counts over `points`.
  int64_t full_rank = 0;           // rank D
  int64_t rank_deficient = 0;      // 0 < rank < D
  int64_t no_information = 0;      // rank 0 (only u = 0)
  int64_t single_observation = 0;  // one non-zero observation
  int64_t ill_conditioned = 0;     // condition > options.ill_conditioned
  int64_t chained = 0;             // extent > tolerance (transitive groups)
  int64_t zero_actions = 0;        // rows with u = 0
  int64_t duplicates = 0;          // repeated observations
  double max_condition = 1.0;      // over full-rank points
  double median_residual = 0.0;    // over points with rank >= 1
  double max_residual = 0.0;

  // Multi-line report for `solve`: counts, conditioning, residuals and the
  // degenerate cases found.
  std::string Report() const;

  // The reconstruction file (docs/interface.md): x1…xD, a1…aD, rank,
  // count, followed by condition and residual.
  std::vector<std::string> Columns() const;
  RowMatrix Table() const;
};

// Groups the rows of (x, u) into points (StateIndex, options.tolerance) and
// solves each. x and u are N×D with N >= 1 (CHECKed).
EuclidReconstruction ReconstructPolicy(const ConstRowMatrixRef& x,
                                       const ConstRowMatrixRef& u,
                                       const EuclidOptions& options = {});

}  // namespace nullspace::internal

#endif  // NULLSPACE_SOLVERS_METHODS_EUCLID_RECONSTRUCTION_H_
