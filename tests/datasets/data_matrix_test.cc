#include <gtest/gtest.h>

#include <memory>
#include <utility>

#include <nullspace/datasets/data_matrix.h>
#include <nullspace/datasets/dataset.h>

namespace nullspace {
namespace {

// Values owned by a shared_ptr that records when it is released.
struct Owner {
  explicit Owner(bool* released) : values(3, 2), released(released) {
    values << 1, 2, 3, 4, 5, 6;
  }
  ~Owner() { *released = true; }
  RowMatrix values;
  bool* released;
};

std::shared_ptr<Owner> MakeOwner(bool* released) {
  return std::make_shared<Owner>(released);
}

const double* Address(const ConstRowMatrixRef& m) { return m.data(); }

TEST(DataMatrixTest, ViewReadsTheOwnersMemoryWithoutACopy) {
  bool released = false;
  auto owner = MakeOwner(&released);
  const double* values = owner->values.data();
  const DataMatrix m = DataMatrix::View(values, 3, 2, owner);
  EXPECT_TRUE(m.is_view());
  EXPECT_EQ(m.data(), values);
  EXPECT_EQ(m.row(1).data(), values + 2);
  EXPECT_EQ(m(2, 1), 6.0);
  EXPECT_EQ(m.col(0).sum(), 9.0);
  // A const reference argument binds to the same memory.
  EXPECT_EQ(Address(m), values);
  EXPECT_EQ(RowMatrix(m), owner->values);
}

TEST(DataMatrixTest, ViewKeepsItsOwnerAliveUntilTheLastCopyGoes) {
  bool released = false;
  auto owner = MakeOwner(&released);
  const double* values = owner->values.data();
  DataMatrix m = DataMatrix::View(values, 3, 2, owner);
  owner.reset();
  EXPECT_FALSE(released);
  {
    const DataMatrix copy = m;  // shares the view
    EXPECT_EQ(copy.data(), values);
    m = RowMatrix::Zero(1, 1);
    EXPECT_FALSE(released);
    EXPECT_EQ(copy(2, 1), 6.0);
  }
  EXPECT_TRUE(released);
}

TEST(DataMatrixTest, WritingCopiesAViewAndLeavesTheOwnersValues) {
  bool released = false;
  auto owner = MakeOwner(&released);
  DataMatrix m = DataMatrix::View(owner->values.data(), 3, 2, owner);
  const DataMatrix untouched = m;
  m(0, 0) = 10.0;
  EXPECT_FALSE(m.is_view());
  EXPECT_NE(static_cast<const DataMatrix&>(m).data(), owner->values.data());
  EXPECT_EQ(m(0, 0), 10.0);
  EXPECT_EQ(m(2, 1), 6.0);  // the rest copied
  EXPECT_EQ(owner->values(0, 0), 1.0);
  EXPECT_EQ(untouched(0, 0), 1.0);
  EXPECT_TRUE(untouched.is_view());

  DataMatrix rows = untouched;
  rows.row(1) *= 2.0;
  rows.middleRows(2, 1).setConstant(-1.0);
  EXPECT_EQ(rows.row(1), Eigen::RowVector2d(6, 8));
  EXPECT_EQ(rows.row(2), Eigen::RowVector2d(-1, -1));
  DataMatrix sum = untouched;
  sum += RowMatrix::Ones(3, 2);
  EXPECT_EQ(sum(2, 1), 7.0);
  EXPECT_EQ(owner->values, (RowMatrix(3, 2) << 1, 2, 3, 4, 5, 6).finished());
}

TEST(DataMatrixTest, ResizeAndAssignmentOwnTheirValues) {
  bool released = false;
  auto owner = MakeOwner(&released);
  DataMatrix m = DataMatrix::View(owner->values.data(), 3, 2, owner);
  m.resize(3, 2);  // same size: values kept, now owned
  EXPECT_FALSE(m.is_view());
  EXPECT_EQ(m(1, 1), 4.0);
  m.setZero(4, 5);
  EXPECT_EQ(m.rows(), 4);
  EXPECT_EQ(m.cols(), 5);
  EXPECT_EQ(m.squaredNorm(), 0.0);
  m = 2.0 * RowMatrix::Ones(2, 2);
  EXPECT_EQ(m.sum(), 8.0);
  m = m.topRows(1) * 3.0;  // evaluated before the assignment
  EXPECT_EQ(m.rows(), 1);
  EXPECT_EQ(m.sum(), 12.0);
}

TEST(DataMatrixTest, CopiesAndMovesOfOwnedValuesFollowTheirStorage) {
  DataMatrix a = RowMatrix::Constant(2, 3, 1.5);
  DataMatrix b = a;  // a deep copy
  b(0, 0) = 0.0;
  EXPECT_EQ(a(0, 0), 1.5);
  EXPECT_NE(b.data(), a.data());
  const double* storage = static_cast<const DataMatrix&>(a).data();
  DataMatrix c = std::move(a);
  EXPECT_EQ(static_cast<const DataMatrix&>(c).data(), storage);
  EXPECT_EQ(a.rows(), 0);  // NOLINT(bugprone-use-after-move): empty
  EXPECT_EQ(c.sum(), 9.0);
  b = std::move(c);
  EXPECT_EQ(static_cast<const DataMatrix&>(b).data(), storage);
  EXPECT_EQ(b.sum(), 9.0);
}

TEST(DataMatrixTest, DatasetOfViewsReadsAsOne) {
  bool released = false;
  auto owner = MakeOwner(&released);
  Dataset data;
  data.path = "views";
  data.dim = 2;
  data.x = DataMatrix::View(owner->values.data(), 3, 2, owner);
  data.u = RowMatrix::Ones(3, 2);
  data.Validate();
  EXPECT_EQ(data.size(), 3);
  EXPECT_TRUE(data.has_u());
  const Dataset subset = data.Subset({2, 0});
  EXPECT_EQ(subset.x, (RowMatrix(2, 2) << 5, 6, 1, 2).finished());
  EXPECT_FALSE(subset.x.is_view());
  const Dataset copy = data;
  EXPECT_EQ(copy.x.data(), owner->values.data());
}

}  // namespace
}  // namespace nullspace
