#include "solvers/linalg/reduced_normal_equations.h"

#include <cmath>

#include "base/communicator.h"

namespace nullspace::internal {

ReducedNormalEquations::ReducedNormalEquations(int64_t k)
    : k_(k), exact_(k * k + k + 1) {}

void ReducedNormalEquations::Add(const NormalEquations& part) {
  exact_.Add(0, part.lhs.data(), k_ * k_);
  exact_.Add(k_ * k_, part.rhs.data(), k_);
  exact_.Add(k_ * k_ + k_, &part.yy, 1);
  samples_ += part.samples;
  rows_ += part.rows;
}

NormalEquations ReducedNormalEquations::ReduceToRoot(
    std::vector<double>* counters, double* bytes) const {
  Communicator& world = World();
  std::vector<double> packed = exact_.Packed();
  world.CompensatedSumToRoot(packed.data(), exact_.size());
  std::vector<double> counts = *counters;
  counts.push_back(static_cast<double>(samples_));
  counts.push_back(static_cast<double>(rows_));
  world.SumToRoot(counts.data(), static_cast<int64_t>(counts.size()));
  if (bytes != nullptr) {
    *bytes =
        static_cast<double>((packed.size() + counts.size()) * sizeof(double));
  }
  const std::vector<double> total = RoundPacked(packed, exact_.size());
  NormalEquations sums(static_cast<int>(k_));
  sums.lhs = Eigen::Map<const MatrixXd>(total.data(), k_, k_);
  sums.rhs = Eigen::Map<const VectorXd>(total.data() + k_ * k_, k_);
  sums.yy = total[static_cast<size_t>(k_ * k_ + k_)];
  sums.rows = std::llround(counts.back());
  counts.pop_back();
  sums.samples = std::llround(counts.back());
  counts.pop_back();
  *counters = counts;
  return sums;
}

}  // namespace nullspace::internal
