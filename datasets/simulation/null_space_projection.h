// The W-weighted pseudo-inverse J⁺ = W⁻¹Jᵀ(JW⁻¹Jᵀ)⁻¹ and the null-space
// projection N = I − J⁺J (seed eq. 3), computed rank-revealingly.
//
// A task Jacobian may be rank deficient (the elbow of a three-link arm,
// every arm at a singularity, a constraint with redundant rows), where
// (JW⁻¹Jᵀ)⁻¹ does not exist. With W⁻¹ = G Gᵀ and J̃ = J G the weighted
// pseudo-inverse is J⁺ = G J̃⁺ and N = I − G V_r V_rᵀ G⁻¹, where J̃ = U Σ Vᵀ
// and V_r holds the right singular vectors of the r singular values above
// `tolerance`·σ_max. This equals the formula above whenever JW⁻¹Jᵀ is
// invertible, and otherwise is still the projection onto the null space
// along the W⁻¹-range of Jᵀ: J N = 0 (up to the discarded σ) and N² = N.
// With W = I, N is the orthogonal (symmetric) projection; with W ≠ I it is
// oblique and not symmetric (results that assume NᵀN = N, such as Euclid
// reconstruction, need W = I).
//
// Speed: when J̃ has full row rank and is well conditioned (the usual case),
// the Cholesky factor L of the k×k Gram matrix J̃J̃ᵀ = LLᵀ gives the same
// quantities more cheaply than the SVD: with Y = L⁻¹J̃, J̃⁺ = YᵀL⁻¹ and the
// row-space projector is YᵀY. Forming J̃J̃ᵀ squares the condition number, so
// Cholesky is used only when its estimated reciprocal condition number is at
// least kCholeskyMinRcond: cond(J̃) ≲ 10², so N (whose rounding error grows
// as ε·cond(J̃)²) stays within ~1e-12 of the SVD's; otherwise — rank
// deficient, near singular, more rows than columns — the SVD above decides
// the rank as before.
//
//   NullSpaceProjection p;
//   p.Compute(J);            // W = I
//   p.ComputeWeighted(J, W); // any symmetric positive definite W
//   Eigen::VectorXd u_null = p.projection() * a;
//   Eigen::VectorXd u_task = p.pseudo_inverse() * rdot;
//
// Invariant after Compute*: projection() is n×n, pseudo_inverse() is n×k,
// rank() ≤ min(k, n); a J with no rows gives N = I and rank 0.
#ifndef NULLSPACE_DATASETS_SIMULATION_NULL_SPACE_PROJECTION_H_
#define NULLSPACE_DATASETS_SIMULATION_NULL_SPACE_PROJECTION_H_

#include <Eigen/Core>

namespace nullspace {

class NullSpaceProjection {
 public:
  // Relative singular-value threshold below which J's directions count as
  // absent.
  static constexpr double kDefaultTolerance = 1e-10;
  // Smallest rcond(J̃J̃ᵀ) for which the Cholesky path is taken.
  static constexpr double kCholeskyMinRcond = 1e-4;

  // kAuto: Cholesky when J̃ is well conditioned, the SVD otherwise; kSvd:
  // always the SVD (the reference, and the benchmark's old path).
  enum class Factorization { kAuto, kSvd };
  void set_factorization(Factorization f) { factorization_ = f; }

  // W = I.
  void Compute(const Eigen::MatrixXd& jacobian,
               double tolerance = kDefaultTolerance);
  // W symmetric positive definite (CHECK-fails otherwise: programmer error).
  void ComputeWeighted(const Eigen::MatrixXd& jacobian,
                       const Eigen::MatrixXd& weight,
                       double tolerance = kDefaultTolerance);
  // W⁻¹ = G Gᵀ given by G and G⁻¹ (e.g. G = M for RAC's W = M⁻²).
  void ComputeWithFactor(const Eigen::MatrixXd& jacobian,
                         const Eigen::MatrixXd& factor,
                         const Eigen::MatrixXd& factor_inverse,
                         double tolerance = kDefaultTolerance);

  const Eigen::MatrixXd& projection() const { return projection_; }
  const Eigen::MatrixXd& pseudo_inverse() const { return pseudo_inverse_; }
  int rank() const { return rank_; }
  // Singular values of J G (all of them, descending; computed on first use
  // after the Cholesky path).
  const Eigen::VectorXd& singular_values() const;
  // Whether the last Compute* took the Cholesky path.
  bool used_cholesky() const { return used_cholesky_; }

  // The damped (singularity-robust) inverse G V_r diag(σ/(σ² + λ²)) U_rᵀ,
  // i.e. W⁻¹Jᵀ(JW⁻¹Jᵀ + λ²I)⁻¹ restricted to the kept directions. λ = 0
  // gives pseudo_inverse(). Used for task commands near singularities,
  // where J⁺ṙ grows without bound; N stays exact.
  Eigen::MatrixXd DampedPseudoInverse(double damping) const;

 private:
  void Finish(const Eigen::MatrixXd& scaled, const Eigen::MatrixXd* factor,
              const Eigen::MatrixXd* factor_inverse, double tolerance);
  // The Cholesky path; false (nothing changed) when J̃J̃ᵀ is not safely
  // positive definite.
  bool FinishByCholesky(const Eigen::MatrixXd& scaled,
                        const Eigen::MatrixXd* factor,
                        const Eigen::MatrixXd* factor_inverse,
                        double tolerance);

  Factorization factorization_ = Factorization::kAuto;
  bool used_cholesky_ = false;
  Eigen::MatrixXd projection_;
  Eigen::MatrixXd pseudo_inverse_;
  int rank_ = 0;
  mutable Eigen::VectorXd singular_values_;
  mutable bool singular_values_ready_ = true;
  Eigen::MatrixXd factored_v_;  // G V_r (SVD path)
  Eigen::MatrixXd u_;           // U_r (SVD path)
  // Cholesky path: J̃, its Gram matrix J̃J̃ᵀ and G J̃ᵀ.
  Eigen::MatrixXd scaled_;
  Eigen::MatrixXd gram_;
  Eigen::MatrixXd factored_scaled_transpose_;
};

}  // namespace nullspace

#endif  // NULLSPACE_DATASETS_SIMULATION_NULL_SPACE_PROJECTION_H_
