// A data set's matrix (datasets/dataset.h: x, u, projection): N rows of
// samples, row-major, that either owns its values (a RowMatrix) or views
// memory another object owns and keeps alive — a numpy array passed to
// nullspace.fit (python/bindings.cc) is read in place, not copied.
//
// Reading: a DataMatrix is an Eigen::Map<const RowMatrix> of its values, so
// every read expression works unchanged (rows(), row(n), (n, d), col(d),
// data(), blocks, reductions, arithmetic), and it binds to
// `const ConstRowMatrixRef&` (base/matrix.h) without a copy.
//
//   data.x = RowMatrix(n, dim);             // owns
//   data.x = DataMatrix::View(p, n, dim, owner);  // views p, keeps owner
//   const double* s = data.x.row(n).data();
//
// Writing (row(n) = …, (n, d) = …, resize, setZero, +=, …) through a
// non-const DataMatrix first makes it own its values: a view is copied once
// (copy on write) and the memory it viewed is never written. Reading
// through a non-const DataMatrix with a writing accessor (row(n), data())
// copies a view too: read through a const reference.
//
// A DataMatrix does not convert to a RowMatrix implicitly — that would be
// a silent copy of the data set (a `const RowMatrix&` argument): take a
// `const ConstRowMatrixRef&` instead, or copy on purpose with
// `RowMatrix(data.x)` / `m = data.x`.
//
// Copying a DataMatrix copies owned values and shares a view (both read
// only). Not thread-safe for writes, like any Eigen matrix.
#ifndef NULLSPACE_DATASETS_DATA_MATRIX_H_
#define NULLSPACE_DATASETS_DATA_MATRIX_H_

#include <Eigen/Core>
#include <memory>
#include <utility>

#include <nullspace/base/matrix.h>

namespace nullspace {

class DataMatrix : public Eigen::Map<const RowMatrix> {
 public:
  using Base = Eigen::Map<const RowMatrix>;
  using Index = Eigen::Index;

  DataMatrix() : Base(nullptr, 0, 0) {}
  // Owns `values` (implicit: `data.x = RowMatrix(…)`).
  DataMatrix(RowMatrix values)  // NOLINT(runtime/explicit)
      : Base(nullptr, 0, 0), owned_(std::move(values)) {
    Reseat();
  }
  // Owns the value of an Eigen expression.
  template <typename Derived>
  DataMatrix(const Eigen::DenseBase<Derived>& values)  // NOLINT
      : DataMatrix(RowMatrix(values)) {}
  // Views `rows`×`cols` row-major values at `values`, which `owner` keeps
  // alive (and unchanged) as long as this matrix or a copy of it exists
  // (null: the caller keeps them alive).
  static DataMatrix View(const double* values, Index rows, Index cols,
                         std::shared_ptr<const void> owner) {
    DataMatrix m;
    m.view_ = true;
    m.view_owner_ = std::move(owner);
    m.Reseat(values, rows, cols);
    return m;
  }

  DataMatrix(const DataMatrix& other)
      : Base(nullptr, 0, 0),
        owned_(other.owned_),
        view_(other.view_),
        view_owner_(other.view_owner_) {
    if (is_view()) {
      Reseat(other.Base::data(), other.rows(), other.cols());
    } else {
      Reseat();
    }
  }
  DataMatrix(DataMatrix&& other) noexcept
      : Base(nullptr, 0, 0),
        owned_(std::move(other.owned_)),
        view_(other.view_),
        view_owner_(std::move(other.view_owner_)) {
    if (is_view()) {
      Reseat(other.Base::data(), other.rows(), other.cols());
    } else {
      Reseat();
    }
    other.Clear();
  }
  DataMatrix& operator=(const DataMatrix& other) {
    if (this != &other) *this = DataMatrix(other);
    return *this;
  }
  DataMatrix& operator=(DataMatrix&& other) noexcept {
    if (this == &other) return *this;
    owned_ = std::move(other.owned_);
    view_ = other.view_;
    view_owner_ = std::move(other.view_owner_);
    if (is_view()) {
      Reseat(other.Base::data(), other.rows(), other.cols());
    } else {
      Reseat();
    }
    other.Clear();
    return *this;
  }
  DataMatrix& operator=(RowMatrix values) {
    owned_ = std::move(values);
    view_ = false;
    view_owner_.reset();
    Reseat();
    return *this;
  }
  // The value of an expression, evaluated before this matrix changes (so
  // `m = 2 * m` is fine).
  template <typename Derived>
  DataMatrix& operator=(const Eigen::DenseBase<Derived>& values) {
    return *this = RowMatrix(values);
  }

