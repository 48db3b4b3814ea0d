#include "problems/rows/block_sparse_cost.h"

#include <glog/logging.h>

#include <algorithm>

namespace nullspace::internal {

BlockSparseRowsCost::BlockSparseRowsCost(const LocalLinearRows* rows,
                                         int64_t begin, int64_t end,
                                         std::vector<int> blocks,
                                         int block_size)
    : rows_(rows),
      begin_(begin),
      end_(end),
      blocks_(std::move(blocks)),
      block_size_(block_size) {
  int total = 0;
  for (int64_t n = begin; n < end; ++n) total += rows_->NumRows(n);
  CHECK_GT(total, 0);
  CHECK(!blocks_.empty());
  set_num_residuals(total);
  const int p = rows_->num_parameters();
  for (int b : blocks_) {
    mutable_parameter_block_sizes()->push_back(
        std::min(block_size_, p - b * block_size_));
  }
}

bool BlockSparseRowsCost::Evaluate(double const* const* parameters,
                                   double* residuals,
                                   double** jacobians) const {
  const int p = rows_->num_parameters();
  thread_local std::vector<int> near;
  thread_local std::vector<double> local;
  thread_local std::vector<int> slot;  // parameter block → index in blocks_
  slot.assign((p + block_size_ - 1) / block_size_, -1);
  for (size_t i = 0; i < blocks_.size(); ++i) slot[blocks_[i]] = i;
  const int total = num_residuals();
  if (jacobians != nullptr) {
    for (size_t i = 0; i < blocks_.size(); ++i) {
      if (jacobians[i] == nullptr) continue;
      const int size = parameter_block_sizes()[i];
      std::fill(jacobians[i], jacobians[i] + static_cast<size_t>(total) * size,
                0.0);
    }
  }
  int offset = 0;
  for (int64_t n = begin_; n < end_; ++n) {
    const int m = rows_->NumRows(n);
    if (m == 0) continue;
    local.resize(static_cast<size_t>(m) * rows_->num_parameters());
    rows_->LocalRows(n, &near, local.data(), residuals + offset);
    const int local_m = static_cast<int>(near.size());
    for (int r = 0; r < m; ++r) {
      double value = -residuals[offset + r];
      const double* row = local.data() + static_cast<size_t>(r) * local_m;
      for (int j = 0; j < local_m; ++j) {
        const int k = near[j];
        const int block = slot[k / block_size_];
        CHECK_GE(block, 0);
        const int within = k % block_size_;
        value += row[j] * parameters[block][within];
        if (jacobians != nullptr && jacobians[block] != nullptr) {
          const int size = parameter_block_sizes()[block];
          jacobians[block][static_cast<size_t>(offset + r) * size + within] =
              row[j];
        }
      }
      residuals[offset + r] = value;
    }
    offset += m;
  }
  return true;
}

int64_t AddBlockSparseResiduals(const LocalLinearRows& rows, double* w,
                                int block_size, ceres::LossFunction* loss,
                                int batch_rows, ceres::Problem* problem) {
  const int64_t s = rows.num_samples();
  const int p = rows.num_parameters();
  const int max_samples =
      loss != nullptr ? 1
                      : std::max(1, batch_rows / std::max(1, rows.max_rows()));
  std::vector<int> near;
  std::vector<double> local;
  std::vector<double> target(std::max(1, rows.max_rows()));
  std::vector<char> touched((p + block_size - 1) / block_size, 0);
  int64_t nonzeros = 0;
  for (int64_t begin = 0; begin < s;) {
    const int64_t end = std::min<int64_t>(s, begin + max_samples);
    std::vector<int> blocks;
    int total = 0;
    for (int64_t n = begin; n < end; ++n) {
      const int m = rows.NumRows(n);
      if (m == 0) continue;
      total += m;
      local.resize(static_cast<size_t>(m) * p);
      rows.LocalRows(n, &near, local.data(), target.data());
      for (int k : near) {
        const int b = k / block_size;
        if (!touched[b]) {
          touched[b] = 1;
          blocks.push_back(b);
        }
      }
    }
    if (total > 0 && !blocks.empty()) {
      std::sort(blocks.begin(), blocks.end());
      std::vector<double*> pointers;
      int width = 0;
      for (int b : blocks) {
        touched[b] = 0;
        pointers.push_back(w + static_cast<ptrdiff_t>(b) * block_size);
        width += std::min(block_size, p - b * block_size);
      }
      nonzeros += static_cast<int64_t>(total) * width;
      problem->AddResidualBlock(
          new BlockSparseRowsCost(&rows, begin, end, blocks, block_size), loss,
          pointers);
    } else {
      for (int b : blocks) touched[b] = 0;
    }
    begin = end;
  }
  return nonzeros;
}

}  // namespace nullspace::internal
