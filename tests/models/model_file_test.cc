// Model files: format and version checked, every field validated, models
// round-trip exactly.
#include <gtest/gtest.h>

#include "tests/test_util.h"
#include <nullspace/base/error.h>
#include <nullspace/models/model_file.h>
#include <nullspace/models/rbf_policy.h>
#include <nullspace/models/rbf_potential.h>

namespace nullspace {
namespace {

ModelFile PotentialFile() {
  RowMatrix centres(3, 2);
  centres << 0.0, 0.0, 1.0, 0.5, -0.3, 0.1;
  VectorXd weights(3);
  weights << 1.0, -0.5, 0.1 + 0.2;
  ModelFile file;
  file.method = nullspace::Method::kPotential;
  file.projection = nullspace::ProjectionMode::kKnown;
  file.model =
      std::make_shared<RbfPotential>(GaussianRbf(centres, 0.7), weights);
  file.hyperparameters = {{"centres", 3}, {"width", 0.7}};
  return file;
}

TEST(ModelFile, RoundTripIsExact) {
  const std::string path = test::TempDir() + "/potential.json";
  const ModelFile file = PotentialFile();
  WriteModelFile(path, file);
  const ModelFile back = ReadModelFile(path);
  EXPECT_EQ(back.method, nullspace::Method::kPotential);
  EXPECT_EQ(back.dim(), 2);
  EXPECT_EQ(back.hyperparameters["centres"], 3);
  const auto& original = static_cast<const RbfPotential&>(*file.model);
  const auto& loaded = static_cast<const RbfPotential&>(*back.model);
  EXPECT_EQ(loaded.weights(), original.weights());
  EXPECT_EQ(loaded.basis().centres(), original.basis().centres());
  EXPECT_EQ(loaded.basis().width(), original.basis().width());
  const std::string again = test::TempDir() + "/potential2.json";
  WriteModelFile(again, back);
  EXPECT_EQ(test::ReadFile(path), test::ReadFile(again));
}

// Every projection a solver records, including a learnt N's source text,
// reads back to the same fields and rewrites to the same bytes.
TEST(ModelFile, ProjectionRoundTripsByteIdentically) {
  struct Case {
    ProjectionMode mode;
    const char* source;
    const char* text;
  };
  const Case cases[] = {
      {ProjectionMode::kKnown, "", "known"},
      {ProjectionMode::kUnknown, "", "unknown"},
      {ProjectionMode::kRobot, "", "robot"},
      {ProjectionMode::kKnown, "learnt from raw commands",
       "learnt from raw commands"},
      {ProjectionMode::kKnown, "/tmp/constraint.json", "/tmp/constraint.json"}};
  for (const Case& c : cases) {
    SCOPED_TRACE(c.text);
    ModelFile file = PotentialFile();
    file.projection = c.mode;
    file.projection_source = c.source;
    const std::string path = test::TempDir() + "/projection.json";
    WriteModelFile(path, file);
    const std::string written = test::ReadFile(path);
    EXPECT_NE(written.find(std::string("\"projection\": \"") + c.text + "\""),
              std::string::npos);
    const ModelFile back = ReadModelFile(path);
    EXPECT_EQ(back.projection, c.mode);
    EXPECT_EQ(back.projection_source, c.source);
    EXPECT_EQ(ProjectionText(back), c.text);
    const std::string again = test::TempDir() + "/projection2.json";
    WriteModelFile(again, back);
    EXPECT_EQ(test::ReadFile(again), written);
  }
}

// An unknown method is one error line naming the file and the method.
TEST(ModelFile, UnknownMethodIsOneErrorLine) {
  nlohmann::json json = ModelFileToJson(PotentialFile());
  json["method"] = "magic";
  try {
    ParseModelFile(json.dump(), "m.json");
    FAIL() << "accepted method 'magic'";
  } catch (const InputError& e) {
    EXPECT_STREQ(e.what(), "m.json: unknown method 'magic'");
  }
}

TEST(ModelFile, PolicyRoundTrip) {
  RowMatrix centres = RowMatrix::Random(4, 3);
  RowMatrix weights = RowMatrix::Random(4, 3);
  ModelFile file;
  file.method = nullspace::Method::kPolicy;
  file.projection = nullspace::ProjectionMode::kUnknown;
  file.model =
      std::make_shared<RbfPolicy>(GaussianRbf(centres, 0.3), weights, true);
  const std::string path = test::TempDir() + "/policy.json";
  WriteModelFile(path, file);
  const ModelFile back = ReadModelFile(path);
  const double x[3] = {0.1, 0.2, -0.3};
  double a[3], b[3];
  file.model->Evaluate(x, a);
  back.model->Evaluate(x, b);
  for (int d = 0; d < 3; ++d) EXPECT_EQ(a[d], b[d]);
  EXPECT_FALSE(back.model->has_potential());
}

TEST(ModelFile, RejectsMalformedFiles) {
  nlohmann::json good = ModelFileToJson(PotentialFile());
  struct Case {
    std::function<void(nlohmann::json&)> spoil;
    const char* fragment;
  };
  const Case cases[] = {
      {[](nlohmann::json& j) { j["format"] = "other"; }, "not a model file"},
      {[](nlohmann::json& j) { j.erase("format"); }, "not a model file"},
      {[](nlohmann::json& j) { j["version"] = 99; },
       "version 99 is not supported"},
      {[](nlohmann::json& j) { j["version"] = "1"; },
       "'version' must be an integer"},
      {[](nlohmann::json& j) { j["dim"] = 3; }, "'dim' is 3"},
      {[](nlohmann::json& j) { j["method"] = "magic"; }, "unknown method"},
      {[](nlohmann::json& j) { j["model"]["type"] = "svm"; },
       "unknown model type"},
      {[](nlohmann::json& j) { j["model"].erase("weights"); },
       "'weights' is missing"},
      {[](nlohmann::json& j) { j["model"]["weights"].push_back(1.0); },
       "'weights' must have 3 numbers"},
      {[](nlohmann::json& j) { j["model"]["centres"][1].push_back(1.0); },
       "row 2 must have 2 numbers"},
      {[](nlohmann::json& j) { j["model"]["width"] = -1.0; },
       "'width' must be > 0"},
      {[](nlohmann::json& j) { j["model"]["weights"][0] = "x"; },
       "must hold numbers"},
  };
  for (const Case& c : cases) {
    nlohmann::json spoiled = good;
    c.spoil(spoiled);
    try {
      ModelFileFromJson(spoiled, "m.json");
      ADD_FAILURE() << c.fragment << ": accepted";
    } catch (const InputError& e) {
      EXPECT_EQ(std::string(e.what()).rfind("m.json: ", 0), 0u) << e.what();
      EXPECT_NE(std::string(e.what()).find(c.fragment), std::string::npos)
          << e.what();
    }
  }
  EXPECT_THROW(ParseModelFile("{\"format\": ", "m.json"), InputError);
  EXPECT_THROW(ParseModelFile("[1, 2]", "m.json"), InputError);
}

TEST(RbfPotential, GradientAndHessianMatchFiniteDifferences) {
  const ModelFile file = PotentialFile();
  const auto& potential = static_cast<const RbfPotential&>(*file.model);
  const double x[2] = {0.2, -0.4};
  double gradient[2], hessian[4];
  potential.Evaluate(x, gradient);
  potential.Hessian(x, hessian);
  const double h = 1e-6;
  for (int d = 0; d < 2; ++d) {
    double plus[2] = {x[0], x[1]}, minus[2] = {x[0], x[1]};
    plus[d] += h;
    minus[d] -= h;
    EXPECT_NEAR(
        gradient[d],
        (potential.Potential(plus) - potential.Potential(minus)) / (2 * h),
        1e-8);
    double gp[2], gm[2];
    potential.Evaluate(plus, gp);
    potential.Evaluate(minus, gm);
    for (int e = 0; e < 2; ++e) {
      EXPECT_NEAR(hessian[e * 2 + d], (gp[e] - gm[e]) / (2 * h), 1e-7);
    }
  }
}

}  // namespace
}  // namespace nullspace
