// Ceres cost functions over a LocalLinearRows problem
// (problems/rows/truncated_rbf_rows.h) whose parameters are split into blocks
// of `block_size` consecutive entries: a batch of consecutive samples becomes
// one residual block over only the parameter blocks its samples touch, so
// Ceres sees the sparsity (it sees sparsity only between parameter blocks,
// not inside one) and SPARSE_NORMAL_CHOLESKY (SuiteSparse) can exploit it.
//
//   std::vector<double*> blocks = ...;  // w.data() + b·block_size
//   AddBlockSparseResiduals(rows, w.data(), block_size, loss, 256, &problem);
//
// Parameters should be ordered so that neighbouring indices are near in
// space (see SpatialOrder, solvers/selection/solver_path.h). The rows
// object must outlive the problem.
#ifndef NULLSPACE_PROBLEMS_ROWS_BLOCK_SPARSE_COST_H_
#define NULLSPACE_PROBLEMS_ROWS_BLOCK_SPARSE_COST_H_

#include <ceres/cost_function.h>
#include <ceres/loss_function.h>
#include <ceres/problem.h>

#include <cstdint>
#include <vector>

#include "problems/rows/truncated_rbf_rows.h"

namespace nullspace::internal {

class BlockSparseRowsCost : public ceres::CostFunction {
 public:
  // Samples [begin, end) over the parameter blocks `blocks` (ascending
  // block indices). CHECKs at least one row.
  BlockSparseRowsCost(const LocalLinearRows* rows, int64_t begin, int64_t end,
                      std::vector<int> blocks, int block_size);

  bool Evaluate(double const* const* parameters, double* residuals,
                double** jacobians) const override;

 private:
  const LocalLinearRows* rows_;
  int64_t begin_, end_;
  std::vector<int> blocks_;
  int block_size_;
};

// Adds every sample's residuals, `batch_rows` rows per residual block
// without a loss (one sample per block with one). `w` holds all P
// parameters; block b is w + b·block_size. `loss` may be null; the problem
// takes ownership. Returns the number of Jacobian non-zeros Ceres will
// store.
int64_t AddBlockSparseResiduals(const LocalLinearRows& rows, double* w,
                                int block_size, ceres::LossFunction* loss,
                                int batch_rows, ceres::Problem* problem);

}  // namespace nullspace::internal

#endif  // NULLSPACE_PROBLEMS_ROWS_BLOCK_SPARSE_COST_H_
