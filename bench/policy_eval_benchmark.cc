// One evaluation of a learnt policy, as a controller calls it: ns per call of
// RbfPotential::Evaluate (a = ∇φ), RbfPotential::Potential and
// RbfPolicy::Evaluate for D = 3, 7 and K = 100, 1000 centres, next to two
// baselines measured in the same run on the same machine:
//   BM_MultiplyAdd  K·D multiply-adds in a plain loop (the arithmetic floor
//                   of touching every centre coordinate once)
//   BM_Exp          K calls of std::exp (one per basis function)
// After the normal Google Benchmark table it prints each evaluation's time
// as a ratio to both baselines with the same D and K, so the numbers carry
// over between machines.
//
//   ./build/policy_eval_benchmark [--benchmark_min_time=0.2]
#include <benchmark/benchmark.h>

#include <cmath>
#include <cstdio>
#include <map>
#include <string>
#include <vector>

#include <nullspace/models/rbf_policy.h>
#include <nullspace/models/rbf_potential.h>

namespace nullspace {
namespace {

RowMatrix Centres(int k, int dim) {
  RowMatrix centres(k, dim);
  for (int i = 0; i < k; ++i) {
    for (int d = 0; d < dim; ++d) {
      centres(i, d) = std::sin(1.3 * i + 0.7 * d);  // spread over [-1, 1]^D
    }
  }
  return centres;
}

// A state near the centres, so the exponentials neither all underflow nor
// all equal 1.
std::vector<double> State(int dim) {
  std::vector<double> x(dim);
  for (int d = 0; d < dim; ++d) x[d] = 0.1 * d - 0.2;
  return x;
}

// One a = model(x) per iteration, at a fixed state.
template <typename Model>
void EvaluateLoop(const Model& model, int dim, benchmark::State* state) {
  std::vector<double> x = State(dim), a(dim);
  for (auto _ : *state) {
    benchmark::DoNotOptimize(x.data());
    model.Evaluate(x.data(), a.data());
    benchmark::DoNotOptimize(a.data());
    benchmark::ClobberMemory();
  }
}

void BM_RbfPotentialEvaluate(benchmark::State& state) {
  const int dim = static_cast<int>(state.range(0));
  const int k = static_cast<int>(state.range(1));
  const RbfPotential model(GaussianRbf(Centres(k, dim), 0.5),
                           VectorXd::LinSpaced(k, -1.0, 1.0));
  EvaluateLoop(model, dim, &state);
}

void BM_RbfPotentialPotential(benchmark::State& state) {
  const int dim = static_cast<int>(state.range(0));
  const int k = static_cast<int>(state.range(1));
  const RbfPotential model(GaussianRbf(Centres(k, dim), 0.5),
                           VectorXd::LinSpaced(k, -1.0, 1.0));
  std::vector<double> x = State(dim);
  for (auto _ : state) {
    benchmark::DoNotOptimize(x.data());
    double phi = model.Potential(x.data());
    benchmark::DoNotOptimize(phi);
  }
}

void BM_RbfPolicyEvaluate(benchmark::State& state) {
  const int dim = static_cast<int>(state.range(0));
  const int k = static_cast<int>(state.range(1));
  const RbfPolicy model(GaussianRbf(Centres(k, dim), 0.5),
                        RowMatrix::Constant(k, dim, 0.25), /*normalised=*/true);
  EvaluateLoop(model, dim, &state);
}

// Baseline: Σ_k Σ_d c_kd x_d, K·D multiply-adds over the same K×D array.
void BM_MultiplyAdd(benchmark::State& state) {
  const int dim = static_cast<int>(state.range(0));
  const int k = static_cast<int>(state.range(1));
  const RowMatrix centres = Centres(k, dim);
  std::vector<double> x = State(dim);
  for (auto _ : state) {
    benchmark::DoNotOptimize(x.data());
    double sum = 0.0;
    const double* c = centres.data();
    for (int i = 0; i < k; ++i) {
      for (int d = 0; d < dim; ++d) sum += c[i * dim + d] * x[d];
    }
    benchmark::DoNotOptimize(sum);
  }
}

// Baseline: K calls of std::exp on varying arguments.
void BM_Exp(benchmark::State& state) {
  const int k = static_cast<int>(state.range(1));
  std::vector<double> arguments(k);
  for (int i = 0; i < k; ++i) arguments[i] = -0.01 * i;
  for (auto _ : state) {
    benchmark::DoNotOptimize(arguments.data());
    double sum = 0.0;
    for (int i = 0; i < k; ++i) sum += std::exp(arguments[i]);
    benchmark::DoNotOptimize(sum);
  }
}

void Sizes(benchmark::internal::Benchmark* b) {
  for (int dim : {3, 7}) {
    for (int k : {100, 1000}) b->Args({dim, k});
  }
  b->ArgNames({"D", "K"})->Unit(benchmark::kNanosecond);
}

BENCHMARK(BM_RbfPotentialEvaluate)->Apply(Sizes);
BENCHMARK(BM_RbfPotentialPotential)->Apply(Sizes);
BENCHMARK(BM_RbfPolicyEvaluate)->Apply(Sizes);
BENCHMARK(BM_MultiplyAdd)->Apply(Sizes);
BENCHMARK(BM_Exp)->Apply(Sizes);

// The console table, plus the ns per call of every run kept for the ratios.
class RatioReporter : public benchmark::ConsoleReporter {
 public:
  void ReportRuns(const std::vector<Run>& runs) override {
    ConsoleReporter::ReportRuns(runs);
    for (const Run& run : runs) {
      if (run.run_type != Run::RT_Iteration || run.error_occurred) continue;
      // "BM_Name/D:3/K:100" → function and "D:3/K:100".
      const std::string name = run.benchmark_name();
      const size_t slash = name.find('/');
      ns_[name.substr(slash + 1)][name.substr(0, slash)] =
          run.GetAdjustedCPUTime();
    }
  }

  void PrintRatios() const {
    std::printf("\nns per call and ratio to the baselines of the same size\n");
    std::printf("%-12s %-26s %10s %12s %10s\n", "size", "evaluation", "ns",
                "/ mul-adds", "/ exps");
    for (const auto& [size, times] : ns_) {
      const auto madd = times.find("BM_MultiplyAdd");
      const auto exps = times.find("BM_Exp");
      if (madd == times.end() || exps == times.end()) continue;
      for (const auto& [function, ns] : times) {
        if (function == "BM_MultiplyAdd" || function == "BM_Exp") continue;
        std::printf("%-12s %-26s %10.1f %12.2f %10.2f\n", size.c_str(),
                    function.c_str() + 3, ns, ns / madd->second,
                    ns / exps->second);
      }
      std::printf("%-12s %-26s %10.1f\n", size.c_str(), "(K·D multiply-adds)",
                  madd->second);
      std::printf("%-12s %-26s %10.1f\n", size.c_str(), "(K exp calls)",
                  exps->second);
    }
  }

 private:
  std::map<std::string, std::map<std::string, double>> ns_;
};

}  // namespace
}  // namespace nullspace

int main(int argc, char** argv) {
  benchmark::Initialize(&argc, argv);
  if (benchmark::ReportUnrecognizedArguments(argc, argv)) return 1;
  nullspace::RatioReporter reporter;
  benchmark::RunSpecifiedBenchmarks(&reporter);
  reporter.PrintRatios();
  benchmark::Shutdown();
  return 0;
}
