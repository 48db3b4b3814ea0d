#include "solvers/selection/rkhs_penalty.h"

#include <Eigen/Eigenvalues>
#include <algorithm>
#include <cmath>
#include <cstdio>

#include "problems/rows/whitened_rows.h"
#include <nullspace/models/gaussian_rbf.h>

namespace nullspace::internal {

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

bool UseRkhsPenalty(const ModelSpec& model, int64_t equations, int centres) {
  if (model.regularization && *model.regularization == 0.0) return false;
  if (model.penalty != PenaltyKind::kAuto) {
    return model.penalty == PenaltyKind::kRkhs;
  }
  return centres <= kRkhsMaxCentres &&
         static_cast<double>(equations) * centres <= kRkhsMaxJacobian;
}

const char* PenaltyName(bool rkhs) { return rkhs ? "rkhs" : "ridge"; }

std::string RkhsWhitening::Describe() const {
  char line[256];
  std::snprintf(line, sizeof(line),
                "whitening: the kernel matrix of the %lld centres has %d "
                "directions above its eigenvalue floor (condition %.3g): "
                "%d free weights, one per direction, instead of %lld\n",
                static_cast<long long>(transform.rows()), kept, condition, kept,
                static_cast<long long>(transform.rows()));
  return line;
}

std::string DescribePenalty(bool rkhs) {
  return rkhs ? "penalty: RKHS norm of the potential, λ‖φ‖²_H\n"
              : "penalty: ridge on the weights, λ‖w‖²\n";
}

std::unique_ptr<LinearRows> InPenaltyCoordinates(
    std::unique_ptr<LinearRows> rows, const GaussianRbf& basis, bool rkhs) {
  if (!rkhs) return rows;
  return std::make_unique<WhitenedRows>(std::move(rows),
                                        WhitenRbfBasis(basis).transform);
}

}  // namespace nullspace::internal
