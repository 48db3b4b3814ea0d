#include "problems/rows/linear_rows_cost.h"

#include <ceres/loss_function.h>
#include <ceres/problem.h>
#include <glog/logging.h>

#include <algorithm>
#include <vector>

namespace nullspace::internal {

LinearRowsCost::LinearRowsCost(const LinearRows* rows, int64_t begin,
                               int64_t end, double scale)
    : rows_(rows), begin_(begin), end_(end), scale_(scale) {
  CHECK(rows_ != nullptr);
  CHECK(0 <= begin && begin < end && end <= rows_->num_samples());
  int total = 0;
  for (int64_t n = begin; n < end; ++n) total += rows_->NumRows(n);
  CHECK_GT(total, 0);
  set_num_residuals(total);
  mutable_parameter_block_sizes()->push_back(rows_->num_parameters());
}

bool LinearRowsCost::Evaluate(double const* const* parameters,
                              double* residuals, double** jacobians) const {
  const int p = rows_->num_parameters();
  const double* w = parameters[0];
  double* jacobian = (jacobians != nullptr) ? jacobians[0] : nullptr;
  thread_local std::vector<double> scratch;
  int offset = 0;
  for (int64_t n = begin_; n < end_; ++n) {
    const int m = rows_->NumRows(n);
    if (m == 0) continue;
    double* b = nullptr;
    if (jacobian != nullptr) {
      b = jacobian + static_cast<ptrdiff_t>(offset) * p;
    } else {
      scratch.resize(static_cast<size_t>(m) * p);
      b = scratch.data();
    }
    double* r = residuals + offset;
    rows_->Rows(n, b, r);  // r holds y_n for now
    for (int i = 0; i < m; ++i) {
      const double* row = b + static_cast<ptrdiff_t>(i) * p;
      double dot = 0.0;
      for (int j = 0; j < p; ++j) dot += row[j] * w[j];
      r[i] = scale_ * (dot - r[i]);
    }
    if (jacobian != nullptr && scale_ != 1.0) {
      for (int i = 0; i < m * p; ++i) b[i] *= scale_;
    }
    offset += m;
  }
  return true;
}

int64_t AddLinearRowsResiduals(const LinearRows& rows, double* w,
                               ceres::LossFunction* loss, int batch_size,
                               ceres::Problem* problem, double scale) {
  if (loss != nullptr) batch_size = 1;
  batch_size = std::max(batch_size, 1);
  int64_t blocks = 0;
  const int64_t s = rows.num_samples();
  for (int64_t begin = 0; begin < s;) {
    int64_t end = begin;
    int count = 0;
    int nonempty = 0;
    while (end < s && count < batch_size) {
      if (rows.NumRows(end) > 0) ++nonempty;
      ++end;
      ++count;
    }
    if (nonempty > 0) {
      problem->AddResidualBlock(new LinearRowsCost(&rows, begin, end, scale),
                                loss, w);
      ++blocks;
    }
    begin = end;
  }
  return blocks;
}

}  // namespace nullspace::internal
