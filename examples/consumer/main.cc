// The smallest outside user of the installed library: builds a potential,
// saves it as a model file, loads it back and evaluates the policy (checked
// Eigen overload and the unchecked raw-pointer one). Links nullspace::runtime
// only.
#include <Eigen/Core>
#include <cmath>
#include <cstdio>

#include <nullspace/nullspace.h>

int main(int argc, char** argv) {
  using nullspace::RowMatrix;
  const std::string path = argc > 1 ? argv[1] : "consumer_model.json";
  RowMatrix centres(2, 2);
  centres << 0.0, 0.0, 1.0, 0.5;
  Eigen::VectorXd weights(2);
  weights << 1.0, -0.5;
  nullspace::ModelFile file;
  file.method = nullspace::Method::kPotential;
  file.projection = nullspace::ProjectionMode::kKnown;
  file.model = std::make_shared<nullspace::RbfPotential>(
      nullspace::GaussianRbf(centres, 0.7), weights);
  nullspace::WriteModelFile(path, file);
  const nullspace::ModelFile loaded = nullspace::ReadModelFile(path);
  const double x[2] = {0.3, -0.2};
  double a[2];
  loaded.model->Evaluate(x, a);
  const Eigen::VectorXd expected =
      file.model->Evaluate(Eigen::Vector2d(x[0], x[1]));
  std::printf("a(0.3, -0.2) = (%.6f, %.6f), phi = %.6f\n", a[0], a[1],
              loaded.model->Potential(x));
  const bool same = a[0] == expected[0] && a[1] == expected[1];
  std::printf(same ? "consumer: ok\n" : "consumer: MISMATCH\n");
  return same ? 0 : 1;
}
