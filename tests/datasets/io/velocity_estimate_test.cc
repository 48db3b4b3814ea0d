// u: derivative: exact on quadratics for any spacing, known answers for the
// moving average, and the errors it promises.
#include <gtest/gtest.h>

#include "tests/test_util.h"
#include <nullspace/base/error.h>
#include <nullspace/base/random.h>
#include <nullspace/datasets/io/recording.h>
#include <nullspace/datasets/io/velocity_estimate.h>
#include <nullspace/problems/problem_file.h>

namespace nullspace {
namespace {

// Two trajectories of uneven times; x_d = c0 + c1 t + c2 t².
Dataset Quadratic(int samples, bool uneven) {
  Random rng(3);
  Dataset d;
  d.path = "quadratic.csv";
  d.dim = 2;
  d.x.resize(2 * samples, 2);
  d.t.resize(2 * samples);
  for (int traj = 0; traj < 2; ++traj) {
    double t = traj;
    for (int i = 0; i < samples; ++i) {
      const int n = traj * samples + i;
      d.traj.push_back(traj + 5);
      d.t(n) = t;
      d.x(n, 0) = 0.5 - 1.5 * t + 2.0 * t * t;
      d.x(n, 1) = -3.0 + 0.25 * t - 0.75 * t * t;
      t += uneven ? rng.Uniform(0.05, 0.3) : 0.1;
    }
  }
  return d;
}

TEST(VelocityEstimate, ExactOnQuadraticsForUnevenTimes) {
  for (const bool uneven : {false, true}) {
    const Dataset d = Quadratic(9, uneven);
    const RowMatrix v = EstimateVelocities(d);
    for (int64_t n = 0; n < d.size(); ++n) {
      EXPECT_NEAR(v(n, 0), -1.5 + 4.0 * d.t(n), 1e-11) << n;
      EXPECT_NEAR(v(n, 1), 0.25 - 1.5 * d.t(n), 1e-11) << n;
    }
  }
}

TEST(VelocityEstimate, TwoSamplesGiveTheirSlope) {
  Dataset d = Quadratic(2, true);
  const RowMatrix v = EstimateVelocities(d);
  for (int traj = 0; traj < 2; ++traj) {
    const double slope = (d.x(2 * traj + 1, 0) - d.x(2 * traj, 0)) /
                         (d.t(2 * traj + 1) - d.t(2 * traj));
    EXPECT_DOUBLE_EQ(v(2 * traj, 0), slope);
    EXPECT_DOUBLE_EQ(v(2 * traj + 1, 0), slope);
  }
}

TEST(VelocityEstimate, MovingAverageKnownAnswer) {
  // x = t² on t = 0, 1, …, 5: the estimates are 2t exactly; a window of 3
  // averages 2·{0,1}, 2·{0,1,2}, …, 2·{4,5}: 1, 2, 4, 6, 8, 9.
  Dataset d;
  d.path = "window.csv";
  d.dim = 1;
  d.x.resize(6, 1);
  d.t.resize(6);
  for (int i = 0; i < 6; ++i) {
    d.t(i) = i;
    d.x(i, 0) = i * i;
  }
  const RowMatrix v = EstimateVelocities(d, 3);
  const double expected[] = {1, 2, 4, 6, 8, 9};
  for (int i = 0; i < 6; ++i) EXPECT_NEAR(v(i, 0), expected[i], 1e-12) << i;
  // Alternating noise x = 1, −1, 1, … at t = i: the central estimates are 0
  // inside, the one-sided quadratics 1 − 4t + 2t² (start) and its mirror
  // (end) give −4 at both ends; a window of 5 then averages those.
  for (int i = 0; i < 6; ++i) d.x(i, 0) = i % 2 == 0 ? 1.0 : -1.0;
  const RowMatrix raw = EstimateVelocities(d, 1);
  EXPECT_NEAR(raw(0, 0), -4.0, 1e-12);
  EXPECT_NEAR(raw(5, 0), -4.0, 1e-12);
  for (int i = 1; i < 5; ++i) EXPECT_NEAR(raw(i, 0), 0.0, 1e-12) << i;
  const RowMatrix smooth = EstimateVelocities(d, 5);
  // Means over {0..2}, {0..3}, {0..4}, {1..5}, {2..5}, {3..5}.
  const double smoothed[] = {-4.0 / 3, -1.0, -0.8, -0.8, -1.0, -4.0 / 3};
  for (int i = 0; i < 6; ++i)
    EXPECT_NEAR(smooth(i, 0), smoothed[i], 1e-12) << i;
}

TEST(VelocityEstimate, BadTimesAndShortTrajectoriesAreErrors) {
  Dataset d = Quadratic(4, false);
  d.t(2) = d.t(1);
  try {
    EstimateVelocities(d);
    ADD_FAILURE();
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("quadratic.csv:4: 'u: derivative' "
                                         "needs increasing times"),
              std::string::npos)
        << e.what();
  }
  Dataset single = Quadratic(4, false);
  single.traj[3] = 9;  // a trajectory of one sample
  EXPECT_THROW(EstimateVelocities(single), InputError);
  Dataset back = Quadratic(4, false);
  back.traj = {1, 1, 2, 2, 1, 1, 3, 3};
  try {
    EstimateVelocities(back);
    ADD_FAILURE();
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("continues after another"),
              std::string::npos);
  }
}

TEST(VelocityEstimate, FromAProblemFileWithDtAndSmooth) {
  // Positions only, no time column: t = index × dt within each trajectory.
  const std::string data = test::WriteTempFile(
      "positions.csv",
      "traj,q1\n0,0\n0,0.01\n0,0.04\n0,0.09\n1,1\n1,1.02\n1,1.04\n");
  const std::string problem =
      test::WriteTempFile("derivative.yaml",
                          "data: positions.csv\nmethod: potential\n"
                          "columns: {x: q, u: derivative, dt: 0.1}\n");
  const ProblemSpec spec = ReadProblemFile(problem);
  const Dataset d =
      ReadRecording(spec.data, DatasetRequirements{.u = true}, spec.columns);
  ASSERT_TRUE(d.has_u());
  // Trajectory 0: x = t², u = 2t; trajectory 1: x = 1 + 0.2 t, u = 0.2.
  const double expected[] = {0, 0.2, 0.4, 0.6, 0.2, 0.2, 0.2};
  for (int i = 0; i < 7; ++i) EXPECT_NEAR(d.u(i, 0), expected[i], 1e-12) << i;
  EXPECT_DOUBLE_EQ(d.t(6), 0.2);
  // Without times or dt: an error naming the problem file's key.
  const std::string no_t =
      test::WriteTempFile("derivative_no_t.yaml",
                          "data: positions.csv\nmethod: potential\n"
                          "columns: {x: q, u: derivative}\n");
  const ProblemSpec bad = ReadProblemFile(no_t);
  try {
    ReadRecording(bad.data, DatasetRequirements{.u = true}, bad.columns);
    ADD_FAILURE();
  } catch (const InputError& e) {
    EXPECT_EQ(std::string(e.what()).rfind(no_t + ":3:", 0), 0u) << e.what();
    EXPECT_NE(std::string(e.what()).find("needs the sample times"),
              std::string::npos);
  }
}

}  // namespace
}  // namespace nullspace
