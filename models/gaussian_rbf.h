// Gaussian radial basis functions ψ_k(x) = exp(−‖x − c_k‖² / (2σ²)),
// k = 1…K, with centres c_k (K×D) and one width σ > 0.
//
// The potential and policy models are linear in their weights over these
// features. Evaluation never allocates, so it can run in a control loop.
#ifndef NULLSPACE_MODELS_GAUSSIAN_RBF_H_
#define NULLSPACE_MODELS_GAUSSIAN_RBF_H_

#include <nullspace/base/matrix.h>

namespace nullspace {

// ‖a − b‖² over `dim` entries (no allocation; used by every model's
// evaluation loop).
inline double SquaredDistance(const double* a, const double* b, int dim) {
  double squared = 0.0;
  for (int d = 0; d < dim; ++d) {
    const double diff = a[d] - b[d];
    squared += diff * diff;
  }
  return squared;
}

class GaussianRbf {
 public:
  GaussianRbf() = default;
  // Requires finite centres, centres.rows() >= 1 and width > 0
  // (std::invalid_argument otherwise).
  GaussianRbf(RowMatrix centres, double width);

  int dim() const { return static_cast<int>(centres_.cols()); }
  int size() const { return static_cast<int>(centres_.rows()); }
  const RowMatrix& centres() const { return centres_; }
  double width() const { return width_; }

  // values[k] = ψ_k(x).
  void Values(const double* x, double* values) const;

  // values[k] = ψ_k(x) and gradients[k·D + d] = ∂ψ_k/∂x_d
  // = −ψ_k(x) (x_d − c_kd) / σ².
  void ValuesAndGradients(const double* x, double* values,
                          double* gradients) const;

 private:
  RowMatrix centres_;
  double width_ = 1.0;
  double inverse_variance_ = 1.0;  // 1/σ²
};

}  // namespace nullspace

#endif  // NULLSPACE_MODELS_GAUSSIAN_RBF_H_
