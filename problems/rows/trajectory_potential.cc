#include "problems/rows/trajectory_potential.h"

#include <glog/logging.h>

#include <algorithm>
#include <unordered_set>

#include <nullspace/base/error.h>

namespace nullspace::internal {

std::vector<TrajectoryRange> SplitTrajectories(const Dataset& data) {
  if (!data.has_traj()) {
    ThrowInputError(data.path, "method 'integrate' needs a traj column");
  }
  std::vector<TrajectoryRange> trajs;
  std::unordered_set<int64_t> seen;
  const int64_t n = static_cast<int64_t>(data.traj.size());
  for (int64_t i = 0; i < n;) {
    const int64_t id = data.traj[i];
    if (!seen.insert(id).second) {
      ThrowInputError(data.path, data.LineOf(i), 0,
                      "trajectory " + std::to_string(id) +
                          " continues after another trajectory: the rows of "
                          "one trajectory must be consecutive");
    }
    int64_t end = i + 1;
    while (end < n && data.traj[end] == id) ++end;
    trajs.push_back({i, end, id});
    i = end;
  }
  return trajs;
}

VectorXd IntegrateAlongTrajectories(const Dataset& data,
                                    const std::vector<TrajectoryRange>& trajs,
                                    IntegrationRule rule) {
  CHECK(data.has_u());
  VectorXd values = VectorXd::Zero(data.size());
  for (const TrajectoryRange& traj : trajs) {
    double phi = 0.0;
    values(traj.begin) = 0.0;
    for (int64_t t = traj.begin; t + 1 < traj.end; ++t) {
      const auto step = data.x.row(t + 1) - data.x.row(t);
      if (rule == IntegrationRule::kEuler) {
        phi += step.dot(data.u.row(t));
      } else {
        phi += 0.5 * step.dot(data.u.row(t) + data.u.row(t + 1));
      }
      values(t + 1) = phi;
    }
  }
  return values;
}

TrajectoryPotentialCost::TrajectoryPotentialCost(const GaussianRbf* basis,
                                                 const Dataset* data,
                                                 const VectorXd* values,
                                                 int64_t begin, int64_t end,
                                                 double scale)
    : basis_(basis),
      data_(data),
      values_(values),
      begin_(begin),
      end_(end),
      scale_(scale) {
  CHECK(0 <= begin && begin < end && end <= data->size());
  set_num_residuals(static_cast<int>(end - begin));
  mutable_parameter_block_sizes()->push_back(basis_->size());
  mutable_parameter_block_sizes()->push_back(1);
}

bool TrajectoryPotentialCost::Evaluate(double const* const* parameters,
                                       double* residuals,
                                       double** jacobians) const {
  const int k_count = basis_->size();
  const double* w = parameters[0];
  const double offset = parameters[1][0];
  thread_local std::vector<double> scratch;
  scratch.resize(k_count);
  for (int64_t t = begin_; t < end_; ++t) {
    const int i = static_cast<int>(t - begin_);
    double* psi = (jacobians != nullptr && jacobians[0] != nullptr)
                      ? jacobians[0] + static_cast<ptrdiff_t>(i) * k_count
                      : scratch.data();
    basis_->Values(data_->x.row(t).data(), psi);
    double phi = 0.0;
    for (int k = 0; k < k_count; ++k) phi += psi[k] * w[k];
    residuals[i] = scale_ * (phi - ((*values_)(t) + offset));
    if (psi != scratch.data() && scale_ != 1.0) {
      for (int k = 0; k < k_count; ++k) psi[k] *= scale_;
    }
    if (jacobians != nullptr && jacobians[1] != nullptr) {
      jacobians[1][i] = -scale_;
    }
  }
  return true;
}

CentredTrajectoryRows::CentredTrajectoryRows(const GaussianRbf* basis,
                                             const Dataset* data,
                                             const VectorXd* values,
                                             std::vector<TrajectoryRange> trajs)
    : basis_(basis), data_(data), values_(values), trajs_(std::move(trajs)) {
  for (const TrajectoryRange& traj : trajs_) {
    max_rows_ = std::max(max_rows_, NumRows(&traj - trajs_.data()));
  }
}

int CentredTrajectoryRows::NumRows(int64_t n) const {
  const int64_t size = trajs_[n].size();
  return size >= 2 ? static_cast<int>(size) : 0;
}

void CentredTrajectoryRows::Rows(int64_t n, double* jacobian,
                                 double* target) const {
  const TrajectoryRange& traj = trajs_[n];
  const int m = NumRows(n);
  if (m == 0) return;
  const int k_count = basis_->size();
  Eigen::Map<RowMatrix> b(jacobian, m, k_count);
  Eigen::Map<VectorXd> y(target, m);
  for (int i = 0; i < m; ++i) {
    basis_->Values(data_->x.row(traj.begin + i).data(), b.row(i).data());
    y(i) = (*values_)(traj.begin + i);
  }
  b.rowwise() -= b.colwise().mean();
  y.array() -= y.mean();
}

}  // namespace nullspace::internal
