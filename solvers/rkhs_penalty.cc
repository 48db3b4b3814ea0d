#include "solvers/rkhs_penalty.h"

#include <Eigen/Eigenvalues>
#include <algorithm>
#include <cmath>

#include "models/gaussian_rbf.h"

namespace nullspace {

MatrixXd RbfKernelMatrix(const GaussianRbf& basis) {
  const int k = basis.size();
  const RowMatrix& c = basis.centres();
  const double scale = -0.5 / (basis.width() * basis.width());
  MatrixXd kernel(k, k);
  for (int j = 0; j < k; ++j) {
    kernel(j, j) = 1.0;
    for (int i = j + 1; i < k; ++i) {
      const double value =
          std::exp(scale * (c.row(i) - c.row(j)).squaredNorm());
      kernel(i, j) = value;
      kernel(j, i) = value;
    }
  }
  return kernel;
}

RkhsWhitening WhitenRbfBasis(const GaussianRbf& basis, double tolerance) {
  const Eigen::SelfAdjointEigenSolver<MatrixXd> eigen(RbfKernelMatrix(basis));
  const VectorXd& s = eigen.eigenvalues();  // ascending
  const int k = static_cast<int>(s.size());
  const double largest = s(k - 1);
  int first = k - 1;
  while (first > 0 && s(first - 1) > tolerance * largest) --first;
  RkhsWhitening white;
  white.kept = k - first;
  white.condition = largest / s(first);
  white.transform = eigen.eigenvectors().rightCols(white.kept) *
                    s.tail(white.kept).cwiseSqrt().cwiseInverse().asDiagonal();
  return white;
}

}  // namespace nullspace
