// The smoothness penalty of a Gaussian RBF potential φ(x) = Σ_k w_k ψ_k(x):
// its squared norm in the reproducing-kernel Hilbert space of the Gaussian
// kernel,
//
//     ‖φ‖²_H = wᵀ Ψ w,     Ψ_jk = ψ_j(c_k) = exp(−‖c_j − c_k‖² / (2σ²)).
//
// Why not the plain ridge ‖w‖²: for the wide widths that smooth potentials
// need, neighbouring Gaussians are nearly collinear and a good fit has large
// weights of alternating sign; ‖w‖² punishes exactly those and pulls φ
// towards 0 away from the data, while ‖φ‖²_H measures φ itself (it is the
// Gaussian-process prior of kernel ridge regression).
//
// The fit is solved in whitened coordinates v = S^½ Vᵀ w (Ψ = V S Vᵀ), in
// which the penalty is the plain ‖v‖²: each sample's rows B_n become B_n T
// with T = V S^−½ (problems/rows/whitened_rows.h) and w = T v. Eigen-directions
// with s < tolerance · s_max are dropped: they are at the rounding level of
// Ψ (on the seed experiment 10⁻¹³ measurably loses accuracy and 10⁻¹⁶ lets
// rounding noise in).
//
//   const RkhsWhitening white = WhitenRbfBasis(basis);
//   WhitenedRows rows(std::make_unique<KnownProjectionRows>(...),
//   white.transform);
//   ... fit v with ridge λ ...;  w = white.transform * v;
#ifndef NULLSPACE_SOLVERS_SELECTION_RKHS_PENALTY_H_
#define NULLSPACE_SOLVERS_SELECTION_RKHS_PENALTY_H_

#include <cstdint>
#include <memory>
#include <string>

#include "problems/rows/linear_rows.h"
#include <nullspace/base/matrix.h>
#include <nullspace/models/gaussian_rbf.h>
#include <nullspace/problems/problem_file.h>

namespace nullspace::internal {

// Relative eigenvalue floor of the whitening (see above).
inline constexpr double kRkhsTolerance = 1e-15;

struct RkhsWhitening {
  MatrixXd transform;    // T: K × kept, TᵀΨT = I
  int kept = 0;          // eigen-directions kept
  double condition = 0;  // s_max / smallest kept s

  // One report line: why the fit has `kept` parameters for K centres.
  std::string Describe() const;
};

// The kernel matrix Ψ of the basis' centres (K×K, symmetric, unit diagonal).
MatrixXd RbfKernelMatrix(const GaussianRbf& basis);

// Whitening of Ψ as above. At least one direction is always kept.
RkhsWhitening WhitenRbfBasis(const GaussianRbf& basis,
                             double tolerance = kRkhsTolerance);

// Limits of the automatic choice: whitening costs K² per row and K³ per
// width.
inline constexpr int kRkhsMaxCentres = 1000;
inline constexpr double kRkhsMaxJacobian = 1e7;

// Whether a fit of `equations` scalar rows and `centres` weights uses the
// RKHS penalty: never with λ fixed at 0 (exact recovery: nothing may be
// truncated) or `penalty: ridge`, always with `penalty: rkhs`, and for
// `auto` up to kRkhsMaxCentres centres and kRkhsMaxJacobian Jacobian
// entries (above, the plain ridge ‖w‖² on the large-data paths).
bool UseRkhsPenalty(const ModelSpec& model, int64_t equations, int centres);

// "rkhs" or "ridge", the model file's "penalty".
const char* PenaltyName(bool rkhs);
// The solve report's line naming the penalty.
std::string DescribePenalty(bool rkhs);

// `rows` over the weights of `basis` in the coordinates the fit solves for:
// whitened (WhitenedRows, v with w = T v) under the RKHS penalty, else as
// they are.
std::unique_ptr<LinearRows> InPenaltyCoordinates(
    std::unique_ptr<LinearRows> rows, const GaussianRbf& basis, bool rkhs);

}  // namespace nullspace::internal

#endif  // NULLSPACE_SOLVERS_SELECTION_RKHS_PENALTY_H_
