// The limits of this machine that the normal-equations accumulation is
// measured against (docs/performance.md, "Where the time goes"):
//
//   BM_FmaPeak      16 independent chains of AVX-512 fused multiply-adds
//                   in registers, one thread: the core's peak flop rate
//                   (skipped without AVX-512)
//   BM_Dgemm        OpenBLAS dgemm, n × n × n, one thread: what a tuned
//                   BLAS reaches of it
//   BM_SyrkBlas     OpenBLAS dsyrk (AddLowerGramBlas, solvers/linalg/blas.h,
//   one
//                   thread) on a block of `rows` rows × `cols` columns, as
//                   the accumulators call it
//   BM_SyrkKernel   the same by the AVX-512 kernel
//                   (solvers/linalg/lower_gram_kernel.h), skipped without
//                   AVX-512
//   BM_BlockBlas    a block's share of the normal equations, AᵀA and Aᵀy,
//                   by dsyrk and dgemv
//   BM_BlockKernel  the same by the kernel (Aᵀy summed while packing)
//   BM_Copy         a stream-like copy of 256 MiB (read + write): the
//                   memory-bandwidth limit of one thread
//
// Flop rates are reported as "flops" (per second of CPU time), bandwidth
// as "bytes_per_second". Run with --benchmark_counters_tabular=true; pass
// --benchmark_filter=Dgemm etc. for one of them.
#include <benchmark/benchmark.h>

#if defined(__x86_64__)
#include <immintrin.h>
#endif

#include <cstring>
#include <random>
#include <vector>

#include "solvers/linalg/blas.h"
#include "solvers/linalg/lower_gram_kernel.h"

extern "C" void cblas_dgemm(int order, int trans_a, int trans_b, int m, int n,
                            int k, double alpha, const double* a, int lda,
                            const double* b, int ldb, double beta, double* c,
                            int ldc);

