// LinearRows whose rows are Kronecker products: a model linear in a K×D
// weight matrix W (row-major, θ = vec(W), θ[k·D + d] = W(k, d)) through
// per-sample features f_n (K values), a(x_n) = Wᵀf_n, and a residual block
// R_n a(x_n) − y_n (R_n: rows_n × D). Row j of B_n is kron(f_n, R_n,j), so
//
//     B_nᵀB_n = (f_n f_nᵀ) ⊗ (R_nᵀR_n),   B_nᵀy_n = f_n ⊗ (R_nᵀy_n).
//
// The normal equations then need, per sample, only the D(D+1)/2 weighted
// K×K Grams Σ_n (R_nᵀR_n)_de f_n f_nᵀ instead of the (K·D)² outer products
// of the rows (solvers/linalg/kronecker_normal_equations.h; the policy fits,
// solvers/methods/policy_fit.h). `Rows` is built from the factors, so every
// other consumer (Ceres, the row-by-row residual) sees the same problem.
#ifndef NULLSPACE_PROBLEMS_ROWS_KRONECKER_ROWS_H_
#define NULLSPACE_PROBLEMS_ROWS_KRONECKER_ROWS_H_

#include <cstddef>
#include <cstdint>
#include <vector>

#include "problems/rows/linear_rows.h"

namespace nullspace::internal {

class KroneckerRows : public LinearRows {
 public:
  // K and D; num_parameters() is K·D.
  virtual int num_features() const = 0;
  virtual int block_dim() const = 0;
  // f_n (num_features() values), R_n (NumRows(n) × D, row-major) and y_n
  // (NumRows(n) values). Const and thread-safe, like Rows.
  virtual void Factors(int64_t n, double* features, double* block,
                       double* target) const = 0;

  int num_parameters() const final { return num_features() * block_dim(); }
  void Rows(int64_t n, double* jacobian, double* target) const final {
    const int k_count = num_features(), dim = block_dim();
    const int m = NumRows(n);
    thread_local std::vector<double> f, r;
    f.resize(static_cast<size_t>(k_count));
    r.resize(static_cast<size_t>(m) * dim);
    Factors(n, f.data(), r.data(), target);
    const int p = k_count * dim;
    for (int j = 0; j < m; ++j) {
      double* out = jacobian + static_cast<ptrdiff_t>(j) * p;
      const double* rj = r.data() + static_cast<ptrdiff_t>(j) * dim;
      for (int k = 0; k < k_count; ++k) {
        for (int d = 0; d < dim; ++d) out[k * dim + d] = f[k] * rj[d];
      }
    }
  }
};

}  // namespace nullspace::internal

#endif  // NULLSPACE_PROBLEMS_ROWS_KRONECKER_ROWS_H_
