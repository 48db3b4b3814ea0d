// Data for the policy tests: random orthogonal null-space projections (the
// CCL toy comes from datasets/simulation/presets.h).
#ifndef NULLSPACE_TESTS_POLICY_POLICY_TEST_DATA_H_
#define NULLSPACE_TESTS_POLICY_POLICY_TEST_DATA_H_

#include <Eigen/Core>
#include <Eigen/QR>

#include <nullspace/base/matrix.h>
#include <nullspace/base/random.h>

namespace nullspace::test {

// N = I − A⁺A for a random k×D constraint A (orthogonal projection).
inline MatrixXd RandomProjection(int dim, int rank, Random& rng) {
  MatrixXd a(rank, dim);
  for (int i = 0; i < rank; ++i)
    for (int j = 0; j < dim; ++j) a(i, j) = rng.Normal();
  const MatrixXd pinv = a.completeOrthogonalDecomposition().pseudoInverse();
  return MatrixXd::Identity(dim, dim) - pinv * a;
}

}  // namespace nullspace::test

#endif  // NULLSPACE_TESTS_POLICY_POLICY_TEST_DATA_H_
