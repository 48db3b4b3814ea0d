#include "datasets/presets.h"

#include <cmath>

#include "base/error.h"
#include "datasets/null_space_projection.h"
#include "datasets/planar_arm.h"
#include "datasets/random.h"
#include "datasets/simulation_util.h"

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

}  // namespace nullspace
