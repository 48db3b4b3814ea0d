// RbfPotential: value, gradient and Hessian against finite differences and
// a hand computation; model-file round trip.
#include <gtest/gtest.h>

#include <array>
#include <cmath>
#include <memory>

#include <nullspace/base/error.h>
#include <nullspace/models/model_file.h>
#include <nullspace/models/rbf_potential.h>

namespace nullspace {
namespace {

RbfPotential Example() {
  RowMatrix centres(3, 2);
  centres << 0.0, 0.0, 1.0, 0.5, -0.5, 1.0;
  VectorXd weights(3);
  weights << 1.0, -2.0, 0.5;
  return RbfPotential(GaussianRbf(centres, 0.7), weights);
}

TEST(RbfPotentialTest, ValueMatchesTheDefinition) {
  const RbfPotential phi = Example();
  const double x[2] = {0.3, -0.2};
  double expected = 0.0;
  for (int k = 0; k < 3; ++k) {
    const double dx = x[0] - phi.basis().centres()(k, 0);
    const double dy = x[1] - phi.basis().centres()(k, 1);
    expected += phi.weights()(k) * std::exp(-(dx * dx + dy * dy) / (2 * 0.49));
  }
  EXPECT_NEAR(phi.Potential(x), expected, 1e-15);
}

TEST(RbfPotentialTest, GradientAndHessianMatchFiniteDifferences) {
  const RbfPotential phi = Example();
  const double h = 1e-6;
  for (const auto& point :
       {std::array<double, 2>{0.3, -0.2}, std::array<double, 2>{1.1, 0.4},
        std::array<double, 2>{-2.0, 3.0}}) {
    double a[2], hessian[4];
    phi.Evaluate(point.data(), a);
    phi.Hessian(point.data(), hessian);
    for (int d = 0; d < 2; ++d) {
      std::array<double, 2> plus = point, minus = point;
      plus[d] += h;
      minus[d] -= h;
      EXPECT_NEAR(
          a[d],
          (phi.Potential(plus.data()) - phi.Potential(minus.data())) / (2 * h),
          1e-8);
      double ap[2], am[2];
      phi.Evaluate(plus.data(), ap);
      phi.Evaluate(minus.data(), am);
      for (int i = 0; i < 2; ++i) {
        EXPECT_NEAR(hessian[i * 2 + d], (ap[i] - am[i]) / (2 * h), 1e-7);
      }
    }
    EXPECT_DOUBLE_EQ(hessian[1], hessian[2]);
  }
}

TEST(RbfPotentialTest, RoundTripsThroughAModelFile) {
  ModelFile file;
  file.method = nullspace::Method::kPotential;
  file.projection = nullspace::ProjectionMode::kKnown;
  file.model = std::make_shared<RbfPotential>(Example());
  file.hyperparameters = {{"width", 0.7}};
  const ModelFile read = ParseModelFile(ModelFileToJson(file).dump(), "m.json");
  ASSERT_TRUE(read.model->has_potential());
  const double x[2] = {0.1, 0.9};
  EXPECT_EQ(read.model->Potential(x), file.model->Potential(x));
  double a[2], b[2];
  read.model->Evaluate(x, a);
  file.model->Evaluate(x, b);
  EXPECT_EQ(a[0], b[0]);
  EXPECT_EQ(a[1], b[1]);
  nlohmann::json bad = ModelFileToJson(file);
  bad["model"]["width"] = -1.0;
  EXPECT_THROW(ModelFileFromJson(bad, "m.json"), InputError);
}

}  // namespace
}  // namespace nullspace
