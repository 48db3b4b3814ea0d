// Speed of the simulators (datasets/), against baselines measured in the
// same run:
//
//   BM_Kinematics       forward kinematics + hand Jacobian of a 7-link arm
//                       (the least any arm simulator must do per sample)
//   BM_RmrcSevenLink    10⁶ samples of RMRC on a 7-link arm, switching
//                       constraints from {hand, wrist, elbow, none}
//   BM_WriteCsv         writing 10⁵ of those samples (73 columns) as CSV
//   BM_ForceSevenLink   force control (RK4, 5 substeps of 4 evaluations)
//   BM_Toy              the CCL toy
//
// Every benchmark reports samples/s ("items_per_second"). BM_RmrcSevenLink
// also measures both baselines in the same run (process CPU time, which is
// robust to other jobs sharing the machine) and reports the ratios
// per_sample_vs_kinematics and per_sample_vs_csv (docs/datasets.md).
//
//   ./build/generate_benchmark --benchmark_counters_tabular=true
#include <benchmark/benchmark.h>
#include <unistd.h>

#include <cstdio>
#include <ctime>
#include <string>

#include <nullspace/base/random.h>
#include <nullspace/datasets/dataset.h>
#include <nullspace/datasets/simulation/planar_arm.h>
#include <nullspace/datasets/simulation/policy.h>
#include <nullspace/datasets/simulation/presets.h>
#include <nullspace/datasets/simulation/rmrc_simulation.h>

namespace nullspace {
namespace {

GenerateSpec SevenLinkSpec(int trajectories, int steps, ControlKind control) {
  GenerateSpec spec;
  spec.link_lengths.assign(7, 0.5);
  spec.control = control;
  spec.policy.kind = PolicyKind::kSinusoidal;
  spec.rmrc.trajectories = trajectories;
  spec.rmrc.steps = steps;
  spec.rmrc.dt = 0.01;
  spec.rmrc.schedule.kind = ScheduleKind::kSwitching;
  spec.rmrc.schedule.constraints = {"hand", "wrist", "elbow", "none"};
  return spec;
}

// Forward kinematics and the hand Jacobian at `samples` random states.
double Kinematics(int64_t samples) {
  const PlanarArm arm(std::vector<double>(7, 0.5));
  Random rng(1);
  Eigen::VectorXd q(7);
  ArmPose pose;
  Eigen::MatrixXd jacobian(2, 7);
  double sum = 0;
  for (int64_t n = 0; n < samples; ++n) {
    for (int j = 0; j < 7; ++j) q[j] = rng.Uniform(-1.0, 1.0);
    arm.Compute(q, &pose);
    arm.PositionJacobian(pose, arm.Hand(), &jacobian);
    sum += jacobian(0, 0);
  }
  return sum;
}

double CpuSeconds() {
  return static_cast<double>(std::clock()) / CLOCKS_PER_SEC;
}

void BM_Kinematics(benchmark::State& state) {
  double sum = 0;
  for (auto _ : state) sum += Kinematics(state.range(0));
  benchmark::DoNotOptimize(sum);
  state.SetItemsProcessed(state.iterations() * state.range(0));
}
BENCHMARK(BM_Kinematics)->Arg(1000000)->Unit(benchmark::kMillisecond);

void BM_RmrcSevenLink(benchmark::State& state) {
  const int trajectories = static_cast<int>(state.range(0) / 1000);
  const GenerateSpec spec =
      SevenLinkSpec(trajectories, 1000, ControlKind::kRmrc);
  double generate = 0;
  Dataset data;
  for (auto _ : state) {
    const double start = CpuSeconds();
    data = GenerateFromSpec(spec);
    generate += CpuSeconds() - start;
    benchmark::DoNotOptimize(data.u.data());
  }
  // Baselines in the same run, per sample: kinematics alone, and writing
  // 10⁵ of the generated samples as CSV.
  double start = CpuSeconds();
  benchmark::DoNotOptimize(Kinematics(state.range(0)));
  const double kinematics = (CpuSeconds() - start) / state.range(0);
  std::vector<int64_t> rows(100000);
  for (size_t i = 0; i < rows.size(); ++i) rows[i] = static_cast<int64_t>(i);
  const Dataset part = data.Subset(rows);
  const std::string path =
      "/tmp/nullspace_generate_benchmark." + std::to_string(getpid()) + ".csv";
  start = CpuSeconds();
  WriteDataset(path, part);
  const double csv = (CpuSeconds() - start) / part.size();
  std::remove(path.c_str());
  const double per_sample =
      generate / (static_cast<double>(state.iterations()) * state.range(0));
  state.counters["us_per_sample"] = per_sample * 1e6;
  state.counters["per_sample_vs_kinematics"] = per_sample / kinematics;
  state.counters["per_sample_vs_csv"] = per_sample / csv;
  state.SetItemsProcessed(state.iterations() * state.range(0));
}
BENCHMARK(BM_RmrcSevenLink)->Arg(1000000)->Unit(benchmark::kMillisecond);

void BM_WriteCsv(benchmark::State& state) {
  const Dataset data = GenerateFromSpec(SevenLinkSpec(
      static_cast<int>(state.range(0) / 1000), 1000, ControlKind::kRmrc));
  const std::string path =
      "/tmp/nullspace_generate_benchmark." + std::to_string(getpid()) + ".csv";
  for (auto _ : state) WriteDataset(path, data);
  std::remove(path.c_str());
  state.SetItemsProcessed(state.iterations() * data.size());
}
BENCHMARK(BM_WriteCsv)->Arg(100000)->Unit(benchmark::kMillisecond);

void BM_ForceSevenLink(benchmark::State& state) {
  const GenerateSpec spec = SevenLinkSpec(
      static_cast<int>(state.range(0) / 100), 100, ControlKind::kForce);
  for (auto _ : state) {
    Dataset data = GenerateFromSpec(spec);
    benchmark::DoNotOptimize(data.u.data());
  }
  state.SetItemsProcessed(state.iterations() * state.range(0));
}
BENCHMARK(BM_ForceSevenLink)->Arg(10000)->Unit(benchmark::kMillisecond);

void BM_Toy(benchmark::State& state) {
  ToyOptions options;
  options.samples = static_cast<int>(state.range(0));
  for (auto _ : state) {
    Dataset data = GenerateToy(options);
    benchmark::DoNotOptimize(data.u.data());
  }
  state.SetItemsProcessed(state.iterations() * state.range(0));
}
BENCHMARK(BM_Toy)->Arg(100000)->Unit(benchmark::kMillisecond);

}  // namespace
}  // namespace nullspace

BENCHMARK_MAIN();
