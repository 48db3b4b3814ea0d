// The projected-gradient residuals of a Gaussian RBF potential
// φ(x) = Σ_k w_k ψ_k(x), as LinearRows (problems/rows/linear_rows.h) over the
// weights w. With G(x) the K×D matrix of basis gradients, ∇φ(x) = G(x)ᵀ w.
//
// - KnownProjectionRows: the projection N_n of every sample is known;
//   residual N_n ∇φ(x_n) − u_n, D rows per sample. Holds for any
//   projection, orthogonal or not.
// - UnknownProjectionRows: N_n unknown; residual û_nᵀ ∇φ(x_n) − ‖u_n‖ with
//   û_n = u_n/‖u_n‖, one row per sample. This assumes orthogonal
//   projections (N symmetric): then û_nᵀa = aᵀN_n a/‖N_n a‖ = ‖u_n‖ for
//   the true a. Samples with u_n = 0 carry no direction and are left out
//   (see SamplesWithAction). The residual is weighted by
//   c_n = min(1, ‖u_n‖/s), s the RMS of ‖u‖ over the data: below s the rows
//   are (u_nᵀ∇φ − ‖u_n‖²)/s (Euclid's equation). Noise ε in u_n turns û_n
//   by about ε/‖u_n‖, so unweighted, the residuals of short observations
//   (a nearly along a constraint) are mostly noise; weighted, the residual
//   noise is uniform. The cap keeps outliers (huge u) at the plain residual,
//   linear in ‖u‖, so that a robust loss can still bound them. The same
//   noise model as the policy's inconsistency residual (docs/policy.md). On
//   the seed sinusoid with noise 0.1 it cut test nUPE 2–5×.
//
// As Ceres cost functions: LinearRowsCost (problems/rows/linear_rows_cost.h)
// over these rows, with the analytic Jacobian B_n.
//
// The data set and basis are held by pointer and must outlive the rows.
#ifndef NULLSPACE_PROBLEMS_ROWS_POTENTIAL_ROWS_H_
#define NULLSPACE_PROBLEMS_ROWS_POTENTIAL_ROWS_H_

#include <cstdint>
#include <memory>
#include <vector>

#include "problems/rows/linear_rows.h"
#include "problems/rows/projection_factors.h"
#include <nullspace/datasets/dataset.h>
#include <nullspace/models/gaussian_rbf.h>

namespace nullspace::internal {

class KnownProjectionRows : public LinearRows {
 public:
  // Requires data->has_u(), data->has_projection() and matching dimensions
  // (CHECKed). `samples` selects rows of `data`; empty means all. With
  // `factors` (of all of `data`, problems/rows/projection_factors.h; must
  // outlive the rows) a sample gives rank(N_n) equivalent rows.
  KnownProjectionRows(const GaussianRbf* basis, const Dataset* data,
                      std::vector<int64_t> samples = {},
                      const ProjectionFactors* factors = nullptr);

  int num_parameters() const override { return basis_->size(); }
  int64_t num_samples() const override;
  int max_rows() const override { return max_rows_; }
  int NumRows(int64_t n) const override {
    return factors_ ? factors_->rank(Sample(n)) : data_->dim;
  }
  int EquationCount(int64_t) const override { return data_->dim; }
  double ResidualOffset(int64_t n) const override {
    return factors_ ? factors_->omitted[Sample(n)] : 0.0;
  }
  void Rows(int64_t n, double* jacobian, double* target) const override;

 private:
  int64_t Sample(int64_t n) const { return samples_.empty() ? n : samples_[n]; }
  const GaussianRbf* basis_;
  const Dataset* data_;
  std::vector<int64_t> samples_;
  const ProjectionFactors* factors_;
  int max_rows_;
  std::vector<double>
      centres_by_dim_;  // problems/rows/projected_gradient_rows.h
};

class UnknownProjectionRows : public LinearRows {
 public:
  // `samples`: rows of `data` with u_n ≠ 0 (SamplesWithAction). Requires
  // data->has_u() and matching dimensions (CHECKed).
  // `action_scale`: s of the norm weighting above; <= 0 means
  // ActionScale(data->u) (problems/rows/projected_gradient_rows.h).
  UnknownProjectionRows(const GaussianRbf* basis, const Dataset* data,
                        std::vector<int64_t> samples,
                        double action_scale = 0.0);

  int num_parameters() const override { return basis_->size(); }
  int64_t num_samples() const override {
    return static_cast<int64_t>(samples_.size());
  }
  int max_rows() const override { return 1; }
  int NumRows(int64_t) const override { return 1; }
  void Rows(int64_t n, double* jacobian, double* target) const override;

 private:
  const GaussianRbf* basis_;
  const Dataset* data_;
  std::vector<int64_t> samples_;
  double action_scale_;
  std::vector<double>
      centres_by_dim_;  // problems/rows/projected_gradient_rows.h
};

// The known or unknown residual's rows (`samples` and `action_scale` as
// for the classes above; `factors` as for KnownProjectionRows, ignored by
// the unknown residual).
std::unique_ptr<LinearRows> MakePotentialRows(
    const GaussianRbf* basis, const Dataset* data, bool known,
    std::vector<int64_t> samples, double action_scale = 0.0,
    const ProjectionFactors* factors = nullptr);

// The samples whose action carries a direction: ‖u_n‖ > 10⁻¹²·max_m ‖u_m‖.
// `*left_out` (optional) receives the number of the others. Throws
// InputError naming data.path when every u_n is zero.
std::vector<int64_t> SamplesWithAction(const Dataset& data,
                                       int64_t* left_out = nullptr);

}  // namespace nullspace::internal

#endif  // NULLSPACE_PROBLEMS_ROWS_POTENTIAL_ROWS_H_
