#include "solvers/linear_least_squares.h"

#include <glog/logging.h>

#include <Eigen/Cholesky>
#include <algorithm>
#include <cmath>
#include <thread>

#include "solvers/blas.h"

namespace nullspace {
namespace {

// Rows folded into the partial sums at once by one BLAS rank-k update
// (dsyrk): 512 rows × 200 weights is 0.8 MB, within a core's L2 cache, and
// long enough for OpenBLAS to run near its peak (bench/blas_benchmark.cc).
constexpr int kBlockRows = 512;

struct Partial {
  NormalEquations part[2];
};

void AccumulateRange(const LinearRows& rows, const std::vector<char>& held_out,
                     int64_t begin, int64_t end, Partial* out) {
  const int p = rows.num_parameters();
  const int max_rows = std::max(rows.max_rows(), 1);
  // Blocks for the two parts: rows gathered, then one rank-k update.
  const int capacity = std::max(kBlockRows, max_rows);
  RowMatrix block[2] = {RowMatrix(capacity, p), RowMatrix(capacity, p)};
  VectorXd target[2] = {VectorXd(capacity), VectorXd(capacity)};
  int filled[2] = {0, 0};
  for (int k = 0; k < 2; ++k) out->part[k] = NormalEquations(p);
  auto flush = [&](int k) {
    if (filled[k] == 0) return;
    AddLowerGram(block[k].data(), filled[k], p, p, out->part[k].lhs.data(), p);
    AddTransposeTimes(block[k].data(), filled[k], p, p, target[k].data(),
                      out->part[k].rhs.data());
    out->part[k].yy += target[k].head(filled[k]).squaredNorm();
    filled[k] = 0;
  };
  for (int64_t n = begin; n < end; ++n) {
    const char part = held_out.empty() ? 0 : held_out[n];
    if (part == kSkipSample) continue;
    const int k = part != 0 ? 1 : 0;
    const int m = rows.NumRows(n);
    ++out->part[k].samples;
    out->part[k].rows += rows.EquationCount(n);
    out->part[k].yy += rows.ResidualOffset(n);
    if (m == 0) continue;
    if (filled[k] + m > capacity) flush(k);
    rows.Rows(n, block[k].row(filled[k]).data(), target[k].data() + filled[k]);
    filled[k] += m;
  }
  flush(0);
  flush(1);
}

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

int ResolveThreadCount(int threads) {
  if (threads > 0) return threads;
  const unsigned hardware = std::thread::hardware_concurrency();
  return hardware > 0 ? static_cast<int>(hardware) : 1;
}

void AccumulateNormalEquations(const LinearRows& rows,
                               const std::vector<char>& held_out, int threads,
                               NormalEquations* train,
                               NormalEquations* validation) {
  CHECK(train != nullptr);
  CHECK(held_out.empty() || validation != nullptr);
  CHECK(held_out.empty() ||
        static_cast<int64_t>(held_out.size()) == rows.num_samples());
  const int64_t s = rows.num_samples();
  const int p = rows.num_parameters();
  // Enough work per thread to pay for its P×P sums.
  const int64_t min_per_thread = 256;
  const int count = static_cast<int>(std::max<int64_t>(
      1, std::min<int64_t>(ResolveThreadCount(threads), s / min_per_thread)));
  std::vector<Partial> partials(count);
  const SingleThreadedBlas single_threaded_blas;  // our threads, not BLAS'
  std::vector<std::thread> workers;
  for (int t = 0; t < count; ++t) {
    const int64_t begin = s * t / count;
    const int64_t end = s * (t + 1) / count;
    if (t + 1 == count) {
      AccumulateRange(rows, held_out, begin, end, &partials[t]);
    } else {
      workers.emplace_back(AccumulateRange, std::cref(rows),
                           std::cref(held_out), begin, end, &partials[t]);
    }
  }
  for (std::thread& w : workers) w.join();
  *train = NormalEquations(p);
  if (validation != nullptr) *validation = NormalEquations(p);
  for (const Partial& partial : partials) {
    train->Add(partial.part[0]);
    if (validation != nullptr) validation->Add(partial.part[1]);
  }
  // Only the lower triangle was updated: mirror it.
  train->lhs = train->lhs.selfadjointView<Eigen::Lower>();
  if (validation != nullptr) {
    validation->lhs = validation->lhs.selfadjointView<Eigen::Lower>();
  }
}

NormalEquations AccumulateNormalEquations(const LinearRows& rows, int threads) {
  NormalEquations all;
  AccumulateNormalEquations(rows, {}, threads, &all, nullptr);
  return all;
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
  const int64_t s = rows.num_samples();
  const int p = rows.num_parameters();
  CHECK_EQ(w.size(), p);
  const int count = static_cast<int>(std::max<int64_t>(
      1, std::min<int64_t>(ResolveThreadCount(threads), s / 256)));
  std::vector<double> sums(count, 0.0);
  auto work = [&](int t) {
    const int64_t begin = s * t / count;
    const int64_t end = s * (t + 1) / count;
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
  std::vector<std::thread> workers;
  for (int t = 0; t + 1 < count; ++t) workers.emplace_back(work, t);
  work(count - 1);
  for (std::thread& w2 : workers) w2.join();
  double total = 0.0;
  for (double v : sums) total += v;
  return total;
}

}  // namespace nullspace
