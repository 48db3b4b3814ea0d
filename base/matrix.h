// Eigen aliases used across the library. Samples are rows: a data set of N
// samples in D dimensions is an N×D row-major matrix, so one sample is
// contiguous in memory.
#ifndef NULLSPACE_BASE_MATRIX_H_
#define NULLSPACE_BASE_MATRIX_H_

#include <Eigen/Core>

namespace nullspace {

using RowMatrix =
    Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor>;
// Rows of samples read in place wherever they are: a RowMatrix, a data
// set's matrix (datasets/data_matrix.h), a block of rows. Take
// `const ConstRowMatrixRef&` where a `const RowMatrix&` would copy them.
using ConstRowMatrixRef = Eigen::Ref<const RowMatrix>;
using Eigen::MatrixXd;
using Eigen::VectorXd;

}  // namespace nullspace

#endif  // NULLSPACE_BASE_MATRIX_H_
