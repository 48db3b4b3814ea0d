#include "datasets/metrics.h"

#include <glog/logging.h>

#include <algorithm>
#include <cmath>
#include <stdexcept>

#include <nullspace/base/error.h>

namespace nullspace {
namespace {

// Every metric is computed on values divided by `scale` (the largest
// magnitude involved, when it is extreme), so that squares neither overflow
// (|a| ~ 1e200) nor underflow (|a| ~ 1e-200); the ratios are unchanged.
// Ordinary magnitudes are left as they are (no rounding added).
double ScaleOf(double largest) {
  const bool extreme = largest > 1e100 || (largest > 0.0 && largest < 1e-100);
  return extreme && std::isfinite(largest) ? largest : 1.0;
}

// Σ_d var_d(m) with population variances.
double TotalVariance(const ConstRowMatrixRef& m) {
  const Eigen::RowVectorXd mean = m.colwise().mean();
  return (m.rowwise() - mean).squaredNorm() / static_cast<double>(m.rows());
}

double Normalised(double sum_squared_error, int64_t n, double variance,
                  const char* metric, const char* what = "the true policy") {
  if (!(variance > 0.0) || !std::isfinite(variance)) {
    throw InputError(std::string(metric) + " is undefined: " + what +
                     " has zero variance over the test set");
  }
  const double value = sum_squared_error / (static_cast<double>(n) * variance);
  if (!std::isfinite(value)) {
    throw InputError(std::string(metric) +
                     " is not finite: the error exceeds the range of double "
                     "precision");
  }
  return value;
}

void CheckSizes(bool same, int64_t rows, const char* metric) {
  if (!same || rows <= 0) {
    throw std::invalid_argument(std::string(metric) +
                                ": truth and estimate must have the same, "
                                "non-zero number of rows and columns");
  }
}

}  // namespace

double Nupe(const ConstRowMatrixRef& truth, const ConstRowMatrixRef& estimate) {
  CheckSizes(truth.rows() == estimate.rows() && truth.cols() == estimate.cols(),
             truth.rows(), "nUPE");
  const double scale = ScaleOf(truth.cwiseAbs().maxCoeff());
  const RowMatrix t = truth / scale;
  return Normalised((t - estimate / scale).squaredNorm(), truth.rows(),
                    TotalVariance(t), "nUPE");
}

double Ncpe(const ConstRowMatrixRef& truth, const ConstRowMatrixRef& estimate,
            const ConstRowMatrixRef& projection) {
  const int64_t n = truth.rows();
  const int dim = static_cast<int>(truth.cols());
  CheckSizes(n == estimate.rows() && n == projection.rows() &&
                 truth.cols() == estimate.cols() &&
                 projection.cols() == int64_t{dim} * dim,
             n, "nCPE");
  const double scale = ScaleOf(truth.cwiseAbs().maxCoeff());
  RowMatrix constrained_truth(n, dim);
  double sum = 0.0;
  for (int64_t i = 0; i < n; ++i) {
    const Eigen::Map<const RowMatrix> projection_i(projection.row(i).data(),
                                                   dim, dim);
    const Eigen::VectorXd t = truth.row(i).transpose() / scale;
    constrained_truth.row(i) = (projection_i * t).transpose();
    sum += (projection_i * (t - estimate.row(i).transpose() / scale))
               .squaredNorm();
  }
  return Normalised(sum, n, TotalVariance(constrained_truth), "nCPE");
}

double Noce(const ConstRowMatrixRef& observed,
            const ConstRowMatrixRef& estimate,
            const ConstRowMatrixRef& projection) {
  CHECK_EQ(observed.rows(), estimate.rows());
  CHECK_EQ(observed.rows(), projection.rows());
  CHECK_EQ(observed.cols(), estimate.cols());
  CHECK_GT(observed.rows(), 0);
  const int64_t n = observed.rows();
  const int dim = static_cast<int>(observed.cols());
  CHECK_EQ(projection.cols(), int64_t{dim} * dim);
  double sum = 0.0;
  for (int64_t i = 0; i < n; ++i) {
    const Eigen::Map<const RowMatrix> projection_i(projection.row(i).data(),
                                                   dim, dim);
    sum += (observed.row(i).transpose() -
            projection_i * estimate.row(i).transpose())
               .squaredNorm();
  }
  return Normalised(sum, n, TotalVariance(observed), "nOCE",
                    "the observed action u");
}

namespace {

// N̂_n applied to row n of m.
RowMatrix ApplyProjections(const ConstRowMatrixRef& projection,
                           const ConstRowMatrixRef& m) {
  const int dim = static_cast<int>(m.cols());
  CHECK_EQ(projection.rows(), m.rows());
  CHECK_EQ(projection.cols(), int64_t{dim} * dim);
  RowMatrix out(m.rows(), dim);
  for (int64_t i = 0; i < m.rows(); ++i) {
    out.row(i) =
        (Eigen::Map<const RowMatrix>(projection.row(i).data(), dim, dim) *
         m.row(i).transpose())
            .transpose();
  }
  return out;
}

}  // namespace

double Npoe(const ConstRowMatrixRef& u,
            const ConstRowMatrixRef& estimated_projection) {
  CHECK_GT(u.rows(), 0);
  return Normalised(
      (u - ApplyProjections(estimated_projection, u)).squaredNorm(), u.rows(),
      TotalVariance(u), "nPOE", "the observed action u");
}

double Nppe(const ConstRowMatrixRef& a, const ConstRowMatrixRef& projection,
            const ConstRowMatrixRef& estimated_projection) {
  CHECK_GT(a.rows(), 0);
  const RowMatrix truth = ApplyProjections(projection, a);
  return Normalised(
      (truth - ApplyProjections(estimated_projection, a)).squaredNorm(),
      a.rows(), TotalVariance(truth), "nPPE",
      "the constrained true policy N a");
}

double Nnpe(const ConstRowMatrixRef& u,
            const ConstRowMatrixRef& estimated_component) {
  CHECK_EQ(u.rows(), estimated_component.rows());
  CHECK_EQ(u.cols(), estimated_component.cols());
  CHECK_GT(u.rows(), 0);
  double sum = 0.0;
  for (int64_t i = 0; i < u.rows(); ++i) {
    const Eigen::VectorXd v = estimated_component.row(i).transpose();
    const double vv = v.squaredNorm();
    const Eigen::VectorXd projected =
        vv > 0.0 ? Eigen::VectorXd(v * (v.dot(u.row(i).transpose()) / vv))
                 : Eigen::VectorXd::Zero(v.size());
    sum += (projected - v).squaredNorm();
  }
  return Normalised(sum, u.rows(), TotalVariance(u), "nNPE",
                    "the observed action u");
}

double PotentialError(const VectorXd& truth, const VectorXd& estimate) {
  CheckSizes(truth.size() == estimate.size(), truth.size(), "potential error");
  const double scale = ScaleOf(
      std::max(truth.cwiseAbs().maxCoeff(), estimate.cwiseAbs().maxCoeff()));
  const VectorXd difference = truth / scale - estimate / scale;
  const double offset = difference.mean();
  const double value =
      scale * std::sqrt((difference.array() - offset).square().mean());
  if (!std::isfinite(value)) {
    throw InputError(
        "the potential error is not finite: it exceeds the range of double "
        "precision");
  }
  return value;
}

}  // namespace nullspace
