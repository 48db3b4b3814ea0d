// PolicyModel's checked Eigen overloads agree with the raw-pointer Evaluate
// and reject wrong sizes; serialisation through the model-file functions.
#include <gtest/gtest.h>

#include <Eigen/Core>
#include <stdexcept>

#include <nullspace/models/gaussian_rbf.h>
#include <nullspace/models/model_file.h>
#include <nullspace/models/rbf_potential.h>

namespace nullspace {
namespace {

RbfPotential SmallPotential() {
  RowMatrix centres(3, 2);
  centres << 0.0, 0.0, 1.0, 0.5, -0.5, 1.0;
  VectorXd weights(3);
  weights << 1.0, -0.5, 0.25;
  return RbfPotential(GaussianRbf(centres, 0.7), weights);
}

TEST(PolicyModelTest, CheckedEvaluateEqualsTheRawPointerOne) {
  const RbfPotential potential = SmallPotential();
  const PolicyModel& model = potential;
  const Eigen::Vector2d x(0.3, -0.2);
  Eigen::Vector2d raw;
  model.Evaluate(x.data(), raw.data());
  Eigen::VectorXd into(2);
  model.Evaluate(x, into);
  EXPECT_EQ(into, raw);
  EXPECT_EQ(model.Evaluate(x), raw);
  EXPECT_EQ(potential.Evaluate(x), raw);  // visible on the concrete type too
  // A row of a row-major matrix is a valid state.
  RowMatrix states(2, 2);
  states << 9.0, 9.0, 0.3, -0.2;
  EXPECT_EQ(model.Evaluate(states.row(1).transpose()), raw);
}

TEST(PolicyModelTest, CheckedEvaluateRejectsWrongSizes) {
  const RbfPotential model = SmallPotential();
  const Eigen::Vector3d x3(0.0, 0.0, 0.0);
  const Eigen::Vector2d x2(0.0, 0.0);
  Eigen::VectorXd a1(1), a2(2);
  EXPECT_THROW(model.Evaluate(x3), std::invalid_argument);
  EXPECT_THROW(model.Evaluate(x3, a2), std::invalid_argument);
  EXPECT_THROW(model.Evaluate(x2, a1), std::invalid_argument);
  EXPECT_THROW(model.Evaluate(Eigen::VectorXd()), std::invalid_argument);
  EXPECT_NO_THROW(model.Evaluate(x2, a2));
}

TEST(PolicyModelTest, EvaluateRowsIsEvaluateAtEveryRow) {
  const RbfPotential potential = SmallPotential();
  const PolicyModel& model = potential;
  RowMatrix states(3, 2);
  states << 0.3, -0.2, 1.0, 0.5, -2.0, 0.1;
  const RowMatrix a = model.EvaluateRows(states);
  ASSERT_EQ(a.rows(), 3);
  ASSERT_EQ(a.cols(), 2);
  for (int n = 0; n < 3; ++n) {
    EXPECT_EQ(a.row(n).transpose(), model.Evaluate(states.row(n).transpose()));
  }
  EXPECT_EQ(model.EvaluateRows(RowMatrix(0, 2)).rows(), 0);
  EXPECT_THROW(model.EvaluateRows(RowMatrix::Zero(2, 3)),
               std::invalid_argument);
}

TEST(PolicyModelTest, SerialisedByTheModelFileFunctions) {
  const RbfPotential model = SmallPotential();
  const nlohmann::json json = PolicyModelToJson(model);
  EXPECT_EQ(json["type"], "rbf_potential");
  const auto copy = PolicyModelFromJson(json, "m.json");
  const Eigen::Vector2d x(0.1, 0.2);
  EXPECT_EQ(copy->Evaluate(x), model.Evaluate(x));
  EXPECT_EQ(PolicyModelToJson(*copy), json);
}

TEST(PolicyModelTest, ConstructorPreconditionsThrow) {
  EXPECT_THROW(GaussianRbf(RowMatrix(0, 2), 1.0), std::invalid_argument);
  EXPECT_THROW(GaussianRbf(RowMatrix::Zero(1, 2), 0.0), std::invalid_argument);
  EXPECT_THROW(
      RbfPotential(GaussianRbf(RowMatrix::Zero(2, 2), 1.0), VectorXd::Zero(3)),
      std::invalid_argument);
}

}  // namespace
}  // namespace nullspace
