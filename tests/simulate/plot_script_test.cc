// scripts/plot.py on a small experiment laid out as scripts/seed_experiment.sh
// lays it out: every figure is written as a PNG. Skipped when no python3 with
// numpy and matplotlib is installed (scripts/setup.sh installs them).
#include <gtest/gtest.h>

#include <cstdlib>
#include <string>

#include "tests/test_util.h"
#include <nullspace/models/model_file.h>
#include <nullspace/models/rbf_potential.h>

namespace nullspace {
namespace {

using test::RunApp;

// A python3 that has numpy and matplotlib, or "" (looked up once).
std::string FindPlottingPython() {
  for (const char* python : {"python3", "/usr/bin/python3"}) {
    const std::string command = std::string(python) +
                                " -c 'import matplotlib, numpy' > /dev/null "
                                "2>&1";
    if (std::system(command.c_str()) == 0) return python;
  }
  return "";
}

const std::string& PlottingPython() {
  static const std::string python = FindPlottingPython();
  return python;
}

TEST(PlotScript, DrawsEveryFigureOfAnExperiment) {
  const std::string python = PlottingPython();
  if (python.empty()) GTEST_SKIP() << "no python3 with numpy and matplotlib";
  const std::string root = test::TempDir() + "/plot_experiment";
  const std::string dir = root + "/quadratic";
  ASSERT_EQ(std::system(("mkdir -p " + dir).c_str()), 0);
  // A hand-made potential with its maximum near the quadratic's.
  RowMatrix centres(2, 3);
  centres << 0.5, 0.5, 0.5, 1.5, 0.0, 0.5;
  VectorXd weights(2);
  weights << 1.0, 0.2;
  ModelFile file;
  file.method = nullspace::Method::kPotential;
  file.projection = nullspace::ProjectionMode::kKnown;
  file.model =
      std::make_shared<RbfPotential>(GaussianRbf(centres, 0.8), weights);
  WriteModelFile(dir + "/model.json", file);
  for (const std::string& command :
       {"generate seed --potential quadratic --trajectories 8 --output " + dir +
            "/train.csv",
        "predict --model " + dir + "/model.json --input " + dir +
            "/train.csv --output " + dir + "/train_predicted.csv",
        "simulate --model " + dir + "/model.json --output " + dir +
            "/sim --grid_points 15"}) {
    const test::AppResult result = RunApp(command);
    ASSERT_EQ(result.status, 0) << command << ": " << result.err;
    if (command.rfind("simulate", 0) == 0) {
      test::WriteTempFile("plot_experiment/quadratic/simulate.txt", result.out);
    }
  }
  test::WriteTempFile("plot_experiment/quadratic/evaluate.txt",
                      "samples 320\nnUPE 1e-2\nnCPE 2e-2\n"
                      "potential_error 3e-2\n");
  const std::string command = python + " " + NULLSPACE_SOURCE_DIR +
                              "/scripts/plot.py " + root + " --dpi 40 > " +
                              root + "/plot.log 2>&1";
  ASSERT_EQ(std::system(command.c_str()), 0)
      << test::ReadFile(root + "/plot.log");
  for (const char* name : {"figure3", "potential_quadratic", "policy_quadratic",
                           "timelapse_quadratic", "errors"}) {
    const std::string png = root + "/figures/" + name + ".png";
    ASSERT_TRUE(test::FileExists(png)) << png;
    EXPECT_EQ(test::ReadFile(png).substr(1, 3), "PNG") << png;
  }
}

TEST(PlotScript, MissingExperimentIsAnError) {
  const std::string python = PlottingPython();
  if (python.empty()) GTEST_SKIP() << "no python3 with numpy and matplotlib";
  const std::string root = test::TempDir() + "/plot_empty";
  ASSERT_EQ(std::system(("mkdir -p " + root).c_str()), 0);
  const std::string command = python + " " + NULLSPACE_SOURCE_DIR +
                              "/scripts/plot.py " + root + " > " + root +
                              "/plot.log 2>&1";
  EXPECT_NE(std::system(command.c_str()), 0);
  EXPECT_NE(test::ReadFile(root + "/plot.log").find("error:"),
            std::string::npos);
}

// scripts/plot_model.py draws any model, with or without data: a policy
// model of the CCL toy with its data (true a under the learnt a) and a
// potential model of the seed arm (a 3-D potential sliced at x3).
//
// Writes DIR/train.csv with `generate`, solves `method` on it and plots the
// model (with the data when `with_data`); returns plot_model.py's status.
int SolveAndPlot(const std::string& python, const std::string& name,
                 const std::string& generate, const std::string& method,
                 bool with_data) {
  const std::string dir = test::TempDir() + "/" + name;
  EXPECT_EQ(std::system(("mkdir -p '" + dir + "'").c_str()), 0);
  EXPECT_EQ(RunApp("generate " + generate + " --output '" + dir + "/train.csv'")
                .status,
            0);
  test::WriteTempFile(name + "/problem.yaml",
                      "data: train.csv\nmethod: " + method +
                          "\noutput: model.json\nsolver:\n  threads: 1\n");
  EXPECT_EQ(RunApp("solve '" + dir + "/problem.yaml'").status, 0);
  const std::string command =
      "NULLSPACE=" + std::string(NULLSPACE_APP) + " " + python + " " +
      NULLSPACE_SOURCE_DIR + "/scripts/plot_model.py '" + dir +
      "/model.json' " + (with_data ? "'" + dir + "/train.csv' " : "") +
      "--units rad --dpi 40 --out '" + dir + "/plot.png' > /dev/null";
  return std::system(command.c_str());
}

TEST(PlotModel, DrawsPolicyAndPotentialModels) {
  const std::string python = PlottingPython();
  if (python.empty()) GTEST_SKIP() << "no python3 with numpy and matplotlib";
  EXPECT_EQ(SolveAndPlot(python, "plot_policy",
                         "toy --policy limit_cycle "
                         "--samples 150",
                         "policy", true),
            0);
  EXPECT_TRUE(test::FileExists(test::TempDir() + "/plot_policy/plot.png"));
  EXPECT_EQ(
      SolveAndPlot(python, "plot_potential", "seed --trajectories 6 --steps 20",
                   "potential", false),
      0);
  const std::string png =
      test::ReadFile(test::TempDir() + "/plot_potential/plot.png");
  EXPECT_EQ(png.substr(1, 3), "PNG");
}

}  // namespace
}  // namespace nullspace
