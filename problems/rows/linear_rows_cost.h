// A Ceres cost function over a batch of samples of a `LinearRows` problem
// (problems/rows/linear_rows.h): residuals B_n w − y_n for n in [begin, end),
// stacked, with the analytic Jacobian B_n. One parameter block, w (P).
//
// Batching many samples per residual block keeps Ceres' bookkeeping small
// (its cost is per residual block); with a robust loss each block must hold
// one sample, since
// Ceres applies the loss to a block's whole squared norm.
//
//   problem.AddResidualBlock(new LinearRowsCost(&rows, begin, end), loss,
//                            w.data());
//
// The LinearRows object must outlive the cost function.
#ifndef NULLSPACE_PROBLEMS_ROWS_LINEAR_ROWS_COST_H_
#define NULLSPACE_PROBLEMS_ROWS_LINEAR_ROWS_COST_H_

#include <ceres/cost_function.h>
#include <ceres/loss_function.h>
#include <ceres/problem.h>

#include <cstdint>

#include "problems/rows/linear_rows.h"

namespace nullspace::internal {

class LinearRowsCost : public ceres::CostFunction {
 public:
  // Requires 0 <= begin < end <= rows->num_samples() and at least one row
  // in the batch (CHECKed).
  // Residuals and Jacobian are multiplied by `scale` (> 0): a robust fit
  // divides by its loss scale so that Ceres' tolerances are relative to it.
  LinearRowsCost(const LinearRows* rows, int64_t begin, int64_t end,
                 double scale = 1.0);

  bool Evaluate(double const* const* parameters, double* residuals,
                double** jacobians) const override;

 private:
  const LinearRows* rows_;
  int64_t begin_;
  int64_t end_;
  double scale_;
};

// Adds the residual blocks of all samples of `rows` to `problem` over the
// parameter block `w` (rows->num_parameters() values): batches of
// `batch_size` samples (1 when `loss` is not null). `loss` may be null; the
// problem takes ownership of it (shared by all blocks). Returns the number
// of residual blocks added. `scale` as in LinearRowsCost.
int64_t AddLinearRowsResiduals(const LinearRows& rows, double* w,
                               ceres::LossFunction* loss, int batch_size,
                               ceres::Problem* problem, double scale = 1.0);

}  // namespace nullspace::internal

#endif  // NULLSPACE_PROBLEMS_ROWS_LINEAR_ROWS_COST_H_
