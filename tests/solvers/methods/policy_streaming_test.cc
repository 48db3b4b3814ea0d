// The streamed policy fit (solvers/methods/policy_streaming.h) against the
// in-memory one: on a file no larger than the reservoir both fit the same
// residuals with the same centres, width and ridge, so their weights must agree
// to rounding however the file is cut into chunks; a larger file is sampled.
#include <gtest/gtest.h>

#include <cmath>

#include "tests/policy/policy_test_data.h"
#include "tests/test_util.h"
#include <nullspace/base/error.h>
#include <nullspace/base/random.h>
#include <nullspace/datasets/dataset.h>
#include <nullspace/models/rbf_policy.h>
#include <nullspace/solvers/methods/policy_streaming.h>
#include <nullspace/solvers/solve.h>
#include <nullspace/solvers/streaming_solve.h>

namespace nullspace {
namespace {

// A non-conservative field in 3-D (a rotation plus a sink), observed through
// random rank-2 and rank-1 orthogonal null-space projections; samples 7 and
// 8 of every 50 have u = 0.
Dataset RotationData(int64_t samples, unsigned seed) {
  Random rng(seed);
  Dataset data;
  data.dim = 3;
  data.x.resize(samples, 3);
  data.u.resize(samples, 3);
  data.a.resize(samples, 3);
  data.projection.resize(samples, 9);
  for (int64_t n = 0; n < samples; ++n) {
    for (int d = 0; d < 3; ++d) data.x(n, d) = rng.Uniform(-1.0, 1.0);
    const Eigen::Vector3d x = data.x.row(n).transpose();
    const Eigen::Vector3d a(-x(1) - 0.3 * x(0), x(0) - 0.3 * x(1),
                            std::sin(2.0 * x(2)) + 0.2 * x(0) * x(1));
    MatrixXd projection =
        test::RandomProjection(3, 1 + static_cast<int>(n % 2), rng);
    if (n % 50 == 7 || n % 50 == 8) projection.setZero();
    data.a.row(n) = a.transpose();
    data.u.row(n) = (projection * a).transpose();
    data.projection.row(n) = Eigen::Map<const Eigen::Matrix<double, 1, 9>>(
        RowMatrix(projection).data());
  }
  return data;
}

ProblemSpec PolicySpec(const std::string& data, ProjectionMode projection) {
  ProblemSpec spec;
  spec.path = "problem.yaml";
  spec.data = data;
  spec.method = Method::kPolicy;
  spec.projection = projection;
  spec.model.centres = 30;
  spec.solver.threads = 2;
  spec.solver.linear_solver = LinearSolverKind::kNormalEquations;
  return spec;
}

const RbfPolicy& Policy(const SolveResult& result) {
  return static_cast<const RbfPolicy&>(*result.model.model);
}

TEST(PolicyStreamingTest, EqualsInMemoryFitKnownAndUnknown) {
  const std::string path = test::TempDir() + "/policy_stream.csv";
  WriteDataset(path, RotationData(3000, 3));
  for (ProjectionMode projection :
       {ProjectionMode::kKnown, ProjectionMode::kUnknown}) {
    // The searched ridge (~1e-16 on these noise-free data) leaves the
    // weights as ill-conditioned as the data allow: two summation orders
    // then differ far above 1e-8. A fixed ridge makes them comparable; the
    // width is still searched.
    ProblemSpec spec = PolicySpec(path, projection);
    spec.model.regularization = 1e-6;
    StreamingOptions options;
    options.chunk_rows = 211;  // many chunks, the last one short
    const SolveResult streamed = SolvePolicyStreaming(spec, options);
    const Dataset read = ReadDataset(path, {});
    const SolveResult whole = Solve(spec, read);  // in memory
    const RbfPolicy& a = Policy(streamed);
    const RbfPolicy& b = Policy(whole);
    ASSERT_EQ(a.basis().centres(), b.basis().centres());
    ASSERT_EQ(a.basis().width(), b.basis().width());
    ASSERT_EQ(streamed.model.hyperparameters["regularization"], 1e-6);
    const double difference =
        (a.weights() - b.weights()).cwiseAbs().maxCoeff() /
        b.weights().cwiseAbs().maxCoeff();
    EXPECT_LT(difference, 1e-8) << streamed.report << whole.report;
    EXPECT_EQ(streamed.model.training["path"], "streaming_normal_equations");
    EXPECT_EQ(streamed.model.training["samples"], 3000);
    EXPECT_EQ(streamed.model.training["zero_actions_left_out"],
              projection == ProjectionMode::kUnknown ? 120 : 0);
    EXPECT_EQ(streamed.model.method, nullspace::Method::kPolicy);
  }
}

TEST(PolicyStreamingTest, ReservoirSmallerThanTheFileStillRecoversThePolicy) {
  const std::string path = test::TempDir() + "/policy_stream_big.csv";
  const Dataset data = RotationData(6000, 5);
  WriteDataset(path, data);
  ProblemSpec spec = PolicySpec(path, ProjectionMode::kKnown);
  StreamingOptions options;
  options.chunk_rows = 1000;
  options.reservoir = 1500;  // centres and search on a quarter of the file
  const SolveResult streamed = SolvePolicyStreaming(spec, options);
  EXPECT_EQ(streamed.model.training["reservoir"], 1500);
  EXPECT_EQ(streamed.model.training["fitted_samples"], 6000);
  // nUPE on fresh states: the policy is recovered (an RBF of 30 centres on
  // a smooth field).
  const Dataset test = RotationData(2000, 11);
  double error = 0.0;
  Eigen::Vector3d mean = test.a.colwise().mean().transpose();
  double variance = 0.0;
  VectorXd predicted(3);
  for (int64_t n = 0; n < test.size(); ++n) {
    Policy(streamed).Evaluate(test.x.row(n).data(), predicted.data());
    error += (predicted - test.a.row(n).transpose()).squaredNorm();
    variance += (test.a.row(n).transpose() - mean).squaredNorm();
  }
  EXPECT_LT(error / variance, 1e-2) << streamed.report;
}

TEST(PolicyStreamingTest, LargePolicyFileIsStreamedByTheAutoRule) {
  const std::string path = test::TempDir() + "/policy_stream_rule.csv";
  WriteDataset(path, RotationData(200, 2));
  ProblemSpec spec = PolicySpec(path, ProjectionMode::kKnown);
  StreamingOptions options;
  options.min_bytes = 1;
  EXPECT_TRUE(ShouldStream(spec, options));
  spec.model.type = ModelType::kLocalLinear;
  EXPECT_FALSE(ShouldStream(spec, options));
  spec.model.type = ModelType::kRbf;
  spec.solver.loss = LossKind::kHuber;
  EXPECT_FALSE(ShouldStream(spec, options));
}

TEST(PolicyStreamingTest, BadRowNamesFileAndLine) {
  const std::string path =
      test::WriteTempFile("policy_stream_bad.csv",
                          "x1,x2,u1,u2\n0,0,1,0\n0.5,0.1,0,1\n1,nan,0,0\n");
  ProblemSpec spec = PolicySpec(path, ProjectionMode::kUnknown);
  try {
    SolvePolicyStreaming(spec);
    FAIL() << "no error";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("policy_stream_bad.csv:4"),
              std::string::npos)
        << e.what();
  }
}

}  // namespace
}  // namespace nullspace
