#include "datasets/simulation/null_space_projection.h"

#include <glog/logging.h>

#include <Eigen/Cholesky>
#include <Eigen/SVD>
#include <algorithm>

#include "base/argument_check.h"

namespace nullspace {

using internal::RequireArgument;

void NullSpaceProjection::Compute(const Eigen::MatrixXd& jacobian,
                                  double tolerance) {
  Finish(jacobian, nullptr, nullptr, tolerance);
}

void NullSpaceProjection::ComputeWeighted(const Eigen::MatrixXd& jacobian,
                                          const Eigen::MatrixXd& weight,
                                          double tolerance) {
  const int n = static_cast<int>(jacobian.cols());
  RequireArgument(weight.rows() == n && weight.cols() == n,
                  "NullSpaceProjection: W must be n×n (n columns of J)");
  // W = L Lᵀ, so W⁻¹ = L⁻ᵀ L⁻¹: G = L⁻ᵀ, G⁻¹ = Lᵀ.
  const Eigen::LLT<Eigen::MatrixXd> llt(weight);
  RequireArgument(llt.info() == Eigen::Success,
                  "NullSpaceProjection: W is not positive definite");
  const Eigen::MatrixXd factor_inverse = llt.matrixU();  // Lᵀ
  const Eigen::MatrixXd factor =
      llt.matrixU().solve(Eigen::MatrixXd::Identity(n, n));  // L⁻ᵀ
  ComputeWithFactor(jacobian, factor, factor_inverse, tolerance);
}

void NullSpaceProjection::ComputeWithFactor(
    const Eigen::MatrixXd& jacobian, const Eigen::MatrixXd& factor,
    const Eigen::MatrixXd& factor_inverse, double tolerance) {
  const int n = static_cast<int>(jacobian.cols());
  RequireArgument(factor.rows() == n && factor.cols() == n &&
                      factor_inverse.rows() == n && factor_inverse.cols() == n,
                  "NullSpaceProjection: G and G⁻¹ must be n×n");
  Finish(jacobian * factor, &factor, &factor_inverse, tolerance);
}

void NullSpaceProjection::Finish(const Eigen::MatrixXd& scaled,
                                 const Eigen::MatrixXd* factor,
                                 const Eigen::MatrixXd* factor_inverse,
                                 double tolerance) {
  const int k = static_cast<int>(scaled.rows());
  const int n = static_cast<int>(scaled.cols());
  used_cholesky_ = false;
  singular_values_ready_ = true;
  if (factorization_ == Factorization::kAuto && k > 0 && k <= n &&
      FinishByCholesky(scaled, factor, factor_inverse, tolerance)) {
    return;
  }
  rank_ = 0;
  pseudo_inverse_.setZero(n, k);
  if (k == 0) {
    projection_.setIdentity(n, n);
    singular_values_.resize(0);
    factored_v_.resize(n, 0);
    u_.resize(0, 0);
    return;
  }
  const Eigen::JacobiSVD<Eigen::MatrixXd> svd(
      scaled, Eigen::ComputeThinU | Eigen::ComputeThinV);
  const Eigen::VectorXd& sigma = svd.singularValues();
  const double threshold = tolerance * (sigma.size() > 0 ? sigma[0] : 0.0);
  while (rank_ < sigma.size() && sigma[rank_] > threshold && sigma[rank_] > 0) {
    ++rank_;
  }
  const auto v = svd.matrixV().leftCols(rank_);
  const auto u = svd.matrixU().leftCols(rank_);
  // Row-space projector of J̃, symmetric by construction.
  Eigen::MatrixXd row_space = v * v.transpose();
  row_space = 0.5 * (row_space + row_space.transpose()).eval();
  Eigen::MatrixXd scaled_pinv =
      v * sigma.head(rank_).cwiseInverse().asDiagonal() * u.transpose();
  singular_values_ = sigma;
  u_ = u;
  if (factor == nullptr) {
    projection_ = Eigen::MatrixXd::Identity(n, n) - row_space;
    pseudo_inverse_ = scaled_pinv;
    factored_v_ = v;
  } else {
    projection_ = Eigen::MatrixXd::Identity(n, n) -
                  (*factor) * row_space * (*factor_inverse);
    pseudo_inverse_ = (*factor) * scaled_pinv;
    factored_v_ = (*factor) * v;
  }
}

bool NullSpaceProjection::FinishByCholesky(
    const Eigen::MatrixXd& scaled, const Eigen::MatrixXd* factor,
    const Eigen::MatrixXd* factor_inverse, double tolerance) {
  const int k = static_cast<int>(scaled.rows());
  const int n = static_cast<int>(scaled.cols());
  gram_.noalias() = scaled * scaled.transpose();
  const Eigen::LLT<Eigen::MatrixXd> llt(gram_);
  // rcond(J̃J̃ᵀ) ≈ (σ_min/σ_max)²: well above the rank tolerance's square, so
  // the SVD would keep every direction too.
  const double min_rcond =
      std::max(kCholeskyMinRcond, 1e4 * tolerance * tolerance);
  if (llt.info() != Eigen::Success || !(llt.rcond() >= min_rcond)) {
    return false;
  }
  // Y = L⁻¹J̃: J̃⁺ = J̃ᵀ(LLᵀ)⁻¹ = YᵀL⁻¹, row-space projector J̃⁺J̃ = YᵀY.
  const Eigen::MatrixXd y = llt.matrixL().solve(scaled);
  const Eigen::MatrixXd scaled_pinv =
      llt.matrixU().solve(y).transpose();  // (L⁻ᵀY)ᵀ
  projection_.setIdentity(n, n);
  if (factor == nullptr) {
    projection_.noalias() -= y.transpose() * y;
    pseudo_inverse_ = scaled_pinv;
    factored_scaled_transpose_ = scaled.transpose();
  } else {
    projection_.noalias() -=
        (*factor) * (y.transpose() * y) * (*factor_inverse);
    pseudo_inverse_.noalias() = (*factor) * scaled_pinv;
    factored_scaled_transpose_.noalias() = (*factor) * scaled.transpose();
  }
  rank_ = k;
  scaled_ = scaled;
  singular_values_ready_ = false;
  used_cholesky_ = true;
  return true;
}

const Eigen::VectorXd& NullSpaceProjection::singular_values() const {
  if (!singular_values_ready_) {
    singular_values_ =
        Eigen::JacobiSVD<Eigen::MatrixXd>(scaled_).singularValues();
    singular_values_ready_ = true;
  }
  return singular_values_;
}

}  // namespace nullspace

namespace nullspace {

Eigen::MatrixXd NullSpaceProjection::DampedPseudoInverse(double damping) const {
  if (damping == 0) return pseudo_inverse_;
  if (used_cholesky_) {
    // Full rank: G J̃ᵀ(J̃J̃ᵀ + λ²I)⁻¹, the SVD formula with every direction
    // kept.
    Eigen::MatrixXd damped_gram = gram_;
    damped_gram.diagonal().array() += damping * damping;
    return Eigen::LLT<Eigen::MatrixXd>(damped_gram)
        .solve(factored_scaled_transpose_.transpose())
        .transpose();
  }
  const Eigen::VectorXd sigma = singular_values_.head(rank_);
  const Eigen::VectorXd gain =
      sigma.cwiseQuotient(sigma.cwiseAbs2().array().matrix() +
                          Eigen::VectorXd::Constant(rank_, damping * damping));
  return factored_v_ * gain.asDiagonal() * u_.transpose();
}

}  // namespace nullspace
