// Test-only synthetic data for the potential tests: states uniform in a box,
// one random orthogonal projection N = I − A⁺A per sample (A a random k×D
// constraint, k = 0 … D−1), a known potential φ with a = ∇φ, u = N a.
#ifndef NULLSPACE_TESTS_POTENTIAL_SYNTHETIC_DATA_H_
#define NULLSPACE_TESTS_POTENTIAL_SYNTHETIC_DATA_H_

#include <Eigen/Dense>
#include <cmath>
#include <functional>

#include "problems/rows/trajectory_potential.h"
#include "solvers/selection/kmeans.h"
#include <nullspace/base/random.h>
#include <nullspace/datasets/dataset.h>
#include <nullspace/models/rbf_potential.h>

namespace nullspace::test {

// φ(x) and ∇φ(x) (into grad).
using PotentialFunction =
    std::function<double(const Eigen::VectorXd& x, Eigen::VectorXd* grad)>;

inline double QuadraticPotential(const Eigen::VectorXd& x, Eigen::VectorXd* g) {
  // φ = −½ Σ_d (d+1)(x_d − 0.2)²
  double phi = 0.0;
  for (int d = 0; d < x.size(); ++d) {
    const double c = d + 1.0, e = x(d) - 0.2;
    phi -= 0.5 * c * e * e;
    (*g)(d) = -c * e;
  }
  return phi;
}

inline double SinusoidalPotential(const Eigen::VectorXd& x,
                                  Eigen::VectorXd* g) {
  // φ = Σ_d sin(2 x_d + d)
  double phi = 0.0;
  for (int d = 0; d < x.size(); ++d) {
    phi += std::sin(2.0 * x(d) + d);
    (*g)(d) = 2.0 * std::cos(2.0 * x(d) + d);
  }
  return phi;
}

inline PotentialFunction RbfPotentialFunction(const RbfPotential& model) {
  return [model](const Eigen::VectorXd& x, Eigen::VectorXd* g) {
    model.Evaluate(x.data(), g->data());
    return model.Potential(x.data());
  };
}

struct SyntheticOptions {
  int64_t samples = 400;
  int dim = 3;
  double box = 1.0;  // x uniform in [−box, box]^D
  unsigned seed = 1;
  int max_constraints = -1;  // k in 0…max (default D−1)
};

// N = I − A⁺A for a k × dim matrix A of standard normal draws (row by row);
// the identity when k = 0.
inline Eigen::MatrixXd RandomProjection(int dim, int k, Random* rng) {
  Eigen::MatrixXd projection = Eigen::MatrixXd::Identity(dim, dim);
  if (k == 0) return projection;
  Eigen::MatrixXd a(k, dim);
  for (int r = 0; r < k; ++r) {
    for (int c = 0; c < dim; ++c) a(r, c) = rng->Normal();
  }
  return projection - a.completeOrthogonalDecomposition().pseudoInverse() * a;
}

inline Dataset MakeSyntheticData(const PotentialFunction& potential,
                                 const SyntheticOptions& options) {
  Random rng(options.seed);
  const int dim = options.dim;
  const int max_k =
      options.max_constraints >= 0 ? options.max_constraints : dim - 1;
  Dataset data;
  data.path = "synthetic.csv";
  data.dim = dim;
  const int64_t n = options.samples;
  data.x.resize(n, dim);
  data.u.resize(n, dim);
  data.a.resize(n, dim);
  data.projection.resize(n, dim * dim);
  data.phi.resize(n);
  Eigen::VectorXd x(dim), g(dim);
  for (int64_t i = 0; i < n; ++i) {
    for (int d = 0; d < dim; ++d) x(d) = rng.Uniform(-options.box, options.box);
    data.phi(i) = potential(x, &g);
    const int k = static_cast<int>(rng.UniformInt(max_k + 1));
    const Eigen::MatrixXd projection = RandomProjection(dim, k, &rng);
    data.x.row(i) = x.transpose();
    data.a.row(i) = g.transpose();
    data.u.row(i) = (projection * g).transpose();
    for (int r = 0; r < dim; ++r)
      for (int c = 0; c < dim; ++c)
        data.projection(i, r * dim + c) = projection(r, c);
  }
  return data;
}

struct TrajectoryOptions {
  int trajectories = 20;
  int steps = 30;  // samples per trajectory
  int dim = 3;
  double box = 1.0;  // starts uniform in [−box, box]^D
  double dt = 0.05;  // x_{t+1} = x_t + dt·N∇φ(x_t)
  unsigned seed = 1;
};

// Trajectories x_{t+1} = x_t + dt·u_t, u_t = N_j ∇φ(x_t), with one random
// constant orthogonal projection N_j per trajectory (k = 0 … D−1
// constraints). `u` holds the step per unit time (u_t), so that
// (x_{t+1} − x_t)ᵀ u_t = dt‖u_t‖².
inline Dataset MakeTrajectoryData(const PotentialFunction& potential,
                                  const TrajectoryOptions& options) {
  Random rng(options.seed);
  const int dim = options.dim;
  const int64_t n = static_cast<int64_t>(options.trajectories) * options.steps;
  Dataset data;
  data.path = "trajectories.csv";
  data.dim = dim;
  data.x.resize(n, dim);
  data.u.resize(n, dim);
  data.a.resize(n, dim);
  data.projection.resize(n, dim * dim);
  data.phi.resize(n);
  data.traj.resize(n);
  Eigen::VectorXd x(dim), g(dim);
  int64_t i = 0;
  for (int j = 0; j < options.trajectories; ++j) {
    for (int d = 0; d < dim; ++d) x(d) = rng.Uniform(-options.box, options.box);
    const int k = static_cast<int>(rng.UniformInt(dim));
    const Eigen::MatrixXd projection = RandomProjection(dim, k, &rng);
    for (int t = 0; t < options.steps; ++t, ++i) {
      data.phi(i) = potential(x, &g);
      const Eigen::VectorXd u = projection * g;
      data.x.row(i) = x.transpose();
      data.a.row(i) = g.transpose();
      data.u.row(i) = u.transpose();
      data.traj[i] = j;
      for (int r = 0; r < dim; ++r)
        for (int c = 0; c < dim; ++c)
          data.projection(i, r * dim + c) = projection(r, c);
      x += options.dt * u;
    }
  }
  return data;
}

// Three short sinusoid trajectories, a 5-centre basis and the trapezoid
// potential values along them: the small integrate problem of cost tests.
struct SmallTrajectoryProblem {
  Dataset data;
  GaussianRbf basis;
  std::vector<internal::TrajectoryRange> trajs;
  VectorXd values;
};

inline SmallTrajectoryProblem MakeSmallTrajectoryProblem() {
  TrajectoryOptions options;
  options.trajectories = 3;
  options.steps = 6;
  SmallTrajectoryProblem problem;
  problem.data = MakeTrajectoryData(SinusoidalPotential, options);
  problem.basis = GaussianRbf(internal::KMeansCentres(problem.data.x, 5), 0.6);
  problem.trajs = internal::SplitTrajectories(problem.data);
  problem.values = internal::IntegrateAlongTrajectories(
      problem.data, problem.trajs, IntegrationRule::kTrapezoid);
  return problem;
}

}  // namespace nullspace::test

#endif  // NULLSPACE_TESTS_POTENTIAL_SYNTHETIC_DATA_H_
