// The command line as a user meets it: help, unknown commands and flags,
// predict and evaluate on a saved model, the failure rule.
#include <gtest/gtest.h>

#include "tests/test_util.h"
#include <nullspace/datasets/io/csv.h>
#include <nullspace/models/model_file.h>
#include <nullspace/models/rbf_potential.h>

namespace nullspace {
namespace {

using test::RunApp;

TEST(App, HelpForEveryCommand) {
  test::AppResult result = RunApp("--help");
  EXPECT_EQ(result.status, 0);
  for (const char* command : {"solve", "predict", "evaluate", "generate"}) {
    EXPECT_NE(result.out.find(command), std::string::npos) << command;
    const test::AppResult help = RunApp(std::string(command) + " --help");
    EXPECT_EQ(help.status, 0) << command;
    EXPECT_NE(help.out.find(std::string("nullspace ") + command),
              std::string::npos)
        << help.out;
  }
}

TEST(App, UnknownCommandAndFlagAreOneErrorLine) {
  test::AppResult result = RunApp("fly");
  EXPECT_EQ(result.status, 1);
  EXPECT_EQ(result.err,
            "error: unknown command 'fly' (see nullspace --help)\n");
  result = RunApp("solve p.yaml --outptu m.json");
  EXPECT_EQ(result.status, 1);
  EXPECT_EQ(result.err.rfind("error: unknown flag '--outptu'", 0), 0u)
      << result.err;
  result = RunApp("evaluate --input x.csv");  // a flag of another command
  EXPECT_EQ(result.status, 1);
  EXPECT_EQ(result.err.rfind("error: unknown flag '--input'", 0), 0u)
      << result.err;
  result = RunApp("predict --model");
  EXPECT_EQ(result.status, 1);
  EXPECT_EQ(result.err, "error: flag '--model' needs a value\n");
  result = RunApp("");
  EXPECT_EQ(result.status, 1);
}

class AppWithModel : public ::testing::Test {
 protected:
  void SetUp() override {
    RowMatrix centres(2, 2);
    centres << 0.0, 0.0, 1.0, 0.5;
    VectorXd weights(2);
    weights << 1.0, -0.5;
    ModelFile file;
    file.method = nullspace::Method::kPotential;
    file.projection = nullspace::ProjectionMode::kKnown;
    file.model =
        std::make_shared<RbfPotential>(GaussianRbf(centres, 0.7), weights);
    model_ = test::TempDir() + "/app_model.json";
    WriteModelFile(model_, file);
    potential_ = file.model;
  }
  std::string model_;
  std::shared_ptr<const PolicyModel> potential_;
};

TEST_F(AppWithModel, PredictWritesXAAndPhi) {
  const std::string input =
      test::WriteTempFile("points.csv", "x2,x1\n0.5,0.1\n-1,2\n");
  const std::string output = test::TempDir() + "/predicted.csv";
  const test::AppResult result =
      RunApp("predict --model " + model_ + " --input " + input + " --output " +
             output);
  ASSERT_EQ(result.status, 0) << result.err;
  const CsvTable table = ReadCsv(output);
  ASSERT_EQ(table.columns,
            (std::vector<std::string>{"x1", "x2", "a1", "a2", "phi"}));
  const double x[2] = {2.0, -1.0};
  double a[2];
  potential_->Evaluate(x, a);
  EXPECT_EQ(table.values(1, 0), 2.0);
  EXPECT_EQ(table.values(1, 2), a[0]);
  EXPECT_EQ(table.values(1, 3), a[1]);
  EXPECT_EQ(table.values(1, 4), potential_->Potential(x));
}

TEST_F(AppWithModel, PredictDimensionMismatchLeavesNoOutput) {
  const std::string input =
      test::WriteTempFile("points3.csv", "x1,x2,x3\n0,0,0\n");
  const std::string output = test::TempDir() + "/never.csv";
  const test::AppResult result =
      RunApp("predict --model " + model_ + " --input " + input + " --output " +
             output);
  EXPECT_EQ(result.status, 1);
  EXPECT_EQ(
      result.err.rfind("error: " + input + ": has states of dimension 3", 0),
      0u)
      << result.err;
  EXPECT_FALSE(test::FileExists(output));
}

TEST_F(AppWithModel, PredictNeverOverwritesOnError) {
  const std::string output = test::WriteTempFile("keep.csv", "precious\n");
  const test::AppResult result =
      RunApp("predict --model " + model_ +
             " --input /nonexistent.csv --output " + output);
  EXPECT_EQ(result.status, 1);
  EXPECT_EQ(test::ReadFile(output), "precious\n");
}

TEST_F(AppWithModel, EvaluatePrintsTheMetricsTheColumnsAllow) {
  // Ground truth equal to the model itself: every error is zero.
  std::string text = "x1,x2,a1,a2,phi,N1_1,N1_2,N2_1,N2_2\n";
  for (int i = 0; i < 5; ++i) {
    const double x[2] = {0.3 * i, -0.2 * i + 0.1};
    double a[2];
    potential_->Evaluate(x, a);
    std::string row;
    for (double v : {x[0], x[1], a[0], a[1], potential_->Potential(x) + 3.0,
                     1.0, 0.0, 0.0, 0.0}) {
      AppendCsvNumber(v, &row);
      row += ',';
    }
    row.pop_back();
    text += row + "\n";
  }
  const std::string data = test::WriteTempFile("truth.csv", text);
  const test::AppResult result =
      RunApp("evaluate --model " + model_ + " --data " + data);
  ASSERT_EQ(result.status, 0) << result.err;
  EXPECT_NE(result.out.find("nUPE 0.000000e+00"), std::string::npos)
      << result.out;
  EXPECT_NE(result.out.find("nCPE 0.000000e+00"), std::string::npos)
      << result.out;
  EXPECT_NE(result.out.find("potential_error "), std::string::npos)
      << result.out;
}

TEST_F(AppWithModel, EvaluateWithoutGroundTruthIsAnError) {
  const std::string data = test::WriteTempFile("no_truth.csv", "x1,x2\n0,0\n");
  const test::AppResult result =
      RunApp("evaluate --model " + model_ + " --data " + data);
  EXPECT_EQ(result.status, 1);
  EXPECT_EQ(result.err.rfind("error: " + data + ": has no ground truth", 0), 0u)
      << result.err;
}

TEST(App, MalformedModelFileIsNamed) {
  const std::string model =
      test::WriteTempFile("bad_model.json", "{\"format\": 1}");
  const std::string input = test::WriteTempFile("p.csv", "x1\n0\n");
  const test::AppResult result =
      RunApp("predict --model " + model + " --input " + input +
             " --output /tmp/x.csv");
  EXPECT_EQ(result.status, 1);
  EXPECT_EQ(result.err.rfind("error: " + model + ": not a model file", 0), 0u)
      << result.err;
}

}  // namespace
}  // namespace nullspace
