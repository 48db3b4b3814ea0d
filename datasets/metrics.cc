#include "datasets/metrics.h"

#include <glog/logging.h>

#include <cmath>

#include "base/error.h"

namespace nullspace {
namespace {

// Σ_d var_d(m) with population variances.
double TotalVariance(const RowMatrix& m) {
  const Eigen::RowVectorXd mean = m.colwise().mean();
  return (m.rowwise() - mean).squaredNorm() / static_cast<double>(m.rows());
}

double Normalised(double sum_squared_error, int64_t n, double variance,
                  const char* metric, const char* what = "the true policy") {
  if (!(variance > 0.0) || !std::isfinite(variance)) {
    throw InputError(std::string(metric) + " is undefined: " + what +
                     " has zero variance over the test set");
  }
  return sum_squared_error / (static_cast<double>(n) * variance);
}

}  // namespace

double Nupe(const RowMatrix& truth, const RowMatrix& estimate) {
  CHECK_EQ(truth.rows(), estimate.rows());
  CHECK_EQ(truth.cols(), estimate.cols());
  CHECK_GT(truth.rows(), 0);
  return Normalised((truth - estimate).squaredNorm(), truth.rows(),
                    TotalVariance(truth), "nUPE");
}

double Ncpe(const RowMatrix& truth, const RowMatrix& estimate,
            const RowMatrix& projection) {
  CHECK_EQ(truth.rows(), estimate.rows());
  CHECK_EQ(truth.rows(), projection.rows());
  CHECK_GT(truth.rows(), 0);
  const int64_t n = truth.rows();
  const int dim = static_cast<int>(truth.cols());
  CHECK_EQ(projection.cols(), int64_t{dim} * dim);
  RowMatrix constrained_truth(n, dim);
  double sum = 0.0;
  for (int64_t i = 0; i < n; ++i) {
    const Eigen::Map<const RowMatrix> projection_i(projection.row(i).data(),
                                                   dim, dim);
    constrained_truth.row(i) =
        (projection_i * truth.row(i).transpose()).transpose();
    sum += (projection_i * (truth.row(i) - estimate.row(i)).transpose())
               .squaredNorm();
  }
  return Normalised(sum, n, TotalVariance(constrained_truth), "nCPE");
}

double Noce(const RowMatrix& observed, const RowMatrix& estimate,
            const RowMatrix& projection) {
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

double PotentialError(const VectorXd& truth, const VectorXd& estimate) {
  CHECK_EQ(truth.size(), estimate.size());
  CHECK_GT(truth.size(), 0);
  const VectorXd difference = truth - estimate;
  const double offset = difference.mean();
  return std::sqrt((difference.array() - offset).square().mean());
}

}  // namespace nullspace
