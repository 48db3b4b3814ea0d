#include "solvers/linalg/linear_least_squares.h"

#include <glog/logging.h>

#include <Eigen/Cholesky>
#include <algorithm>
#include <cmath>
#include <condition_variable>
#include <functional>
#include <memory>
#include <mutex>
#include <numeric>

#include "base/parallel_for.h"
#include "solvers/linalg/blas.h"
#include "solvers/linalg/kronecker_normal_equations.h"

namespace nullspace::internal {
namespace {

// Rows folded into the partial sums at once by one BLAS rank-k update
// (dsyrk): 512 rows × 200 weights is 0.8 MB, within a core's L2 cache, and
// long enough for OpenBLAS to run near its peak
// (bench/machine_limits_benchmark.cc, BM_SyrkBlas).
constexpr int kBlockRows = 512;

// The rows of a list of samples, gathered into blocks of kBlockRows rows,
// each folded in by one rank-k update into the lower triangle of `*sums`.
class BlockAccumulator {
 public:
  explicit BlockAccumulator(const LinearRows& rows)
      : rows_(rows),
        p_(rows.num_parameters()),
        capacity_(std::max(kBlockRows, std::max(rows.max_rows(), 1))),
        block_(capacity_, p_),
        target_(capacity_) {}

  // Adds the samples `begin`…`end` (indices into the rows) to `*sums`.
  void Add(const int64_t* begin, const int64_t* end, NormalEquations* sums) {
    for (const int64_t* it = begin; it != end; ++it) {
      const int64_t n = *it;
      const int m = rows_.NumRows(n);
      ++sums->samples;
      sums->rows += rows_.EquationCount(n);
      sums->yy += rows_.ResidualOffset(n);
      if (m == 0) continue;
      if (filled_ + m > capacity_) Flush(sums);
      rows_.Rows(n, block_.row(filled_).data(), target_.data() + filled_);
      filled_ += m;
    }
    Flush(sums);
  }

 private:
  void Flush(NormalEquations* sums) {
    if (filled_ == 0) return;
    AddNormalEquationsBlock(block_.data(), filled_, p_, p_, target_.data(),
                            sums->lhs.data(), p_, sums->rhs.data());
    sums->yy += target_.head(filled_).squaredNorm();
    filled_ = 0;
  }

