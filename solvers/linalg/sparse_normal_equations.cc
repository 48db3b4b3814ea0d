#include "solvers/linalg/sparse_normal_equations.h"

#include <glog/logging.h>

#include <Eigen/Core>
#include <algorithm>
#include <vector>

#include "base/parallel_for.h"
#include "solvers/linalg/blas.h"

namespace nullspace::internal {
namespace {

// Dense batches (every parameter touched) are gathered into one block of
// this many rows per BLAS rank-k update; see
// solvers/linalg/linear_least_squares.cc.
constexpr int kDenseBlockRows = 512;

struct ThreadSums {
  NormalEquations sums;
  SparseAccumulationStats stats;
  double near_total = 0.0;
  double union_total = 0.0;
};

void AccumulateRange(const LocalLinearRows& rows, int64_t begin, int64_t end,
                     int batch_rows, ThreadSums* out) {
  const int p = rows.num_parameters();
  const int max_rows = std::max(rows.max_rows(), 1);
  out->sums = NormalEquations(p);
  // Per batch: each sample's parameters, its local rows' place, the union.
  std::vector<std::vector<int>> parameters;
  std::vector<int> counts;
  std::vector<size_t> offsets;
  std::vector<double> targets;
  std::vector<int> position(p, -1);
  std::vector<int> union_list;
  std::vector<double> a, gram, unspread;
  const int max_samples = std::max(1, batch_rows / max_rows);
  parameters.resize(max_samples);
  counts.resize(max_samples);
  offsets.resize(max_samples);
  targets.resize(static_cast<size_t>(max_samples) * max_rows);
  MatrixXd& lhs = out->sums.lhs;
  // Dense batches wait here (row-major, pending_rows × p) for one update. A
  // batch's samples write their local rows in their slots after the pending
  // ones; a dense batch's rows then stay where they are.
  const int batch_capacity = max_samples * max_rows;
  std::vector<double> pending(
      static_cast<size_t>(kDenseBlockRows + batch_capacity) * p);
  std::vector<double> pending_targets(kDenseBlockRows + batch_capacity);
  int pending_rows = 0;
  auto flush_dense = [&]() {
    if (pending_rows == 0) return;
    AddNormalEquationsBlock(pending.data(), pending_rows, p, p,
                            pending_targets.data(), lhs.data(), p,
                            out->sums.rhs.data());
    pending_rows = 0;
  };
  for (int64_t first = begin; first < end;) {
    if (pending_rows >= kDenseBlockRows) flush_dense();
    double* slots = pending.data() + static_cast<size_t>(pending_rows) * p;
    const int64_t last = std::min<int64_t>(end, first + max_samples);
    const int batch = static_cast<int>(last - first);
    int total_rows = 0;
    union_list.clear();
    for (int i = 0; i < batch; ++i) {
      const int64_t n = first + i;
      counts[i] = rows.NumRows(n);
      ++out->sums.samples;
      out->sums.rows += rows.EquationCount(n);
      out->sums.yy += rows.ResidualOffset(n);
      if (counts[i] == 0) continue;
      offsets[i] = static_cast<size_t>(total_rows) * p;
      rows.LocalRows(n, &parameters[i], slots + offsets[i],
                     targets.data() + total_rows);
      total_rows += counts[i];
      out->near_total += static_cast<double>(parameters[i].size());
      out->stats.jacobian_nonzeros +=
          static_cast<int64_t>(counts[i]) * parameters[i].size();
      for (int k : parameters[i]) {
        if (position[k] < 0) {
          position[k] = 0;
          union_list.push_back(k);
        }
      }
    }
    first = last;
    if (total_rows == 0) continue;
    std::sort(union_list.begin(), union_list.end());
    const int m = static_cast<int>(union_list.size());
    for (int j = 0; j < m; ++j) position[union_list[j]] = j;
    const Eigen::Map<const VectorXd> y(targets.data(), total_rows);
    if (m == p) {
      // Dense: rows of samples that touch every parameter are in place;
      // the others are spread over their slot's full width.
      for (int i = 0; i < batch; ++i) {
        const int local_m = static_cast<int>(parameters[i].size());
        if (counts[i] == 0 || local_m == p) continue;
        double* slot = slots + offsets[i];
        unspread.assign(slot, slot + static_cast<size_t>(counts[i]) * local_m);
        SpreadLocalRows(unspread.data(), parameters[i], counts[i], p, slot);
      }
      std::copy(targets.data(), targets.data() + total_rows,
                pending_targets.data() + pending_rows);
      pending_rows += total_rows;
    } else {
      // Sparse: the batch's rows over the union (total_rows × m), one
      // rank-k update, scattered into the P×P sums.
      a.assign(static_cast<size_t>(total_rows) * m, 0.0);
      int row = 0;
      for (int i = 0; i < batch; ++i) {
        if (counts[i] == 0) continue;
        const std::vector<int>& near = parameters[i];
        const int local_m = static_cast<int>(near.size());
        const double* local = slots + offsets[i];
        for (int r = 0; r < counts[i]; ++r, ++row) {
          double* out_row = a.data() + static_cast<size_t>(row) * m;
          const double* in_row = local + static_cast<size_t>(r) * local_m;
          for (int j = 0; j < local_m; ++j)
            out_row[position[near[j]]] = in_row[j];
        }
      }
      gram.assign(static_cast<size_t>(m) * m, 0.0);
      VectorXd rhs = VectorXd::Zero(m);
      AddNormalEquationsBlock(a.data(), total_rows, m, m, targets.data(),
                              gram.data(), m, rhs.data());
      for (int j = 0; j < m; ++j) {
        const int gj = union_list[j];
        double* column = lhs.data() + static_cast<size_t>(gj) * p;
        const double* local_column = gram.data() + static_cast<size_t>(j) * m;
        for (int i = j; i < m; ++i) column[union_list[i]] += local_column[i];
        out->sums.rhs(gj) += rhs(j);
      }
    }
    out->sums.yy += y.squaredNorm();
    out->union_total += m;
    ++out->stats.batches;
    for (int k : union_list) position[k] = -1;
  }
  flush_dense();
}

}  // namespace

void AccumulateSparseNormalEquations(const LocalLinearRows& rows, int threads,
                                     NormalEquations* sums,
                                     SparseAccumulationStats* stats,
                                     int batch_rows) {
  CHECK(sums != nullptr);
  const int p = rows.num_parameters();
  CHECK_EQ(sums->rhs.size(), p);
  const int64_t s = rows.num_samples();
  const int64_t min_per_worker = 256;
  std::vector<ThreadSums> partials(ParallelWorkers(s, threads, min_per_worker));
  const SingleThreadedBlas single_threaded_blas;  // our threads, not BLAS'
  ParallelFor(
      s, threads, min_per_worker, [&](int64_t begin, int64_t end, int worker) {
        AccumulateRange(rows, begin, end, batch_rows, &partials[worker]);
      });
  // The incoming sums are full symmetric; the new ones lower only.
  NormalEquations added(p);
  SparseAccumulationStats total;
  double near_total = 0.0, union_total = 0.0;
  for (const ThreadSums& partial : partials) {
    added.Add(partial.sums);
    total.batches += partial.stats.batches;
    total.jacobian_nonzeros += partial.stats.jacobian_nonzeros;
    near_total += partial.near_total;
    union_total += partial.union_total;
  }
  added.lhs = added.lhs.selfadjointView<Eigen::Lower>();
  sums->Add(added);
  if (stats != nullptr) {
    const int64_t nonempty = std::max<int64_t>(total.batches, 1);
    total.mean_near = near_total / std::max<double>(1.0, s);
    total.mean_union = union_total / nonempty;
    stats->batches += total.batches;
    stats->jacobian_nonzeros += total.jacobian_nonzeros;
    stats->mean_near = total.mean_near;
    stats->mean_union = total.mean_union;
  }
}

}  // namespace nullspace::internal
