#include "solvers/selection/held_out_rows.h"

#include <algorithm>

#include "base/parallel_for.h"

namespace nullspace::internal {
namespace {

// Samples per worker: enough to pay for a thread and its row buffer.
constexpr int64_t kMinPerWorker = 256;

}  // namespace

HeldOutSums SumHeldOut(const LinearRows& rows,
                       const std::vector<int64_t>& samples, int threads) {
  const int64_t count = static_cast<int64_t>(samples.size());
  std::vector<HeldOutSums> parts(
      ParallelWorkers(count, threads, kMinPerWorker));
  ParallelFor(count, threads, kMinPerWorker,
              [&](int64_t begin, int64_t end, int worker) {
                const int capacity = std::max(rows.max_rows(), 1);
                RowMatrix b(capacity, rows.num_parameters());
                VectorXd y(capacity);
                HeldOutSums& sums = parts[worker];
                for (int64_t i = begin; i < end; ++i) {
                  const int64_t n = samples[i];
                  const int m = rows.NumRows(n);
                  ++sums.samples;
                  sums.rows += rows.EquationCount(n);
                  sums.yy += rows.ResidualOffset(n);
                  if (m == 0) continue;
                  rows.Rows(n, b.data(), y.data());
                  sums.yy += y.head(m).squaredNorm();
                  sums.trace += b.topRows(m).squaredNorm();
                }
              });
  HeldOutSums total;
  for (const HeldOutSums& part : parts) {
    total.samples += part.samples;
    total.rows += part.rows;
    total.yy += part.yy;
    total.trace += part.trace;
  }
  return total;
}

std::vector<double> HeldOutSquaredResiduals(
    const LinearRows& rows, const std::vector<int64_t>& samples,
    const std::vector<const VectorXd*>& weights, int threads) {
  const int p = rows.num_parameters();
  // The weight vectors side by side: one product B_n W per sample.
  std::vector<int> used;
  for (size_t i = 0; i < weights.size(); ++i) {
    if (weights[i] != nullptr) used.push_back(static_cast<int>(i));
  }
  std::vector<double> squared(weights.size(), 0.0);
  if (used.empty()) return squared;
  const int r = static_cast<int>(used.size());
  MatrixXd w(p, r);
  for (int j = 0; j < r; ++j) w.col(j) = *weights[used[j]];
  const int64_t count = static_cast<int64_t>(samples.size());
  const int workers = ParallelWorkers(count, threads, kMinPerWorker);
  std::vector<VectorXd> parts(workers, VectorXd::Zero(r));
  double offset = 0.0;  // the same for every w
  std::vector<double> offsets(workers, 0.0);
  ParallelFor(count, threads, kMinPerWorker,
              [&](int64_t begin, int64_t end, int worker) {
                const int capacity = std::max(rows.max_rows(), 1);
                RowMatrix b(capacity, p);
                VectorXd y(capacity);
                MatrixXd residual(capacity, r);
                VectorXd& sums = parts[worker];
                for (int64_t i = begin; i < end; ++i) {
                  const int64_t n = samples[i];
                  const int m = rows.NumRows(n);
                  offsets[worker] += rows.ResidualOffset(n);
                  if (m == 0) continue;
                  rows.Rows(n, b.data(), y.data());
                  residual.topRows(m).noalias() = b.topRows(m) * w;
                  residual.topRows(m).colwise() -= y.head(m);
                  sums +=
                      residual.topRows(m).colwise().squaredNorm().transpose();
                }
              });
  for (int t = 0; t < workers; ++t) offset += offsets[t];
  VectorXd total = VectorXd::Zero(r);
  for (const VectorXd& part : parts) total += part;
  for (int j = 0; j < r; ++j) squared[used[j]] = total(j) + offset;
  return squared;
}

}  // namespace nullspace::internal
