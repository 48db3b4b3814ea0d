// Data for the policy tests: random orthogonal null-space projections,
// observations of a known policy under them, and the CCL 2-D toy problem
// (500 points, x ~ U[−1,1]², one random constraint A ~ U[0,1]^{1×2} per
// point, u = N a + 0.01·noise) with its linear, limit-cycle and sinusoidal
// policies.
#ifndef NULLSPACE_TESTS_POLICY_POLICY_TEST_DATA_H_
#define NULLSPACE_TESTS_POLICY_POLICY_TEST_DATA_H_

#include <Eigen/Core>
#include <Eigen/QR>
#include <cmath>
#include <random>
#include <string>

#include "base/matrix.h"
#include "datasets/dataset.h"

namespace nullspace::testing {

// N = I − A⁺A for a random k×D constraint A (orthogonal projection).
inline MatrixXd RandomProjection(int dim, int rank, std::mt19937& rng) {
  std::normal_distribution<double> normal;
  MatrixXd a(rank, dim);
  for (int i = 0; i < rank; ++i)
    for (int j = 0; j < dim; ++j) a(i, j) = normal(rng);
  const MatrixXd pinv = a.completeOrthogonalDecomposition().pseudoInverse();
  return MatrixXd::Identity(dim, dim) - pinv * a;
}

enum class ToyPolicy { kLinear, kLimitCycle, kSinusoid };

inline const char* ToyName(ToyPolicy p) {
  switch (p) {
    case ToyPolicy::kLinear:
      return "linear";
    case ToyPolicy::kLimitCycle:
      return "limit_cycle";
    case ToyPolicy::kSinusoid:
      return "sinusoid";
  }
  return "?";
}

// The CCL toy policies (CCL's demo_toy_example_2D for linear and limit cycle).
inline Eigen::Vector2d ToyPolicyAt(ToyPolicy p, double x1, double x2) {
  switch (p) {
    case ToyPolicy::kLinear:  // a = [x; 1]ᵀ W, W = [1 2; 3 4; −1 0]
      return {x1 + 3 * x2 - 1, 2 * x1 + 4 * x2};
    case ToyPolicy::kLimitCycle: {  // ρ = 0.75 − ‖x‖², rotation rate 1
      const double rho = 0.75 - x1 * x1 - x2 * x2;
      return {-(rho * x1 - x2), -(rho * x2 + x1)};
    }
    case ToyPolicy::kSinusoid:
      return {std::sin(M_PI * x2), std::cos(M_PI * x1)};
  }
  return {0, 0};
}

// n samples of the toy: x ~ U[−1,1]², A ~ U[0,1]^{1×2}, N = I − A⁺A,
// u = N a + noise·ε with ε standard normal. Sets x, u, projection and a.
inline Dataset MakeToy(ToyPolicy policy, int n, double noise, unsigned seed) {
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> state(-1.0, 1.0), unit(0.0, 1.0);
  std::normal_distribution<double> normal;
  Dataset data;
  data.path = std::string("toy_") + ToyName(policy) + ".csv";
  data.dim = 2;
  data.x.resize(n, 2);
  data.u.resize(n, 2);
  data.a.resize(n, 2);
  data.projection.resize(n, 4);
  for (int i = 0; i < n; ++i) {
    const double x1 = state(rng), x2 = state(rng);
    Eigen::RowVector2d a_row(unit(rng), unit(rng));
    const Eigen::Matrix2d proj =
        Eigen::Matrix2d::Identity() -
        a_row.transpose() * a_row / a_row.squaredNorm();
    const Eigen::Vector2d a = ToyPolicyAt(policy, x1, x2);
    const Eigen::Vector2d u =
        proj * a + noise * Eigen::Vector2d(normal(rng), normal(rng));
    data.x.row(i) << x1, x2;
    data.u.row(i) = u.transpose();
    data.a.row(i) = a.transpose();
    data.projection.row(i) << proj(0, 0), proj(0, 1), proj(1, 0), proj(1, 1);
  }
  return data;
}

}  // namespace nullspace::testing

#endif  // NULLSPACE_TESTS_POLICY_POLICY_TEST_DATA_H_