namespace nullspace {

using internal::AddLowerGramAvx512;
using internal::AddLowerGramBlas;
using internal::AddNormalEquationsAvx512;
using internal::AddTransposeTimes;
using internal::LowerGramKernelAvailable;
using internal::SingleThreadedBlas;

namespace {

std::vector<double> RandomValues(size_t count) {
  std::mt19937_64 rng(1);
  std::normal_distribution<double> normal;
  std::vector<double> v(count);
  for (double& x : v) x = normal(rng);
  return v;
}

#if defined(__x86_64__)
// 16 chains of 8-wide FMAs, each dependent on itself only: enough in flight
// to cover the FMA latency on both FMA ports.
__attribute__((target("avx512f"), noinline)) double FmaChains(int64_t steps) {
  __m512d chain[16];
  for (int i = 0; i < 16; ++i) chain[i] = _mm512_set1_pd(i);
  const __m512d scale = _mm512_set1_pd(1.0 - 1e-9);
  const __m512d shift = _mm512_set1_pd(1e-9);
  for (int64_t s = 0; s < steps; ++s) {
    // Unrolled by hand: an array of vectors is kept in registers only when
    // every index is a constant.
#define NULLSPACE_FMA(i) chain[i] = _mm512_fmadd_pd(chain[i], scale, shift);
    NULLSPACE_FMA(0)
    NULLSPACE_FMA(1)
    NULLSPACE_FMA(2)
    NULLSPACE_FMA(3)
    NULLSPACE_FMA(4) NULLSPACE_FMA(5) NULLSPACE_FMA(6) NULLSPACE_FMA(7)
        NULLSPACE_FMA(8) NULLSPACE_FMA(9) NULLSPACE_FMA(10) NULLSPACE_FMA(11)
            NULLSPACE_FMA(12) NULLSPACE_FMA(13) NULLSPACE_FMA(14)
                NULLSPACE_FMA(15)
#undef NULLSPACE_FMA
  }
  __m512d sum = chain[0];
  for (int i = 1; i < 16; ++i) sum = _mm512_add_pd(sum, chain[i]);
  // Not _mm512_reduce_add_pd: GCC 12 warns inside it (an _mm256_undefined_pd
  // it reads as uninitialised), an error under NULLSPACE_WERROR.
  alignas(64) double lanes[8];
  _mm512_store_pd(lanes, sum);
  double total = 0.0;
  for (const double lane : lanes) total += lane;
  return total;
}
#endif

void BM_FmaPeak(benchmark::State& state) {
#if defined(__x86_64__)
  if (!LowerGramKernelAvailable()) {
    state.SkipWithError("no AVX-512 on this CPU");
    return;
  }
  int64_t steps = 1 << 20;
  for (auto _ : state) {
    benchmark::DoNotOptimize(steps);  // opaque: the call is not hoisted
    benchmark::DoNotOptimize(FmaChains(steps));
  }
  // 16 chains × 8 lanes × 2 flops per step.
  state.counters["flops"] = benchmark::Counter(
      256.0 * steps * state.iterations(), benchmark::Counter::kIsRate);
#else
  state.SkipWithError("x86-64 only");
#endif
}
BENCHMARK(BM_FmaPeak);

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

// One block's share of the normal equations, C += AᵀA (lower) and, when
// `with_rhs`, b += Aᵀy, as the accumulators call it.
using BlockUpdate = void (*)(const double* a, int rows, int cols,
                             const double* y, double* c, double* b);

void MeasureBlock(benchmark::State& state, BlockUpdate update, bool with_rhs,
                  bool needs_kernel) {
  if (needs_kernel && !LowerGramKernelAvailable()) {
    state.SkipWithError("no AVX-512 on this CPU");
    return;
  }
  const SingleThreadedBlas single_threaded;
  const int rows = static_cast<int>(state.range(0));
  const int cols = static_cast<int>(state.range(1));
  const std::vector<double> a = RandomValues(static_cast<size_t>(rows) * cols);
  const std::vector<double> y = RandomValues(static_cast<size_t>(rows));
  std::vector<double> c(static_cast<size_t>(cols) * cols, 0.0);
  std::vector<double> b(cols, 0.0);
  for (auto _ : state) {
    update(a.data(), rows, cols, y.data(), c.data(), b.data());
    benchmark::ClobberMemory();
  }
  // The lower triangle with the diagonal: rows · cols(cols+1)/2 FMAs, and
  // rows · cols for Aᵀy.
  state.counters["flops"] =
      benchmark::Counter(static_cast<double>(rows) * cols *
                             (cols + (with_rhs ? 3 : 1)) * state.iterations(),
                         benchmark::Counter::kIsRate);
}

void BM_SyrkBlas(benchmark::State& state) {
  MeasureBlock(
      state,
      [](const double* a, int rows, int cols, const double*, double* c,
         double*) { AddLowerGramBlas(a, rows, cols, cols, c, cols); },
      false, false);
}

void BM_SyrkKernel(benchmark::State& state) {
  MeasureBlock(
      state,
      [](const double* a, int rows, int cols, const double*, double* c,
         double*) { AddLowerGramAvx512(a, rows, cols, cols, c, cols); },
      false, true);
}

void BM_BlockBlas(benchmark::State& state) {
  MeasureBlock(
      state,
      [](const double* a, int rows, int cols, const double* y, double* c,
         double* b) {
        AddLowerGramBlas(a, rows, cols, cols, c, cols);
        AddTransposeTimes(a, rows, cols, cols, y, b);
      },
      true, false);
}

void BM_BlockKernel(benchmark::State& state) {
  MeasureBlock(
      state,
      [](const double* a, int rows, int cols, const double* y, double* c,
         double* b) {
        AddNormalEquationsAvx512(a, rows, cols, cols, y, c, cols, b);
      },
      true, true);
}

// Rows per call as the accumulators use them (512), and weights around the
// kernel's limit (kMaxKernelWeights).
void SyrkShapes(benchmark::internal::Benchmark* b) {
  for (int rows : {128, 512, 1024, 2048, 8192}) b->Args({rows, 200});
  for (int cols : {50, 100, 320, 400, 600, 1000, 1500, 2000})
    b->Args({512, cols});
}
BENCHMARK(BM_SyrkBlas)->Apply(SyrkShapes);
BENCHMARK(BM_SyrkKernel)->Apply(SyrkShapes);
BENCHMARK(BM_BlockBlas)->Args({512, 200})->Args({512, 50});
BENCHMARK(BM_BlockKernel)->Args({512, 200})->Args({512, 50});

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
