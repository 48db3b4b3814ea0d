// Truncated (compactly supported) Gaussian RBF potential residuals: the
// projected-gradient rows of problems/rows/potential_rows.h, but each sample
// touches only the centres within a cut-off radius of it, so the Jacobian
// is sparse and its non-zeros grow linearly in the samples.
//
// A basis function is dropped at x when ψ_k(x) < cutoff, i.e. beyond the
// radius r = σ·sqrt(2 ln(1/cutoff)) (cutoff 1e-8: r ≈ 6.07σ). The dropped
// terms change ∇φ by at most cutoff·(r/σ²)·Σ|w_k| — negligible — and the
// model file keeps the untruncated Gaussian basis. Near centres are found
// with a k-d tree (nanoflann) over the centres.
//
//   TruncatedPotentialRows rows(&basis, &data, /*known=*/true, {}, 1e-8);
//   rows.LocalRows(n, &centres, jacobian, target);   // sparse form
//   rows.Rows(n, dense_jacobian, target);            // LinearRows form
//
// Both forms describe exactly the same least-squares problem, so the dense
// (Ceres DENSE_QR, dense normal equations) and sparse paths agree on it.
//
// Invariants: LocalRows returns the near centres in ascending order, and
// Rows(n) equals LocalRows(n) scattered into zeros. All methods are const
// and thread-safe. The basis and data set must outlive the rows.
#ifndef NULLSPACE_PROBLEMS_ROWS_TRUNCATED_RBF_ROWS_H_
#define NULLSPACE_PROBLEMS_ROWS_TRUNCATED_RBF_ROWS_H_

#include <cstdint>
#include <memory>
#include <vector>

#include "problems/rows/linear_rows.h"
#include "problems/rows/projection_factors.h"
#include <nullspace/base/matrix.h>
#include <nullspace/datasets/dataset.h>
#include <nullspace/models/gaussian_rbf.h>

namespace nullspace::internal {

// LinearRows whose sample n depends only on a few parameters.
class LocalLinearRows : public LinearRows {
 public:
  // The parameters sample n touches (ascending) into `*parameters`, its
  // rows restricted to them (NumRows(n) × parameters->size(), row-major)
  // into `jacobian`, which has room for NumRows(n) × num_parameters()
  // values (so a sample that touches every parameter writes its dense rows
  // straight into a block of them), and y_n into `target`.
  virtual void LocalRows(int64_t n, std::vector<int>* parameters,
                         double* jacobian, double* target) const = 0;
  // Parameters are ordered so that neighbouring indices are near in space
  // (used to group them into Ceres parameter blocks). Default: as given.
};

// Local rows (rows × parameters.size(), row-major) spread over all p
// parameters: dense (rows × p, row-major) gets them at their parameters and
// zeros elsewhere. The two buffers must not overlap.
void SpreadLocalRows(const double* local, const std::vector<int>& parameters,
                     int rows, int p, double* dense);

// Radius searches over a fixed set of centres.
class NearCentres {
 public:
  NearCentres(const RowMatrix& centres, double radius);
  ~NearCentres();
  // Indices of the centres within `radius` of x, ascending.
  void Find(const double* x, std::vector<int>* out) const;
  double radius() const { return radius_; }

 private:
  struct Tree;
  std::unique_ptr<Tree> tree_;
  double radius_;
};

// The cut-off radius for a width and a relative cut-off value.
double TruncationRadius(double width, double cutoff);

class TruncatedPotentialRows : public LocalLinearRows {
 public:
  // known: residual N_n ∇φ(x_n) − u_n (D rows; needs the projection);
  // otherwise û_nᵀ∇φ(x_n) − ‖u_n‖ (1 row; `samples` must be those with
  // u ≠ 0). `samples` selects rows of `data`, empty meaning all. 0 < cutoff
  // < 1 (CHECKed).
  // Unknown rows are norm-weighted as UnknownProjectionRows, with the same
  // `action_scale` rule.
  // Known rows with `factors` (of all of `data`; must outlive the rows):
  // rank(N_n) equivalent rows per sample (problems/rows/projection_factors.h).
  TruncatedPotentialRows(const GaussianRbf* basis, const Dataset* data,
                         bool known, std::vector<int64_t> samples,
                         double cutoff = 1e-8, double action_scale = 0.0,
                         const ProjectionFactors* factors = nullptr);

  int num_parameters() const override { return basis_->size(); }
  int64_t num_samples() const override;
  int max_rows() const override { return max_rows_; }
  int NumRows(int64_t n) const override {
    return factors_ ? factors_->rank(Sample(n)) : max_rows_;
  }
  int EquationCount(int64_t) const override { return known_ ? data_->dim : 1; }
  double ResidualOffset(int64_t n) const override {
    return factors_ ? factors_->omitted[Sample(n)] : 0.0;
  }
  void Rows(int64_t n, double* jacobian, double* target) const override;
  void LocalRows(int64_t n, std::vector<int>* parameters, double* jacobian,
                 double* target) const override;

  double radius() const { return near_.radius(); }
  // Mean fraction of the centres a sample touches, over up to `max_samples`
  // evenly spread samples.
  double NearFraction(int64_t max_samples = 2000) const;

 private:
  int64_t Sample(int64_t n) const { return samples_.empty() ? n : samples_[n]; }
  const GaussianRbf* basis_;
  const Dataset* data_;
  bool known_;
  std::vector<int64_t> samples_;
  double action_scale_ = 0.0;         // unknown rows only
  const ProjectionFactors* factors_;  // known rows only; may be null
  int max_rows_;
  NearCentres near_;
  std::vector<double>
      centres_by_dim_;  // problems/rows/projected_gradient_rows.h
};

}  // namespace nullspace::internal

#endif  // NULLSPACE_PROBLEMS_ROWS_TRUNCATED_RBF_ROWS_H_
