// N from a URDF robot (KDL Jacobian + rank-revealing N = I − J⁺J) for 10⁶
// samples of the 7-joint Panda with the hand constraint, against the
// planar three-link arm's closed-form Jacobian and the same N in the same
// run (target: under 2 s for the 10⁶ robot samples).
//
//   ./build/robot_projection_benchmark --benchmark_min_time=0.1
//
// Counters: wall seconds per 10⁶ samples (robot_s_per_1e6, planar_…,
// svd_…) and the process's CPU seconds (robot_cpu_s, …: what to compare on a
// shared machine); ratio = robot / planar CPU time (the planar arm on one
// thread; `threads:0` runs RobotProjector::Fill on all cores); svd_… is the
// same Fill with the old always-SVD factorization, and speedup_vs_svd =
// svd / robot CPU time.
#include <benchmark/benchmark.h>

#include <chrono>
#include <ctime>

#include <nullspace/base/random.h>
#include <nullspace/datasets/robot/robot_projector.h>
#include <nullspace/datasets/simulation/null_space_projection.h>
#include <nullspace/datasets/simulation/planar_arm.h>
#include <nullspace/datasets/simulation/task_constraint.h>

namespace nullspace {
namespace {

constexpr int64_t kSamples = 1000000;

std::string Urdf(const char* file) {
  return std::string(NULLSPACE_SOURCE_DIR) + "/datasets/robots/" + file;
}

Dataset RandomPandaStates(const RobotModel& robot, int64_t samples) {
  Random rng(1);
  Dataset data;
  data.path = "benchmark";
  data.dim = robot.dof();
  data.x.resize(samples, robot.dof());
  const Eigen::VectorXd lo = robot.LowerLimits(), hi = robot.UpperLimits();
  for (int64_t n = 0; n < samples; ++n) {
    data.x.row(n) = rng.UniformVector(lo, hi).transpose();
  }
  data.constraint.assign(static_cast<size_t>(samples), 0);
  return data;
}

// Wall-clock and CPU seconds (all threads of the process) of `work`: on a
// shared machine the CPU time is the one to compare.
struct Seconds {
  double wall = 0, cpu = 0;
};
template <typename Work>
Seconds Time(const Work& work) {
  const auto wall = std::chrono::steady_clock::now();
  const std::clock_t cpu = std::clock();
  work();
  return {std::chrono::duration<double>(std::chrono::steady_clock::now() - wall)
              .count(),
          static_cast<double>(std::clock() - cpu) / CLOCKS_PER_SEC};
}

// The planar arm's N (analytic Jacobian) at `samples` states.
Seconds PlanarSeconds(int64_t samples) {
  const PlanarArm arm({1.0, 1.0, 1.0});
  Random rng(2);
  RowMatrix x(samples, 3);
  for (int64_t n = 0; n < samples; ++n) {
    x.row(n) = rng.NormalVector(3).transpose();
  }
  RowMatrix out(samples, 9);
  const Seconds seconds = Time([&] {
    NullSpaceProjection projector;
    ArmPose pose;
    Eigen::MatrixXd j(2, 3);
    for (int64_t n = 0; n < samples; ++n) {
      arm.Compute(x.row(n).transpose(), &pose);
      arm.PositionJacobian(pose, arm.Hand(), &j);
      projector.Compute(j);
      Eigen::Map<RowMatrix>(out.row(n).data(), 3, 3) = projector.projection();
    }
  });
  benchmark::DoNotOptimize(out.data());
  return seconds;
}

void BM_RobotProjection(benchmark::State& state) {
  const int threads = static_cast<int>(state.range(0));
  const RobotProjector projector({Urdf("panda.urdf"), "", ""}, {"hand"},
                                 "benchmark");
  Dataset data = RandomPandaStates(projector.robot(), kSamples);
  // The output touched before any timing (its first-touch page faults,
  // ~0.4 GB, would otherwise count against whichever path runs first).
  data.projection.setZero(kSamples, 49);
  // The old path in the same run: N by the SVD at every sample.
  RobotProjector svd_projector = projector;
  svd_projector.set_factorization(NullSpaceProjection::Factorization::kSvd);
  const Seconds svd = Time([&] { svd_projector.Fill(&data, threads); });
  benchmark::DoNotOptimize(data.projection.data());
  Seconds robot;
  int runs = 0;
  for (auto _ : state) {
    const Seconds run = Time([&] { projector.Fill(&data, threads); });
    robot.wall += run.wall;
    robot.cpu += run.cpu;
    ++runs;
    benchmark::DoNotOptimize(data.projection.data());
  }
  robot.wall /= runs;
  robot.cpu /= runs;
  const Seconds planar = PlanarSeconds(kSamples);
  state.counters["robot_s_per_1e6"] = robot.wall;
  state.counters["robot_cpu_s"] = robot.cpu;
  state.counters["planar_s_per_1e6"] = planar.wall;
  state.counters["planar_cpu_s"] = planar.cpu;
  state.counters["ratio"] = robot.cpu / planar.cpu;
  state.counters["svd_s_per_1e6"] = svd.wall;
  state.counters["svd_cpu_s"] = svd.cpu;
  state.counters["speedup_vs_svd"] = svd.cpu / robot.cpu;
  state.SetItemsProcessed(state.iterations() * kSamples);
}
BENCHMARK(BM_RobotProjection)
    ->ArgName("threads")
    ->Arg(1)
    ->Arg(0)
    ->Unit(benchmark::kMillisecond)
    ->Iterations(1);

}  // namespace
}  // namespace nullspace

BENCHMARK_MAIN();
