#include "problems/rows/whitened_rows.h"

#include <glog/logging.h>

#include <vector>

namespace nullspace::internal {

WhitenedRows::WhitenedRows(std::unique_ptr<LinearRows> rows, MatrixXd transform)
    : ForwardingRows(std::move(rows)), transform_(std::move(transform)) {
  CHECK_EQ(transform_.rows(), wrapped().num_parameters());
}

void WhitenedRows::Rows(int64_t n, double* jacobian, double* target) const {
  const int m = wrapped().NumRows(n);
  const int p = wrapped().num_parameters();
  thread_local std::vector<double> raw;
  raw.resize(static_cast<size_t>(m) * p);
  wrapped().Rows(n, raw.data(), target);
  Eigen::Map<const RowMatrix> b(raw.data(), m, p);
  Eigen::Map<RowMatrix> out(jacobian, m, transform_.cols());
  // Row by row (a matrix-vector product each): a product of the m×P block
  // would repack the whole P×P transform for every sample.
  for (int i = 0; i < m; ++i) out.row(i).noalias() = b.row(i) * transform_;
}

}  // namespace nullspace::internal