  const LinearRows& rows_;
  const int p_;
  const int capacity_;
  RowMatrix block_;
  VectorXd target_;
  int filled_ = 0;
};

}  // namespace

void NormalEquations::Add(const NormalEquations& other) {
  lhs += other.lhs;
  rhs += other.rhs;
  yy += other.yy;
  samples += other.samples;
  rows += other.rows;
}

void NormalEquations::Subtract(const NormalEquations& other) {
  lhs -= other.lhs;
  rhs -= other.rhs;
  yy -= other.yy;
  samples -= other.samples;
  rows -= other.rows;
}

std::vector<NormalEquations> SumPartsOnThreads(
    int64_t samples, int parameters, const std::vector<int>& part, int parts,
    int threads, const std::function<SampleAdder()>& make_adder) {
  const int64_t s = samples;
  const int p = parameters;
  CHECK(part.empty() || static_cast<int64_t>(part.size()) == s);
  CHECK_GE(parts, 1);
  // Each part's samples, ascending.
  std::vector<std::vector<int64_t>> members(parts);
  if (part.empty()) {
    members[0].resize(s);
    std::iota(members[0].begin(), members[0].end(), int64_t{0});
  } else {
    for (int64_t n = 0; n < s; ++n) {
      CHECK_LT(part[n], parts);
      if (part[n] >= 0) members[part[n]].push_back(n);
    }
  }
  int64_t used = 0;
  for (const auto& m : members) used += static_cast<int64_t>(m.size());
  // Enough work per thread to pay for its P×P sums.
  const int64_t min_per_thread = 256;
  const int count = ParallelWorkers(used, threads, min_per_thread);
  std::vector<NormalEquations> sums(parts, NormalEquations(p));
  // Thread t sums slice t of every part, part after part: the threads stay
  // balanced whatever the parts' sizes, and each needs one P×P scratch.
  // Thread 0 sums straight into the result; the others add theirs in
  // thread order, so the rounding does not depend on timing.
  std::mutex mutex;
  std::condition_variable turn;
  std::vector<int> merged(parts, 0);  // threads whose slice part k holds
  auto work = [&](int t) {
    const SampleAdder add = make_adder();
    NormalEquations scratch(t == 0 ? 0 : p);
    for (int k = 0; k < parts; ++k) {
      const std::vector<int64_t>& m = members[k];
      const int64_t size = static_cast<int64_t>(m.size());
      const int64_t* begin = m.data() + size * t / count;
      const int64_t* end = m.data() + size * (t + 1) / count;
      if (t == 0) {
        add(begin, end, &sums[k]);
        std::lock_guard<std::mutex> lock(mutex);
        merged[k] = 1;
        turn.notify_all();
        continue;
      }
      scratch.lhs.setZero();
      scratch.rhs.setZero();
      scratch.yy = 0.0;
      scratch.samples = scratch.rows = 0;
      add(begin, end, &scratch);
      std::unique_lock<std::mutex> lock(mutex);
      turn.wait(lock, [&] { return merged[k] == t; });
      sums[k].Add(scratch);
      ++merged[k];
      turn.notify_all();
    }
  };
  const SingleThreadedBlas single_threaded_blas;  // our threads, not BLAS'
  RunWorkers(count, work);
  // Only the lower triangles need be updated: mirror them.
  for (NormalEquations& part_sums : sums) {
    part_sums.lhs = part_sums.lhs.selfadjointView<Eigen::Lower>();
  }
  return sums;
}

std::vector<NormalEquations> AccumulatePartNormalEquations(
    const LinearRows& rows, const std::vector<int>& part, int parts,
    int threads) {
  // Kronecker-structured rows (the policies') sum fewer products.
  if (const auto* kronecker = dynamic_cast<const KroneckerRows*>(&rows)) {
    return AccumulateKroneckerParts(*kronecker, part, parts, threads);
  }
  return SumPartsOnThreads(
      rows.num_samples(), rows.num_parameters(), part, parts, threads,
      [&rows]() -> SampleAdder {
        auto accumulator = std::make_shared<BlockAccumulator>(rows);
        return [accumulator](const int64_t* begin, const int64_t* end,
                             NormalEquations* sums) {
          accumulator->Add(begin, end, sums);
        };
      });
}

void AccumulateNormalEquations(const LinearRows& rows,
                               const std::vector<char>& held_out, int threads,
                               NormalEquations* train,
                               NormalEquations* validation) {
  CHECK(train != nullptr);
  CHECK(held_out.empty() || validation != nullptr);
  CHECK(held_out.empty() ||
        static_cast<int64_t>(held_out.size()) == rows.num_samples());
  std::vector<int> part(held_out.size());
  for (size_t n = 0; n < held_out.size(); ++n) {
    part[n] = held_out[n] == kSkipSample ? -1 : held_out[n] != 0 ? 1 : 0;
  }
  std::vector<NormalEquations> sums =
      AccumulatePartNormalEquations(rows, part, 2, threads);
  *train = std::move(sums[0]);
  if (validation != nullptr) *validation = std::move(sums[1]);
}

NormalEquations AccumulateNormalEquations(const LinearRows& rows, int threads) {
  return std::move(AccumulatePartNormalEquations(rows, {}, 1, threads)[0]);
}

RidgeSolution SolveRidge(const NormalEquations& equations, double ridge) {
  CHECK_GE(ridge, 0.0);
  RidgeSolution solution;
  const int p = static_cast<int>(equations.rhs.size());
  if (equations.rows == 0) {
    solution.message = "no equations";
    return solution;
  }
  auto regularised = [&]() {
    MatrixXd lhs = equations.lhs;
    lhs.diagonal().array() += ridge * static_cast<double>(equations.rows);
    return lhs;
  };
  MatrixXd lhs = regularised();
  if (ridge > 0.0) {
    // LAPACK's blocked Cholesky (several times Eigen's LLT from K ~ 1000),
    // in place; the rare fallback below rebuilds the matrix.
    if (FactorCholeskyLower(lhs.data(), p, p)) {
      solution.w = equations.rhs;
      SolveCholeskyLower(lhs.data(), p, p, solution.w.data());
    } else {
      lhs = regularised();
    }
  }
  if (solution.w.size() != p) {
    Eigen::LDLT<MatrixXd> ldlt(lhs);
    if (ldlt.info() != Eigen::Success) {
      solution.message = "the normal equations could not be factorised";
      return solution;
    }
    // A (numerically) zero pivot means the data do not determine w.
    const VectorXd pivots = ldlt.vectorD().cwiseAbs();
    const double largest = pivots.maxCoeff();
    if (!(largest > 0.0) || pivots.minCoeff() <= 1e-14 * largest) {
      solution.message =
          "the data do not determine every weight (singular normal "
          "equations); use regularization > 0";
      return solution;
    }
    solution.w = ldlt.solve(equations.rhs);
  }
  if (!solution.w.allFinite()) {
    solution.message = "the solution is not finite";
    return solution;
  }
  solution.ok = true;
  return solution;
}

double SquaredResidual(const NormalEquations& equations, const VectorXd& w) {
  const double value =
      w.dot(equations.lhs * w) - 2.0 * w.dot(equations.rhs) + equations.yy;
  return std::max(value, 0.0);
}

double SquaredResidual(const LinearRows& rows, const VectorXd& w, int threads) {
  if (const auto* kronecker = dynamic_cast<const KroneckerRows*>(&rows)) {
    return KroneckerSquaredResidual(*kronecker, w, threads);
  }
  const int64_t s = rows.num_samples();
  const int p = rows.num_parameters();
  CHECK_EQ(w.size(), p);
  const int64_t min_per_worker = 256;
  std::vector<double> sums(ParallelWorkers(s, threads, min_per_worker), 0.0);
  auto work = [&](int64_t begin, int64_t end, int t) {
    RowMatrix b(std::max(rows.max_rows(), 1), p);
    VectorXd y(std::max(rows.max_rows(), 1));
    double sum = 0.0;
    for (int64_t n = begin; n < end; ++n) {
      const int m = rows.NumRows(n);
      sum += rows.ResidualOffset(n);
      if (m == 0) continue;
      rows.Rows(n, b.data(), y.data());
      sum += (b.topRows(m) * w - y.head(m)).squaredNorm();
    }
    sums[t] = sum;
  };
  ParallelFor(s, threads, min_per_worker, work);
  double total = 0.0;
  for (double v : sums) total += v;
  return total;
}

}  // namespace nullspace::internal
