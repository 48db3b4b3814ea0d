// The paper's Proposition 3.1 (eq. 8–9): along each trajectory the potential
// rises by φ(x_{t+1}) − φ(x_t) ≈ (x_{t+1} − x_t)ᵀ ū_t, with ū_t = u_t
// (Euler) or ½(u_t + u_{t+1}) (modified Euler / trapezoid). Summing the
// increments gives values φ̃_t of the potential up to one unknown offset per
// trajectory, and the fit is
//
//     r_t = ψ(x_t)ᵀ w − (φ̃_t + c_j),     j the trajectory of sample t,
//
// with basis weights w shared and one offset c_j per trajectory.
//
// Eq. 9 replaces ∇φ by N∇φ in the increment; this is exact to first order
// when x_{t+1} − x_t lies in the range of an orthogonal N (motion only in the
// null space, u_task = 0), which is what the method assumes.
//
// Two forms of the same least squares:
// - TrajectoryPotentialCost: the Ceres cost function, parameter blocks w (K)
//   and c_j (1), a batch of samples of one trajectory per residual block;
//   block-sparse (each block touches one offset): the Schur solvers
//   eliminate the offsets, SPARSE_NORMAL_CHOLESKY exploits the sparsity.
// - CentredTrajectoryRows: the offsets eliminated exactly (c_j* is the
//   trajectory's mean of ψᵀw − φ̃), leaving LinearRows over w alone with one
//   sample per trajectory: rows (ψ(x_t) − ψ̄_j)ᵀ and targets φ̃_t − φ̃̄_j.
//   Used by the normal-equations path and the hyper-parameter search (the
//   held-out split is then by trajectory).
// Trajectories with a single sample determine nothing and are left out.
#ifndef NULLSPACE_PROBLEMS_ROWS_TRAJECTORY_POTENTIAL_H_
#define NULLSPACE_PROBLEMS_ROWS_TRAJECTORY_POTENTIAL_H_

#include <ceres/cost_function.h>

#include <cstdint>
#include <vector>

#include "problems/rows/linear_rows.h"
#include <nullspace/datasets/dataset.h>
#include <nullspace/models/gaussian_rbf.h>
#include <nullspace/problems/problem_file.h>

namespace nullspace::internal {

// Rows [begin, end) of a data set: one trajectory.
struct TrajectoryRange {
  int64_t begin = 0;
  int64_t end = 0;
  int64_t id = 0;  // the `traj` value
  int64_t size() const { return end - begin; }
};

// Splits data.traj into runs of equal ids. Throws InputError naming the file
// and line when an id appears again after another trajectory (rows of a
// trajectory must be consecutive) or when data has no traj column.
std::vector<TrajectoryRange> SplitTrajectories(const Dataset& data);

// φ̃ for every sample: 0 at each trajectory's first sample, then the summed
// increments of `rule`. Requires data.has_u().
VectorXd IntegrateAlongTrajectories(const Dataset& data,
                                    const std::vector<TrajectoryRange>& trajs,
                                    IntegrationRule rule);

class TrajectoryPotentialCost : public ceres::CostFunction {
 public:
  // Samples [begin, end) of one trajectory; `values` = φ̃ (all samples).
  // Pointers must outlive the cost function.
  // Residuals and Jacobians are multiplied by `scale` (> 0; see
  // LinearRowsCost).
  TrajectoryPotentialCost(const GaussianRbf* basis, const Dataset* data,
                          const VectorXd* values, int64_t begin, int64_t end,
                          double scale = 1.0);

  // parameters[0] = w (K), parameters[1] = c_j (1).
  bool Evaluate(double const* const* parameters, double* residuals,
                double** jacobians) const override;

 private:
  const GaussianRbf* basis_;
  const Dataset* data_;
  const VectorXd* values_;
  int64_t begin_;
  int64_t end_;
  double scale_;
};

class CentredTrajectoryRows : public LinearRows {
 public:
  // `trajs` as from SplitTrajectories, `values` = φ̃. Pointers must outlive
  // the rows.
  CentredTrajectoryRows(const GaussianRbf* basis, const Dataset* data,
                        const VectorXd* values,
                        std::vector<TrajectoryRange> trajs);

  int num_parameters() const override { return basis_->size(); }
  int64_t num_samples() const override {
    return static_cast<int64_t>(trajs_.size());
  }
  int max_rows() const override { return max_rows_; }
  int NumRows(int64_t n) const override;
  void Rows(int64_t n, double* jacobian, double* target) const override;

 private:
  const GaussianRbf* basis_;
  const Dataset* data_;
  const VectorXd* values_;
  std::vector<TrajectoryRange> trajs_;
  int max_rows_ = 0;
};

}  // namespace nullspace::internal

#endif  // NULLSPACE_PROBLEMS_ROWS_TRAJECTORY_POTENTIAL_H_
