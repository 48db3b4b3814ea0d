#include "datasets/simulation/simulation_util.h"

#include <Eigen/Cholesky>
#include <cmath>

#include <nullspace/base/error.h>

namespace nullspace::internal {

void CheckSimulationOptions(const std::string& what, int dim,
                            const Policy& policy, int trajectories, int steps,
                            double dt, const Eigen::VectorXd& start_low,
                            const Eigen::VectorXd& start_high, double noise) {
  auto fail = [&](const std::string& message) {
    throw InputError(what + ": " + message);
  };
  if (dim < 1) fail("the state needs at least one dimension");
  if (policy.dim() != dim) {
    fail("the policy has " + std::to_string(policy.dim()) +
         " dimensions but the state has " + std::to_string(dim));
  }
  if (trajectories < 1) fail("need at least one trajectory");
  if (steps < 1) fail("need at least one step per trajectory");
  if (!(dt > 0) || !std::isfinite(dt)) fail("the time step must be positive");
  if (start_low.size() != dim || start_high.size() != dim) {
    fail("the start box needs " + std::to_string(dim) + " bounds per side");
  }
  if (!start_low.allFinite() || !start_high.allFinite() ||
      (start_high.array() < start_low.array()).any()) {
    fail("the start box needs finite bounds with low ≤ high");
  }
  if (!(noise >= 0) || !std::isfinite(noise)) fail("noise must be ≥ 0");
  if (static_cast<double>(trajectories) * steps > 2e9) {
    fail("too many samples");
  }
}

void CheckRmrcWeight(const Eigen::MatrixXd& weight, int dim) {
  if (weight.size() > 0 &&
      (weight.rows() != dim || weight.cols() != dim ||
       !weight.isApprox(weight.transpose(), 0) ||
       Eigen::LLT<Eigen::MatrixXd>(weight).info() != Eigen::Success)) {
    throw InputError(
        "rmrc: the weight W must be a symmetric positive definite " +
        std::to_string(dim) + "×" + std::to_string(dim) + " matrix");
  }
}

Dataset AllocateDataset(int dim, int64_t samples, bool with_phi) {
  Dataset data;
  data.path = "(generated)";
  data.dim = dim;
  data.x.resize(samples, dim);
  data.u.resize(samples, dim);
  data.a.resize(samples, dim);
  data.projection.resize(samples, dim * dim);
  data.traj.resize(static_cast<size_t>(samples));
  data.t.resize(samples);
  if (with_phi) data.phi.resize(samples);
  return data;
}

void StoreSample(int64_t n, int64_t traj, double t, const Eigen::VectorXd& x,
                 const Eigen::VectorXd& u, const Eigen::MatrixXd& projection,
                 const Eigen::VectorXd& a, const Policy& policy,
                 Dataset* data) {
  const int d = data->dim;
  data->traj[static_cast<size_t>(n)] = traj;
  data->t[n] = t;
  data->x.row(n) = x.transpose();
  data->u.row(n) = u.transpose();
  data->a.row(n) = a.transpose();
  for (int r = 0; r < d; ++r) {
    for (int c = 0; c < d; ++c)
      data->projection(n, r * d + c) = projection(r, c);
  }
  if (data->has_phi()) data->phi[n] = policy.Potential(x);
}

void CheckFinite(const Eigen::VectorXd& v, const char* what, int64_t traj,
                 int step) {
  if (!v.allFinite()) {
    throw InputError(std::string("the simulation diverged: ") + what +
                     " is not finite in trajectory " + std::to_string(traj) +
                     " at step " + std::to_string(step) +
                     " (reduce dt or the gains)");
  }
}

Eigen::VectorXd ObservedAction(const Eigen::MatrixXd& projection,
                               const Eigen::VectorXd& action, double noise,
                               Random* rng) {
  Eigen::VectorXd u = projection * action;
  if (noise > 0) {
    for (Eigen::Index i = 0; i < u.size(); ++i) u[i] += noise * rng->Normal();
  }
  return u;
}

void Rk4Substeps(const ArmDynamics::AccelerationFunction& closed_loop, double t,
                 double h, int substeps, int64_t traj, int step,
                 Eigen::VectorXd* q, Eigen::VectorXd* qdot) {
  for (int s = 0; s < substeps; ++s) {
    ArmDynamics::Rk4Step(closed_loop, t + s * h, h, q, qdot);
  }
  CheckFinite(*q, "the joint positions", traj, step);
  CheckFinite(*qdot, "the joint velocities", traj, step);
}

}  // namespace nullspace::internal
