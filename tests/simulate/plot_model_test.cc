// scripts/plot_model.py draws any model, with or without data: a policy
// model of the CCL toy with its data (true a under the learnt a) and a
// potential model of the seed arm (a 3-D potential sliced at x3), both as
// PNG files. Skipped when no python3 with numpy and matplotlib is installed.
#include <gtest/gtest.h>

#include <cstdlib>
#include <string>

#include "tests/test_util.h"

namespace nullspace {
namespace {

using testing::RunApp;

std::string PlottingPython() {
  for (const char* python : {"python3", "/usr/bin/python3"}) {
    const std::string command = std::string(python) +
                                " -c 'import matplotlib, numpy' > /dev/null "
                                "2>&1";
    if (std::system(command.c_str()) == 0) return python;
  }
  return "";
}

// Writes DIR/train.csv with `generate`, solves `method` on it and plots the
// model (with the data when `with_data`); returns plot_model.py's status.
int SolveAndPlot(const std::string& python, const std::string& name,
                 const std::string& generate, const std::string& method,
                 bool with_data) {
  const std::string dir = testing::TempDir() + "/" + name;
  EXPECT_EQ(std::system(("mkdir -p '" + dir + "'").c_str()), 0);
  EXPECT_EQ(RunApp("generate " + generate + " --output '" + dir +
                   "/train.csv'")
                .status,
            0);
  testing::WriteTempFile(name + "/problem.yaml",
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
  EXPECT_EQ(SolveAndPlot(python, "plot_policy", "toy --policy limit_cycle "
                         "--samples 150", "policy", true),
            0);
  EXPECT_TRUE(testing::FileExists(testing::TempDir() +
                                  "/plot_policy/plot.png"));
  EXPECT_EQ(SolveAndPlot(python, "plot_potential",
                         "seed --trajectories 6 --steps 20", "potential",
                         false),
            0);
  const std::string png =
      testing::ReadFile(testing::TempDir() + "/plot_potential/plot.png");
  EXPECT_EQ(png.substr(1, 3), "PNG");
}

}  // namespace
}  // namespace nullspace
