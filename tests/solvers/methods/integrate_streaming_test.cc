// The streamed integrate fit (solvers/methods/integrate_streaming.h): on a file
// no larger than its reservoir it must give the in-memory normal-equations fit
// to rounding, however the chunks cut the trajectories; a trajectory split
// by another is one error naming its line.
#include <gtest/gtest.h>

#include <string>

#include "solvers/methods/integrate_solver.h"
#include "tests/potential/synthetic_data.h"
#include "tests/test_util.h"
#include <nullspace/base/error.h>
#include <nullspace/datasets/dataset.h>
#include <nullspace/models/rbf_potential.h>
#include <nullspace/solvers/methods/integrate_streaming.h>
#include <nullspace/solvers/streaming_solve.h>

namespace nullspace {

using internal::FitIntegrate;
using internal::RbfFitOptions;

namespace {

ProblemSpec IntegrateSpec(const std::string& data) {
  ProblemSpec spec;
  spec.path = "problem.yaml";
  spec.data = data;
  spec.method = Method::kIntegrate;
  spec.model.centres = 40;
  spec.solver.threads = 2;
  spec.solver.linear_solver = LinearSolverKind::kNormalEquations;
  return spec;
}

Dataset Trajectories(int count, int steps, unsigned seed) {
  test::TrajectoryOptions options;
  options.trajectories = count;
  options.steps = steps;
  options.seed = seed;
  return test::MakeTrajectoryData(test::QuadraticPotential, options);
}

TEST(IntegrateStreamingTest, EqualsInMemoryFitWhateverTheChunks) {
  Dataset data = Trajectories(60, 37, 4);
  // One trajectory of a single sample (left out by both).
  data.traj[36] = 1000;
  const std::string path = test::TempDir() + "/integrate_stream.csv";
  WriteDataset(path, data);
  // A fixed ridge: the searched one (~1e-17, noise-free data) leaves the
  // system so ill-conditioned that two summation orders differ by 1e-5.
  ProblemSpec spec = IntegrateSpec(path);
  spec.model.regularization = 1e-8;
  const Dataset read = ReadDataset(path, {});
  const SolveResult whole = FitIntegrate(spec, read, RbfFitOptions());
  const auto& b = static_cast<const RbfPotential&>(*whole.model.model);
  for (int64_t chunk : {int64_t{50}, int64_t{37}, int64_t{1000}}) {
    StreamingOptions options;
    options.chunk_rows = chunk;  // cuts trajectories (37 steps each)
    const SolveResult streamed = SolveIntegrateStreaming(spec, options);
    const auto& a = static_cast<const RbfPotential&>(*streamed.model.model);
    ASSERT_EQ(a.basis().centres(), b.basis().centres());
    ASSERT_EQ(a.basis().width(), b.basis().width());
    EXPECT_LT((a.weights() - b.weights()).cwiseAbs().maxCoeff() /
                  b.weights().cwiseAbs().maxCoeff(),
              1e-8)
        << "chunk " << chunk << "\n"
        << streamed.report << whole.report;
    EXPECT_EQ(streamed.model.training["trajectories"], 61);
    EXPECT_EQ(streamed.model.training["trajectories_left_out"], 1);
    EXPECT_EQ(streamed.model.training["rows"], whole.model.training["rows"]);
    EXPECT_EQ(streamed.model.training["path"], "streaming_normal_equations");
  }
}

TEST(IntegrateStreamingTest, ReservoirOfWholeTrajectories) {
  const Dataset data = Trajectories(80, 25, 6);
  const std::string path = test::TempDir() + "/integrate_stream_big.csv";
  WriteDataset(path, data);
  StreamingOptions options;
  options.chunk_rows = 300;
  options.reservoir = 500;  // 20 of the 80 trajectories
  const SolveResult streamed =
      SolveIntegrateStreaming(IntegrateSpec(path), options);
  EXPECT_EQ(streamed.model.training["reservoir"], 500);
  EXPECT_EQ(streamed.model.training["rows"], 2000);
  // The quadratic potential's gradient is recovered.
  const Dataset test = Trajectories(20, 10, 9);
  const auto& model = static_cast<const RbfPotential&>(*streamed.model.model);
  double error = 0.0, variance = 0.0;
  const Eigen::RowVectorXd mean = test.a.colwise().mean();
  VectorXd gradient(test.dim);
  for (int64_t n = 0; n < test.size(); ++n) {
    model.Evaluate(test.x.row(n).data(), gradient.data());
    error += (gradient.transpose() - test.a.row(n)).squaredNorm();
    variance += (test.a.row(n) - mean).squaredNorm();
  }
  EXPECT_LT(error / variance, 1e-2) << streamed.report;
}

TEST(IntegrateStreamingTest, TrajectoryResumedAfterAnotherNamesItsLine) {
  Dataset data = Trajectories(6, 20, 2);
  for (int i = 100; i < 110; ++i) data.traj[i] = 0;  // trajectory 0 again
  const std::string path = test::TempDir() + "/integrate_stream_bad.csv";
  WriteDataset(path, data);
  StreamingOptions options;
  options.chunk_rows = 30;
  try {
    SolveIntegrateStreaming(IntegrateSpec(path), options);
    FAIL() << "no error";
  } catch (const InputError& e) {
    // Row 100 is on line 102 (header on line 1).
    EXPECT_NE(std::string(e.what()).find("integrate_stream_bad.csv:102"),
              std::string::npos)
        << e.what();
  }
}

}  // namespace
}  // namespace nullspace
