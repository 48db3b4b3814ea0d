// N from a URDF robot (KDL Jacobian + rank-revealing N = I − J⁺J) for 10⁶
// samples of the 7-joint Panda with the hand constraint, against the
// planar three-link arm's closed-form Jacobian and the same N in the same
// run (target: under 2 s for the 10⁶ robot samples).
//
//   ./build/robot_projection_benchmark --benchmark_min_time=0.1
//
// Counters: seconds per 10⁶ samples, and ratio = robot time / planar time
// per sample (one thread each; `threads:0` runs RobotProjector::Fill on all
// cores).
#include <benchmark/benchmark.h>

#include <chrono>

#include "datasets/null_space_projection.h"
#include "datasets/planar_arm.h"
#include "datasets/random.h"
#include "datasets/robot/robot_projector.h"
#include "datasets/task_constraint.h"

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

// Seconds for the planar arm's N (analytic Jacobian) at `samples` states.
double PlanarSeconds(int64_t samples) {
  const PlanarArm arm({1.0, 1.0, 1.0});
  Random rng(2);
  RowMatrix x(samples, 3);
  for (int64_t n = 0; n < samples; ++n) {
    x.row(n) = rng.NormalVector(3).transpose();
  }
  RowMatrix out(samples, 9);
  const auto start = std::chrono::steady_clock::now();
  NullSpaceProjection projector;
  ArmPose pose;
  Eigen::MatrixXd j(2, 3);
  for (int64_t n = 0; n < samples; ++n) {
    arm.Compute(x.row(n).transpose(), &pose);
    arm.PositionJacobian(pose, arm.Hand(), &j);
    projector.Compute(j);
    Eigen::Map<RowMatrix>(out.row(n).data(), 3, 3) = projector.projection();
  }
  benchmark::DoNotOptimize(out.data());
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - start)
      .count();
}

void BM_RobotProjection(benchmark::State& state) {
  const int threads = static_cast<int>(state.range(0));
  const RobotProjector projector({Urdf("panda.urdf"), "", ""}, {"hand"},
                                 "benchmark");
  Dataset data = RandomPandaStates(projector.robot(), kSamples);
  double seconds = 0;
  int runs = 0;
  for (auto _ : state) {
    const auto start = std::chrono::steady_clock::now();
    projector.Fill(&data, threads);
    seconds +=
        std::chrono::duration<double>(std::chrono::steady_clock::now() - start)
            .count();
    ++runs;
    benchmark::DoNotOptimize(data.projection.data());
  }
  const double robot = seconds / runs;
  const double planar = PlanarSeconds(kSamples);
  state.counters["robot_s_per_1e6"] = robot;
  state.counters["planar_s_per_1e6"] = planar;
  state.counters["ratio"] = robot / planar;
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
