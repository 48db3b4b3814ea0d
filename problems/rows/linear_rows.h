// A least-squares problem that is linear in its parameters, given one sample
// at a time: sample n contributes rows_n scalar residuals
//
//     r_n(w) = B_n w − y_n,      B_n: rows_n × P,  y_n: rows_n,
//
// and the fit minimises  (1/R) Σ_n ‖r_n(w)‖² + λ‖w‖²  with R = Σ_n rows_n
// (so a ridge weight λ means the same whatever the data size).
//
// This is the common shape of every radial-basis fit in the toolkit: the
// potential's projected gradient N_n G(x_n)ᵀ w − u_n, the unknown-projection
// residual û_nᵀ G(x_n)ᵀ w − ‖u_n‖, the policy a = Wᵀψ under either residual,
// and the integrated potential values along trajectories. A problem
// implements `LinearRows`; the solvers then offer two interchangeable paths
// over it: accumulated normal equations (solvers/linalg/linear_least_squares.h,
// fast, used by the hyper-parameter search) and Ceres
// (problems/rows/linear_rows_cost.h, solvers/linalg/ceres_linear_fit.h, with
// robust losses).
//
// Invariants: `Rows` is const and thread-safe (called concurrently for
// different n); NumRows(n) <= max_rows() for every n.
#ifndef NULLSPACE_PROBLEMS_ROWS_LINEAR_ROWS_H_
#define NULLSPACE_PROBLEMS_ROWS_LINEAR_ROWS_H_

#include <cstdint>

namespace nullspace::internal {

class LinearRows {
 public:
  virtual ~LinearRows() = default;

  // P, the number of parameters w.
  virtual int num_parameters() const = 0;
  // The number of samples n = 0 … S−1.
  virtual int64_t num_samples() const = 0;
  // An upper bound of NumRows(n) over all samples.
  virtual int max_rows() const = 0;
  // rows_n, the number of scalar residuals of sample n (may be 0).
  virtual int NumRows(int64_t n) const = 0;
  // Writes B_n (NumRows(n) × P, row-major) to `jacobian` and y_n to
  // `target`.
  virtual void Rows(int64_t n, double* jacobian, double* target) const = 0;

  // A problem may give a shorter equivalent of a sample's residual
  // (problems/rows/projection_factors.h): ‖r_n(w)‖² = ‖B_n w − y_n‖² +
  // ResidualOffset(n) for every w, with B_n of NumRows(n) rows standing
  // for EquationCount(n) residual rows. R (the ridge's scale) counts
  // EquationCount, and reported residuals include the offset.
  virtual int EquationCount(int64_t n) const { return NumRows(n); }
  virtual double ResidualOffset(int64_t) const { return 0.0; }
};

}  // namespace nullspace::internal

#endif  // NULLSPACE_PROBLEMS_ROWS_LINEAR_ROWS_H_
