// The limits of this machine that the normal-equations accumulation is
// measured against (docs/performance.md, "Where the time goes"):
//
//   BM_Dgemm        OpenBLAS dgemm, n × n × n, one thread: the flop limit
//   BM_Syrk         AddLowerGram (solvers/blas.h: dsyrk, one thread) on a
//                   block of `rows` rows × 200 columns, as the accumulators
//                   call it
//   BM_Copy         a stream-like copy of 256 MiB (read + write): the
//                   memory-bandwidth limit of one thread
//
// Flop rates are reported as "flops" (per second of CPU time), bandwidth
// as "bytes_per_second". Run with --benchmark_counters_tabular=true; pass
// --benchmark_filter=Dgemm etc. for one of them.
#include <benchmark/benchmark.h>

#include <cstring>
#include <random>
#include <vector>

#include "solvers/blas.h"

extern "C" void cblas_dgemm(int order, int trans_a, int trans_b, int m, int n,
                            int k, double alpha, const double* a, int lda,
                            const double* b, int ldb, double beta, double* c,
                            int ldc);

namespace nullspace {
namespace {

std::vector<double> RandomValues(size_t count) {
  std::mt19937_64 rng(1);
  std::normal_distribution<double> normal;
  std::vector<double> v(count);
  for (double& x : v) x = normal(rng);
  return v;
}

void BM_Dgemm(benchmark::State& state) {
  const SingleThreadedBlas single_threaded;
  const int n = static_cast<int>(state.range(0));
  const std::vector<double> a = RandomValues(static_cast<size_t>(n) * n);
  const std::vector<double> b = RandomValues(static_cast<size_t>(n) * n);
  std::vector<double> c(static_cast<size_t>(n) * n, 0.0);
  for (auto _ : state) {
    cblas_dgemm(102, 111, 111, n, n, n, 1.0, a.data(), n, b.data(), n, 1.0,
                c.data(), n);
    benchmark::ClobberMemory();
  }
  state.counters["flops"] = benchmark::Counter(
      2.0 * n * n * static_cast<double>(n) * state.iterations(),
      benchmark::Counter::kIsRate);
}
BENCHMARK(BM_Dgemm)->Arg(1000)->Arg(2000);

void BM_Syrk(benchmark::State& state) {
  const SingleThreadedBlas single_threaded;
  const int rows = static_cast<int>(state.range(0));
  const int cols = static_cast<int>(state.range(1));
  const std::vector<double> a = RandomValues(static_cast<size_t>(rows) * cols);
  std::vector<double> c(static_cast<size_t>(cols) * cols, 0.0);
  for (auto _ : state) {
    AddLowerGram(a.data(), rows, cols, cols, c.data(), cols);
    benchmark::ClobberMemory();
  }
  // The lower triangle with the diagonal: rows · cols(cols+1)/2 FMAs.
  state.counters["flops"] = benchmark::Counter(
      static_cast<double>(rows) * cols * (cols + 1) * state.iterations(),
      benchmark::Counter::kIsRate);
}
BENCHMARK(BM_Syrk)
    ->Args({128, 200})
    ->Args({256, 200})
    ->Args({512, 200})
    ->Args({1024, 200})
    ->Args({2048, 200})
    ->Args({4096, 200})
    ->Args({8192, 200})
    ->Args({512, 1000})
    ->Args({512, 50});

void BM_Copy(benchmark::State& state) {
  const size_t count = size_t{32} << 20;  // 256 MiB of doubles
  std::vector<double> from = RandomValues(count);
  std::vector<double> to(count, 0.0);
  for (auto _ : state) {
    std::memcpy(to.data(), from.data(), count * sizeof(double));
    benchmark::ClobberMemory();
  }
  state.SetBytesProcessed(static_cast<int64_t>(2 * count * sizeof(double)) *
                          state.iterations());
}
BENCHMARK(BM_Copy);

}  // namespace
}  // namespace nullspace

BENCHMARK_MAIN();
