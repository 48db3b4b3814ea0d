#include "datasets/simulation/presets.h"

#include <cmath>

#include "datasets/simulation/simulation_util.h"
#include <nullspace/base/error.h>
#include <nullspace/base/random.h>
#include <nullspace/datasets/simulation/null_space_projection.h>
#include <nullspace/datasets/simulation/planar_arm.h>

namespace nullspace {

const char* SeedPotentialName(SeedPotential potential) {
  switch (potential) {
    case SeedPotential::kQuadratic:
      return "quadratic";
    case SeedPotential::kSinusoidal:
      return "sinusoidal";
  }
  return "?";
}

SeedPotential ParseSeedPotential(const std::string& name) {
  for (SeedPotential p :
       {SeedPotential::kQuadratic, SeedPotential::kSinusoidal}) {
    if (name == SeedPotentialName(p)) return p;
  }
  throw InputError("unknown potential '" + name +
                   "' (expected quadratic or sinusoidal)");
}

GenerateSpec SeedExperimentSpec(const SeedExperimentOptions& options) {
  GenerateSpec spec;
  spec.link_lengths = {1.0, 1.0, 1.0};
  const bool quadratic = options.potential == SeedPotential::kQuadratic;
  spec.policy.kind =
      quadratic ? PolicyKind::kQuadratic : PolicyKind::kSinusoidal;
  spec.policy.centre = Eigen::Vector3d::Constant(quadratic ? 0.5 : 0.0);
  spec.policy.weights = Eigen::Vector3d::Ones();
  spec.policy.amplitude = 0.5;
  spec.policy.frequency = 2.0;
  spec.control = ControlKind::kRmrc;
  RmrcOptions& rmrc = spec.rmrc;
  rmrc.trajectories = options.trajectories;
  rmrc.steps = options.steps;
  rmrc.dt = options.dt;
  rmrc.noise = options.noise;
  rmrc.seed = options.seed;
  rmrc.start_low = spec.policy.centre.array() - 1.0;
  rmrc.start_high = spec.policy.centre.array() + 1.0;
  rmrc.schedule.kind = ScheduleKind::kFixed;
  rmrc.schedule.constraints = {"hand", "wrist", "elbow", "none"};
  rmrc.tracking = false;
  return spec;
}

Dataset GenerateSeedExperiment(const SeedExperimentOptions& options) {
  return GenerateFromSpec(SeedExperimentSpec(options));
}

Dataset GenerateToy(const ToyOptions& options) {
  if (options.samples < 1) throw InputError("toy: need at least one sample");
  if (!(options.noise >= 0) || !std::isfinite(options.noise)) {
    throw InputError("toy: noise must be ≥ 0");
  }
  const std::unique_ptr<Policy> policy = MakeToyPolicy(options.policy);
  Random rng(options.seed);
  Random noise_rng(NoiseSeed(options.seed));
  Dataset data =
      internal::AllocateDataset(2, options.samples, policy->has_potential());
  data.traj.clear();
  data.t.resize(0);
  NullSpaceProjection projector;
  Eigen::MatrixXd constraint(1, 2);
  for (int n = 0; n < options.samples; ++n) {
    const Eigen::Vector2d x(rng.Uniform(-1.0, 1.0), rng.Uniform(-1.0, 1.0));
    constraint << rng.Uniform(), rng.Uniform();
    projector.Compute(constraint);
    const Eigen::VectorXd a = policy->Action(x);
    Eigen::VectorXd u = projector.projection() * a;
    for (int i = 0; i < 2; ++i) u[i] += options.noise * noise_rng.Normal();
    data.x.row(n) = x.transpose();
    data.u.row(n) = u.transpose();
    data.a.row(n) = a.transpose();
    const Eigen::MatrixXd& p = projector.projection();
    data.projection.row(n) << p(0, 0), p(0, 1), p(1, 0), p(1, 1);
    if (data.has_phi()) data.phi[n] = policy->Potential(x);
  }
  return data;
}

Dataset GenerateRevisits(const RevisitOptions& options) {
  if (options.dim < 2) throw InputError("revisit: --dim must be at least 2");
  const int visits = options.visits > 0 ? options.visits : options.dim + 1;
  if (options.points < 1 || options.visits < 0) {
    throw InputError("revisit: need at least one point and one visit");
  }
  if (!(options.noise >= 0) || !std::isfinite(options.noise)) {
    throw InputError("revisit: noise must be ≥ 0");
  }
  const int dim = options.dim;
  const std::unique_ptr<Policy> policy = MakePolicy(options.policy, dim);
  Random rng(options.seed);
  Random noise_rng(NoiseSeed(options.seed));
  Dataset data = internal::AllocateDataset(
      dim, int64_t{options.points} * visits, policy->has_potential());
  NullSpaceProjection projector;
  int64_t n = 0;
  for (int p = 0; p < options.points; ++p) {
    Eigen::VectorXd x(dim);
    for (int d = 0; d < dim; ++d) x[d] = rng.Uniform(-1.0, 1.0);
    const Eigen::VectorXd a = policy->Action(x);
    for (int v = 0; v < visits; ++v, ++n) {
      const int rank = 1 + static_cast<int>(rng.Uniform() * (dim - 1));
      Eigen::MatrixXd constraint(rank, dim);
      for (int i = 0; i < rank; ++i) {
        for (int d = 0; d < dim; ++d) constraint(i, d) = rng.Normal();
      }
      projector.Compute(constraint);
      Eigen::VectorXd u = projector.projection() * a;
      for (int d = 0; d < dim; ++d) u[d] += options.noise * noise_rng.Normal();
      internal::StoreSample(n, p, v, x, u, projector.projection(), a, *policy,
                            &data);
    }
  }
  return data;
}

}  // namespace nullspace
