// The linear residuals a general (not necessarily conservative) policy fit
// minimises. Sample n contributes the block
//   R_n a(x_n) − y_n        (R_n is r_n×D, y_n has r_n entries)
// and the fit minimises Σ_n ρ(‖R_n a(x_n) − y_n‖²) + λ‖θ‖² over the model's
// parameters θ (solvers/methods/policy_fit.h). The blocks:
//   - known projection:   R_n = N_n,           y_n = u_n;
//   - unknown projection: R_n = c_n û_nᵀ (1×D), y_n = c_n ‖u_n‖ — the
//     inconsistency residual of Howard et al. 2009 (minimising
//     ‖û_n û_nᵀ a − u_n‖² reduces to û_nᵀa − ‖u_n‖), each sample weighted
//     by c_n = ‖u_n‖ / max_m ‖u_m‖ (`InconsistencyWeighting::kByNorm`, the
//     default). The weight is a noise model, not a change of residual:
//     noise ε in u_n turns û_n by about ε/‖u_n‖, so the unweighted residual
//     of a short observation is noise-dominated; c_n makes the residual
//     noise uniform (c_n(û_nᵀa − ‖u_n‖) ∝ u_nᵀa − ‖u_n‖², Euclid's
//     equation). `kUniform` is CCL's unweighted fit. Samples with u_n = 0
//     carry no direction and are left out and counted;
//   - reconstructed points (euclid): R_p = S_p V_pᵀ, y_p = S_p V_pᵀ â_p with
//     V_p the D×r basis of the span observed at point p and S_p its singular
//     values (solvers/methods/euclid_reconstruction.h): the reconstruction
//     weighted by its precision. A rank-deficient point constrains only the
//     span it saw, an ill-conditioned one (near-parallel constraints) mostly
//     its well-observed directions, and a full-rank well-conditioned one all of
//     a. (‖S Vᵀ(a − â)‖² equals the point's stacked Euclid residuals
//     Σ_i (a_iᵀa − ‖a_i‖²)² up to a constant: the same weighting as the
//     norm-weighted inconsistency residual.)
//   - direct regression:  R_n = I, y_n = t_n (used by the largest-norm
//     training scheme).
//
// Invariant: begin has size()+1 entries, begin[0] = 0, begin[size()] =
// rows.rows() = targets.size(); sample n's rows are [begin[n], begin[n+1]).
#ifndef NULLSPACE_SOLVERS_METHODS_POLICY_RESIDUALS_H_
#define NULLSPACE_SOLVERS_METHODS_POLICY_RESIDUALS_H_

#include <cstdint>
#include <string>
#include <vector>

#include "solvers/methods/euclid_reconstruction.h"
#include <nullspace/base/matrix.h>
#include <nullspace/datasets/dataset.h>

namespace nullspace::internal {

struct PolicyResiduals {
  std::string path;  // the data file, for messages
  std::string kind;  // "known projection", "inconsistency", ...
  int dim = 0;
  RowMatrix x;                  // samples' states, size()×D
  RowMatrix rows;               // stacked R_n, M×D
  VectorXd targets;             // stacked y_n, M
  std::vector<int64_t> begin;   // offsets into rows, size()+1
  std::vector<int64_t> source;  // the data row (or point) of each sample
  int64_t left_out = 0;         // samples dropped (u = 0)

  int64_t size() const { return x.rows(); }
  int64_t RowCount(int64_t n) const { return begin[n + 1] - begin[n]; }
  // The samples `samples` (indices into this), with their rows.
  PolicyResiduals Subset(const std::vector<int64_t>& samples) const;
};

enum class InconsistencyWeighting {
  kByNorm,   // c_n = ‖u_n‖ / max ‖u‖ (uniform residual noise)
  kUniform,  // c_n = 1 (CCL's learn_ccl_pi)
};

PolicyResiduals KnownProjectionResiduals(const Dataset& data);
// `largest_norm` > 0: max ‖u‖ over a larger data set that `data` is part
// of (a chunk or sample of a streamed file), for c_n and the zero-action
// rule; 0: over `data`.
PolicyResiduals InconsistencyResiduals(
    const Dataset& data,
    InconsistencyWeighting weighting = InconsistencyWeighting::kByNorm,
    double largest_norm = 0.0);
// One sample per point with rank >= 1 (rank-0 points are left out).
PolicyResiduals ReconstructionResiduals(const EuclidReconstruction& r,
                                        const std::string& path);
PolicyResiduals DirectResiduals(const RowMatrix& x, const RowMatrix& targets,
                                const std::string& path);

}  // namespace nullspace::internal

#endif  // NULLSPACE_SOLVERS_METHODS_POLICY_RESIDUALS_H_
