#include "solvers/methods/policy_features.h"

#include <cstdint>
#include <cstring>

#include "base/simd_dispatch.h"

namespace nullspace::internal {
namespace {

// exp(x) for x <= 0 in a form the compiler vectorises: x = k·ln 2 + r,
// |r| <= ln 2 / 2, e^r by its Taylor series to r¹³ (truncation below
// 1e-17), times 2^k built in the exponent bits. Within 2 ulps of
// std::exp; 0 below −708 (where std::exp is subnormal: a Gaussian feature
// below 1e-307 of the largest one).
inline double NonPositiveExp(double x) {
  constexpr double kLog2e = 1.4426950408889634;
  constexpr double kLn2High = 6.93147180369123816490e-01;  // fdlibm's split
  constexpr double kLn2Low = 1.90821492927058770002e-10;
  constexpr double kShifter = 0x1.8p52;  // rounds to an integer in the bits
  const double clamped = x < -708.0 ? -708.0 : x;
  const double t = clamped * kLog2e + kShifter;
  const double k = t - kShifter;
  const double r = (clamped - k * kLn2High) - k * kLn2Low;
  double p = 1.0 / 6227020800.0;  // 1/13!
  p = p * r + 1.0 / 479001600.0;
  p = p * r + 1.0 / 39916800.0;
  p = p * r + 1.0 / 3628800.0;
  p = p * r + 1.0 / 362880.0;
  p = p * r + 1.0 / 40320.0;
  p = p * r + 1.0 / 5040.0;
  p = p * r + 1.0 / 720.0;
  p = p * r + 1.0 / 120.0;
  p = p * r + 1.0 / 24.0;
  p = p * r + 1.0 / 6.0;
  p = p * r + 0.5;
  p = p * r + 1.0;
  p = p * r + 1.0;
  int64_t bits;
  std::memcpy(&bits, &t, sizeof bits);
  bits = (bits - int64_t{0x4338000000000000} + 1023) << 52;  // 2^k
  double scale;
  std::memcpy(&scale, &bits, sizeof scale);
  return x < -708.0 ? 0.0 : p * scale;
}

// out[i] = exp(scale·‖x − c_i‖²) for the k centres of `columns` (D × k,
// row d: coordinate d of every centre). The squared distances are summed
// over d in order, as SquaredDistance (models/gaussian_rbf.h) does; no
// contraction, so every CPU gives the same bits.
NULLSPACE_SIMD_CLONES_EXACT
void GaussianValues(const double* columns, int dim, int k, const double* x,
                    double scale, double* out) {
  for (int i = 0; i < k; ++i) {
    const double diff = columns[i] - x[0];
    out[i] = diff * diff;
  }
  for (int d = 1; d < dim; ++d) {
    const double* c = columns + static_cast<ptrdiff_t>(d) * k;
    const double xd = x[d];
    for (int i = 0; i < k; ++i) {
      const double diff = c[i] - xd;
      out[i] += diff * diff;
    }
  }
  for (int i = 0; i < k; ++i) out[i] = NonPositiveExp(scale * out[i]);
}

}  // namespace

PolicyFeatures::PolicyFeatures(const RowMatrix& centres, double width,
                               bool normalised)
    : centres_(centres.transpose()),
      scale_(-0.5 * (1.0 / (width * width))),
      normalised_(normalised) {}

void PolicyFeatures::operator()(const double* x, double* features) const {
  const int k = static_cast<int>(centres_.cols());
  GaussianValues(centres_.data(), static_cast<int>(centres_.rows()), k, x,
                 scale_, features);
  if (!normalised_) return;
  double sum = 0.0;
  for (int i = 0; i < k; ++i) sum += features[i];
  // As RbfPolicy::Features: far from every centre, uniform weights.
  if (!(sum > 1e-300)) {
    for (int i = 0; i < k; ++i) features[i] = 1.0 / k;
    return;
  }
  for (int i = 0; i < k; ++i) features[i] /= sum;
}

}  // namespace nullspace::internal
