#include "problems/rows/constraint_residual.h"

#include <glog/logging.h>

#include <Eigen/Cholesky>
#include <cmath>

namespace nullspace {

namespace {

// The common case k = 1, C = I without allocation: M is one row m,
// P = m mᵀ/‖m‖², y = mᵀu/‖m‖², MᵀG = m/‖m‖². Same formulas as below.
constexpr int kFastMaxDim = 16;

bool SingleRowResidual(const ConstraintSamples& s, int64_t n, const double* w,
                       double* residual, double* jacobian) {
  const int dim = static_cast<int>(s.motions->cols());
  const int features = static_cast<int>(s.features->cols());
  const double* b = s.features->row(n).data();
  const double* u = s.motions->row(n).data();
  double m[kFastMaxDim] = {0.0};
  for (int j = 0; j < features; ++j) {
    const double* wj = w + static_cast<int64_t>(j) * dim;
    for (int d = 0; d < dim; ++d) m[d] += b[j] * wj[d];
  }
  double mm = 0.0, mu = 0.0;
  for (int d = 0; d < dim; ++d) mm += m[d] * m[d], mu += m[d] * u[d];
  if (!(mm > 0.0) || !std::isfinite(mm)) return false;
  const double y = mu / mm;
  double z[kFastMaxDim], h[kFastMaxDim];
  for (int d = 0; d < dim; ++d) {
    residual[d] = m[d] * y;
    z[d] = u[d] - residual[d];
    h[d] = m[d] / mm;
  }
  if (jacobian == nullptr) return std::isfinite(y);
  const int64_t cols = static_cast<int64_t>(features) * dim;
  for (int r = 0; r < dim; ++r) {
    double* row = jacobian + r * cols;
    for (int l = 0; l < dim; ++l) {
      // y Q[r,l] + z_l h_r with Q = I − m mᵀ/‖m‖².
      const double q = (r == l ? 1.0 : 0.0) - m[r] * m[l] / mm;
      const double g = y * q + z[l] * h[r];
      for (int j = 0; j < features; ++j) row[j * dim + l] = b[j] * g;
    }
  }
  return std::isfinite(y);
}

}  // namespace

bool ConstraintResidual(const ConstraintSamples& s, int64_t n,
                        const double* w_data, double* residual,
                        double* jacobian) {
  if (s.rows == 1 && s.task_jacobian == nullptr &&
      s.motions->cols() <= kFastMaxDim) {
    return SingleRowResidual(s, n, w_data, residual, jacobian);
  }
  const int k = s.rows;
  const int m = s.task_rows;
  const int dim = static_cast<int>(s.motions->cols());
  const int features = static_cast<int>(s.features->cols());
  const Eigen::Map<const RowMatrix> w(w_data, features, int64_t{k} * m);
  const Eigen::Map<const Eigen::VectorXd> u(s.motions->row(n).data(), dim);
  const double* b = s.features->row(n).data();
  const Eigen::RowVectorXd flat = s.features->row(n) * w;
  const Eigen::Map<const RowMatrix> lambda(flat.data(), k, m);
  RowMatrix c;
  if (s.task_jacobian != nullptr) {
    c = Eigen::Map<const RowMatrix>(s.task_jacobian->row(n).data(), m, dim);
  } else {
    c = RowMatrix::Identity(dim, dim);
  }
  const RowMatrix mm = lambda * c;  // k×D
  const Eigen::MatrixXd gram = mm * mm.transpose();
  Eigen::LLT<Eigen::MatrixXd> llt(gram);
  if (llt.info() != Eigen::Success) return false;
  const double scale = gram.diagonal().maxCoeff();
  if (!(Eigen::MatrixXd(llt.matrixL()).diagonal().minCoeff() >
        1e-10 * std::sqrt(scale))) {
    return false;
  }
  const Eigen::VectorXd y = llt.solve(mm * u);    // G M u
  const Eigen::VectorXd pu = mm.transpose() * y;  // P u
  Eigen::Map<Eigen::VectorXd>(residual, dim) = pu;
  if (jacobian == nullptr) return std::isfinite(pu.squaredNorm());
  const Eigen::VectorXd z = u - pu;  // (I − P) u
  const Eigen::MatrixXd h =
      mm.transpose() * llt.solve(Eigen::MatrixXd::Identity(k, k));  // MᵀG
  const Eigen::MatrixXd q =
      Eigen::MatrixXd::Identity(dim, dim) - h * mm;  // I − P
  const Eigen::MatrixXd qc = q * c.transpose();      // D×m
  const Eigen::VectorXd cz = c * z;                  // m
  const int64_t cols = int64_t{features} * k * m;
  Eigen::Map<RowMatrix> jac(jacobian, dim, cols);
  for (int j = 0; j < features; ++j) {
    for (int i = 0; i < k; ++i) {
      for (int l = 0; l < m; ++l) {
        const int64_t col = (int64_t{j} * k + i) * m + l;
        jac.col(col) = b[j] * (y[i] * qc.col(l) + cz[l] * h.col(i));
      }
    }
  }
  return std::isfinite(pu.squaredNorm());
}

ConstraintCost::ConstraintCost(const ConstraintSamples& samples, int64_t begin,
                               int64_t end)
    : samples_(samples), begin_(begin), end_(end) {
  CHECK(0 <= begin && begin < end && end <= samples.motions->rows());
  const int dim = static_cast<int>(samples.motions->cols());
  set_num_residuals(static_cast<int>((end - begin) * dim));
  mutable_parameter_block_sizes()->push_back(static_cast<int>(
      samples.features->cols() * samples.rows * samples.task_rows));
}

bool ConstraintCost::Evaluate(double const* const* parameters,
                              double* residuals, double** jacobians) const {
  const int dim = static_cast<int>(samples_.motions->cols());
  const int64_t cols = static_cast<int64_t>(parameter_block_sizes()[0]);
  double* jacobian = jacobians != nullptr ? jacobians[0] : nullptr;
  for (int64_t n = begin_; n < end_; ++n) {
    const int64_t i = n - begin_;
    if (!ConstraintResidual(
            samples_, n, parameters[0], residuals + i * dim,
            jacobian != nullptr ? jacobian + i * dim * cols : nullptr)) {
      return false;
    }
  }
  return true;
}

ConstraintPriorCost::ConstraintPriorCost(Eigen::VectorXd prior, double scale)
    : prior_(std::move(prior)), scale_(scale) {
  set_num_residuals(static_cast<int>(prior_.size()));
  mutable_parameter_block_sizes()->push_back(static_cast<int>(prior_.size()));
}

bool ConstraintPriorCost::Evaluate(double const* const* parameters,
                                   double* residuals,
                                   double** jacobians) const {
  const int64_t p = prior_.size();
  Eigen::Map<Eigen::VectorXd>(residuals, p) =
      scale_ * (Eigen::Map<const Eigen::VectorXd>(parameters[0], p) - prior_);
  if (jacobians != nullptr && jacobians[0] != nullptr) {
    Eigen::Map<RowMatrix>(jacobians[0], p, p) =
        scale_ * RowMatrix::Identity(p, p);
  }
  return true;
}

}  // namespace nullspace