  // Deleted: a copy into a RowMatrix must be asked for (see above).
  operator RowMatrix() const = delete;  // NOLINT(runtime/explicit)

  // True when the values are another object's memory.
  bool is_view() const { return view_; }

  // Reading through a const DataMatrix: the Map's accessors.
  using Base::block;
  using Base::bottomRows;
  using Base::col;
  using Base::data;
  using Base::middleRows;
  using Base::topRows;
  using Base::operator();
  using Base::row;

  // Writing (copy on write). The expressions stay valid until the matrix
  // is resized or assigned.
  RowMatrix::RowXpr row(Index n) { return Own().row(n); }
  RowMatrix::ColXpr col(Index d) { return Own().col(d); }
  double& operator()(Index n, Index d) { return Own()(n, d); }
  double* data() { return Own().data(); }
  template <typename Rows, typename Cols>
  auto block(Index row, Index col, Rows rows, Cols cols) {
    return Own().block(row, col, rows, cols);
  }
  template <typename Count>
  auto middleRows(Index start, Count count) {
    return Own().middleRows(start, count);
  }
  template <typename Count>
  auto topRows(Count count) {
    return Own().topRows(count);
  }
  template <typename Count>
  auto bottomRows(Count count) {
    return Own().bottomRows(count);
  }
  // Every value, writable, for other write expressions
  // (m.Writable().rowwise() -= mean); not resizable.
  Eigen::Map<RowMatrix> Writable() {
    RowMatrix& values = Own();
    return Eigen::Map<RowMatrix>(values.data(), values.rows(), values.cols());
  }

  // As RowMatrix::resize: values kept when the size does not change,
  // undefined otherwise.
  void resize(Index rows, Index cols) {
    if (rows == this->rows() && cols == this->cols()) {
      Own();
      return;
    }
    view_ = false;
    view_owner_.reset();
    owned_.resize(rows, cols);
    Reseat();
  }
  void setZero() { Writable().setZero(); }
  void setZero(Index rows, Index cols) {
    resize(rows, cols);
    setZero();
  }
  void setConstant(double value) { Writable().setConstant(value); }
  void setConstant(Index rows, Index cols, double value) {
    resize(rows, cols);
    setConstant(value);
  }
  template <typename Derived>
  DataMatrix& operator+=(const Eigen::MatrixBase<Derived>& other) {
    Writable() += other;
    return *this;
  }
  template <typename Derived>
  DataMatrix& operator-=(const Eigen::MatrixBase<Derived>& other) {
    Writable() -= other;
    return *this;
  }
  DataMatrix& operator*=(double factor) {
    Writable() *= factor;
    return *this;
  }
  DataMatrix& operator/=(double divisor) {
    Writable() /= divisor;
    return *this;
  }

 private:
  // The owned values, copied from the view first if this is one.
  RowMatrix& Own() {
    if (is_view()) {
      owned_ = static_cast<const Base&>(*this);
      view_ = false;
      view_owner_.reset();
      Reseat();
    }
    return owned_;
  }
  // Empty and owning (a moved-from matrix).
  void Clear() {
    owned_.resize(0, 0);
    view_ = false;
    view_owner_.reset();
    Reseat();
  }
  void Reseat() { Reseat(owned_.data(), owned_.rows(), owned_.cols()); }
  // Points the Map at `values` (Eigen's documented way to change what a
  // Map views).
  void Reseat(const double* values, Index rows, Index cols) {
    new (static_cast<Base*>(this)) Base(values, rows, cols);
  }

  RowMatrix owned_;  // the values unless this is a view
  bool view_ = false;
  std::shared_ptr<const void> view_owner_;  // keeps a view's memory alive
};

}  // namespace nullspace

#endif  // NULLSPACE_DATASETS_DATA_MATRIX_H_
