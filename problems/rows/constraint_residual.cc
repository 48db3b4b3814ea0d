#include "problems/rows/constraint_residual.h"

#include <glog/logging.h>

#include <Eigen/Cholesky>
#include <algorithm>
#include <cmath>
#include <vector>

namespace nullspace::internal {

namespace {

// One row (k = 1): the scalar residual r = mᵀu/‖m‖ = ±‖P_m u‖ for the row
// m = λᵀC of M, with ∂r/∂m = (u − r m/‖m‖)/‖m‖ and ∂r/∂λ = C ∂r/∂m,
// ∂r/∂W_j,l = b_j (∂r/∂λ)_l. No allocation up to kFastMaxDim dimensions.
constexpr int kFastMaxDim = 16;

bool SingleRowResidual(const ConstraintSamples& s, int64_t n, const double* w,
                       double* residual, double* jacobian) {
  const int dim = static_cast<int>(s.motions->cols());
  const int m_rows = s.task_rows;
  const int features = static_cast<int>(s.features->cols());
  const double* b = s.features->row(n).data();
  const double* u = s.motions->row(n).data();
  const double* c =
      s.task_jacobian != nullptr ? s.task_jacobian->row(n).data() : nullptr;
  // λ, m, ∂r/∂m, ∂r/∂λ: on the stack up to kFastMaxDim, else on the heap.
  const int size = std::max(dim, m_rows);
  double stack[4 * kFastMaxDim];
  std::vector<double> heap;
  double* buffer = stack;
  if (size > kFastMaxDim) {
    heap.resize(4 * static_cast<size_t>(size));
    buffer = heap.data();
  }
  double* lambda = buffer;
  double* m = buffer + size;
  double* dm = buffer + 2 * size;
  double* dl = buffer + 3 * size;
  std::fill(buffer, buffer + 2 * size, 0.0);
  for (int j = 0; j < features; ++j) {
    const double* wj = w + static_cast<int64_t>(j) * m_rows;
    for (int l = 0; l < m_rows; ++l) lambda[l] += b[j] * wj[l];
  }
  if (c == nullptr) {
    for (int d = 0; d < dim; ++d) m[d] = lambda[d];
  } else {
    for (int l = 0; l < m_rows; ++l) {
      for (int d = 0; d < dim; ++d) m[d] += lambda[l] * c[l * dim + d];
    }
  }
  double mm = 0.0, mu = 0.0;
  for (int d = 0; d < dim; ++d) mm += m[d] * m[d], mu += m[d] * u[d];
  if (!(mm > 0.0) || !std::isfinite(mm)) return false;
  const double norm = std::sqrt(mm);
  const double r = mu / norm;
  residual[0] = r;
  if (jacobian == nullptr) return std::isfinite(r);
  for (int d = 0; d < dim; ++d) dm[d] = (u[d] - r * m[d] / norm) / norm;
  if (c == nullptr) {
    for (int d = 0; d < dim; ++d) dl[d] = dm[d];
  } else {
    for (int l = 0; l < m_rows; ++l) {
      dl[l] = 0.0;
      for (int d = 0; d < dim; ++d) dl[l] += c[l * dim + d] * dm[d];
    }
  }
  for (int j = 0; j < features; ++j) {
    for (int l = 0; l < m_rows; ++l) jacobian[j * m_rows + l] = b[j] * dl[l];
  }
  return std::isfinite(r);
}

}  // namespace

int ConstraintResidualSize(const ConstraintSamples& samples) {
  return samples.rows == 1 ? 1 : static_cast<int>(samples.motions->cols());
}

bool ConstraintResidual(const ConstraintSamples& s, int64_t n,
                        const double* w_data, double* residual,
                        double* jacobian) {
  if (s.rows == 1) {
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
  set_num_residuals(
      static_cast<int>((end - begin) * ConstraintResidualSize(samples)));
  mutable_parameter_block_sizes()->push_back(static_cast<int>(
      samples.features->cols() * samples.rows * samples.task_rows));
}

bool ConstraintCost::Evaluate(double const* const* parameters,
                              double* residuals, double** jacobians) const {
  const int dim = ConstraintResidualSize(samples_);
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

}  // namespace nullspace::internal
