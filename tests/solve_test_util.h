// Helpers shared by the tests that call Solve() directly: a minimal problem
// spec, the test-set nUPE of a learnt model, and random matrices.
#ifndef NULLSPACE_TESTS_SOLVE_TEST_UTIL_H_
#define NULLSPACE_TESTS_SOLVE_TEST_UTIL_H_

#include <Eigen/Core>

#include <nullspace/base/random.h>
#include <nullspace/datasets/dataset.h>
#include <nullspace/datasets/metrics.h>
#include <nullspace/problems/problem_file.h>
#include <nullspace/solvers/solve.h>

namespace nullspace::test {

// A problem "problem.yaml" with `method` and `projection`, all else default.
inline ProblemSpec MinimalSpec(
    Method method, ProjectionMode projection = ProjectionMode::kAuto) {
  ProblemSpec spec;
  spec.path = "problem.yaml";
  spec.method = method;
  spec.projection = projection;
  return spec;
}

// nUPE of the learnt model's actions against the test set's true ones.
inline double TestNupe(const SolveResult& result, const Dataset& test) {
  return Nupe(test.a, result.model.model->EvaluateRows(test.x));
}

// A rows × cols matrix of independent uniform draws on [−1, 1].
inline Eigen::MatrixXd RandomMatrix(int rows, int cols, Random* rng) {
  Eigen::MatrixXd m(rows, cols);
  for (int r = 0; r < rows; ++r) {
    for (int c = 0; c < cols; ++c) m(r, c) = rng->Uniform(-1.0, 1.0);
  }
  return m;
}

}  // namespace nullspace::test

#endif  // NULLSPACE_TESTS_SOLVE_TEST_UTIL_H_
