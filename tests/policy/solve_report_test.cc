// What `nullspace solve` tells the user (issue 15, items 10, 11 and 18):
// the same warning for every method that assumes orthogonal projections,
// a good fit reported as one (no "FAILURE", no raw glog line), and counts
// named by what they count.
#include <gtest/gtest.h>

#include <cstdlib>
#include <nlohmann/json.hpp>
#include <regex>
#include <string>

#include "tests/reliability/reliability_util.h"
#include "tests/test_util.h"

namespace nullspace {
namespace {

using test::FreshDir;
using test::RunApp;

struct SolveRun {
  test::AppResult result;
  std::string model;
};

// Generates `generate_args` into a fresh folder and solves it with the
// problem-file lines `problem`. The report is on standard output, glog's
// lines would be on standard error: the tests look at both.
SolveRun GenerateAndSolve(const std::string& name,
                          const std::string& generate_args,
                          const std::string& problem) {
  const std::string dir = FreshDir(name);
  const test::AppResult generated =
      RunApp("generate " + generate_args + " --output '" + dir + "/train.csv'");
  EXPECT_EQ(generated.status, 0) << generated.err;
  SolveRun run;
  run.model = dir + "/model.json";
  const std::string spec =
      test::WriteTempFile(name + "/problem.yaml",
                          "data: train.csv\noutput: model.json\n" + problem);
  run.result = RunApp("solve '" + spec + "'");
  return run;
}

// A glog line: severity letter, MMDD, time, thread id, file:line].
bool HasGlogLine(const std::string& text) {
  static const std::regex glog("(^|\n)[IWEF][0-9]{8} [0-9:.]+ +[0-9]+ ");
  return std::regex_search(text, glog);
}

TEST(SolveReport, ObliqueProjectionsWarnForEveryUnknownProjectionMethod) {
  // Force-control data: N = I − W⁻¹Aᵀ(AW⁻¹Aᵀ)⁻¹A with W = M ≠ I is not
  // symmetric. potential warned; policy and euclid printed nothing.
  for (const char* method : {"potential", "policy", "euclid"}) {
    SCOPED_TRACE(method);
    const SolveRun run = GenerateAndSolve(
        std::string("oblique_") + method,
        "arm --control force --weighting osf --trajectories 8 --steps 15",
        std::string("method: ") + method +
            "\nprojection: unknown\nsolver:\n  threads: 1\n");
    ASSERT_EQ(run.result.status, 0) << run.result.err;
    EXPECT_NE((run.result.out + run.result.err)
                  .find("assumes orthogonal projections"),
              std::string::npos)
        << run.result.err;
    EXPECT_NE((run.result.out + run.result.err)
                  .find("WARNING: the data's N columns are not "
                        "symmetric"),
              std::string::npos)
        << run.result.err;
  }
}

TEST(SolveReport, OrthogonalProjectionsDoNotWarn) {
  const SolveRun run = GenerateAndSolve(
      "orthogonal_policy", "toy --policy linear --samples 200",
      "method: policy\nprojection: unknown\nsolver:\n  threads: 1\n");
  ASSERT_EQ(run.result.status, 0) << run.result.err;
  EXPECT_EQ((run.result.out + run.result.err).find("not symmetric"),
            std::string::npos)
      << run.result.err;
}

TEST(SolveReport, AGoodPolicyFitIsNotReportedAsAFailure) {
  // The toy limit cycle, known projection: the normal-equations solution is
  // exact and Ceres' refinement steps from it are all invalid (a nearly
  // singular system). Was: "ceres: FAILURE", three WARNING lines, a raw
  // "E… Terminating" glog line and "converged": false.
  const SolveRun run = GenerateAndSolve(
      "limit_cycle_known", "toy --policy limit_cycle",
      "method: policy\nprojection: known\nsolver:\n  threads: 2\n");
  ASSERT_EQ(run.result.status, 0) << run.result.err;
  const std::string err = run.result.out + run.result.err;
  EXPECT_FALSE(HasGlogLine(err)) << err;
  EXPECT_EQ(err.find("WARNING"), std::string::npos) << err;
  EXPECT_EQ(err.find("FAILURE"), std::string::npos) << err;
  EXPECT_EQ(err.find("loss was not applied"), std::string::npos) << err;
  const nlohmann::json model = nlohmann::json::parse(test::ReadFile(run.model));
  EXPECT_TRUE(model["training"]["converged"].get<bool>());
}

TEST(SolveReport, IntegrateCountsTrajectories) {
  // Was "10 folds (36 train / 4 held-out samples…)" for 40 trajectories.
  const SolveRun run =
      GenerateAndSolve("integrate_units", "seed --trajectories 20 --steps 20",
                       "method: integrate\nsolver:\n  threads: 1\n");
  ASSERT_EQ(run.result.status, 0) << run.result.err;
  EXPECT_NE((run.result.out + run.result.err)
                .find("held-out trajectories in the first"),
            std::string::npos)
      << run.result.err;
  EXPECT_EQ((run.result.out + run.result.err).find("1 threads"),
            std::string::npos);
}

TEST(SolveReport, WhiteningExplainsTheParameterCount) {
  // The RKHS penalty fits in the kernel's whitened directions: the report
  // says why there are fewer parameters than centres.
  const SolveRun run = GenerateAndSolve(
      "whitening", "seed --trajectories 20 --steps 20",
      "method: potential\nprojection: known\nmodel:\n  centres: 180\n"
      "solver:\n  threads: 1\n");
  ASSERT_EQ(run.result.status, 0) << run.result.err;
  const std::string err = run.result.out + run.result.err;
  if (err.find("penalty: RKHS") == std::string::npos) {
    GTEST_SKIP() << "the ridge penalty was chosen: " << err;
  }
  static const std::regex line(
      "whitening: the kernel matrix of the 180 centres has ([0-9]+) "
      "directions");
  std::smatch match;
  ASSERT_TRUE(std::regex_search(err, match, line)) << err;
  EXPECT_LE(std::stoi(match[1]), 180);
}

TEST(SolveReport, OneFoldOfFiveIsSaidSo) {
  // More than 400 parameters (a narrow width keeps all 450 whitened
  // directions): only the first of 5 folds is held out, and
  // the report says so (was "1 fold (…)" where the docs describe 5).
  const SolveRun run = GenerateAndSolve(
      "first_fold", "seed --trajectories 40 --steps 20",
      "method: potential\nprojection: known\nmodel:\n  centres: 450\n"
      "  width: 0.05\nsolver:\n  threads: 1\n");
  ASSERT_EQ(run.result.status, 0) << run.result.err;
  EXPECT_NE(
      (run.result.out + run.result.err).find("the first of 5 folds held out"),
      std::string::npos)
      << run.result.err;
  EXPECT_EQ((run.result.out + run.result.err).find("1 fold ("),
            std::string::npos);
}

// Progress lines (base/progress.h) on a terminal, nothing in a pipe: the
// solve runs once on a pseudo-terminal and once through a pipe.
TEST(SolveReport, ProgressOnATerminalOnly) {
  const SolveRun piped = GenerateAndSolve(
      "progress", "seed --trajectories 10 --steps 20",
      "method: potential\nprojection: known\nsolver:\n  threads: 1\n");
  ASSERT_EQ(piped.result.status, 0) << piped.result.err;
  EXPECT_EQ(piped.result.err.find('\r'), std::string::npos);
  EXPECT_EQ(piped.result.err.find("hyper-parameter search"), std::string::npos);
  // On a terminal (drawn from the start: NULLSPACE_PROGRESS_DELAY=0).
  const std::string problem = test::TempDir() + "/progress/problem.yaml";
  setenv("NULLSPACE_PROGRESS_DELAY", "0", 1);
  const test::AppResult tty = test::RunAppOnTerminal("solve '" + problem + "'");
  unsetenv("NULLSPACE_PROGRESS_DELAY");
  ASSERT_EQ(tty.status, 0) << tty.out;
  EXPECT_NE(tty.out.find("\rsolve: hyper-parameter search"), std::string::npos)
      << tty.out;
  EXPECT_NE(tty.out.find("\rsolve: Ceres fit  1 iterations"), std::string::npos)
      << tty.out;
}

}  // namespace
}  // namespace nullspace
