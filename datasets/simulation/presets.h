// Ready-made data sets with known ground truth, for the command line
// (`nullspace generate seed|toy`) and for other components' tests.
//
// Seed experiment (Howard & Vijayakumar 2007, §3): a three-link planar arm
// with unit links, state x = q ∈ R³, kinematic control with one constraint
// per trajectory drawn from {hand, wrist, elbow, none}, u_task = 0, and
// trajectories q_{t+1} = q_t + dt·N(q_t)∇φ(q_t) from random starts. The
// potential is
//   quadratic   φ = −½‖q − c‖², c = (0.5, 0.5, 0.5), starts c + U[−1, 1]³
//   sinusoidal  φ = ½ Σ_{i<3} sin(2q_i) cos(2q_{i+1}), starts U[−1, 1]³
// With the defaults (40 trajectories × 40 steps, dt = 0.05) an unconstrained
// trajectory covers ~85% of its way to the quadratic's maximum, so samples
// span the start box with informative gradients.
//
// Toy (CCL library, design notes §4): `samples` points x ~ U[−1, 1]², each
// with its own random constraint A ~ U[0, 1]^{1×2}, N = I − A⁺A and
// u = N a(x) + noise·ε (ε standard normal), for the three toy policies of
// policy.h. No traj or t columns: the points are independent.
//
//   Dataset train = GenerateSeedExperiment({});
//   SeedExperimentOptions test_options;
//   test_options.seed = 2;
//   Dataset test = GenerateSeedExperiment(test_options);
//   Dataset toy = GenerateToy({ToyPolicy::kLimitCycle});
#ifndef NULLSPACE_DATASETS_SIMULATION_PRESETS_H_
#define NULLSPACE_DATASETS_SIMULATION_PRESETS_H_

#include <cstdint>
#include <memory>
#include <string>

#include <nullspace/datasets/dataset.h>
#include <nullspace/datasets/simulation/generate_spec.h>
#include <nullspace/datasets/simulation/policy.h>
#include <nullspace/datasets/simulation/rmrc_simulation.h>

namespace nullspace {

enum class SeedPotential { kQuadratic, kSinusoidal };
const char* SeedPotentialName(SeedPotential potential);
SeedPotential ParseSeedPotential(const std::string& name);  // InputError

// The trajectories of a preset (the seed experiment, raw_presets.h).
struct TrajectoryPresetOptions {
  // Seed of the random numbers; use another one for a test set.
  uint64_t seed = 1;
  // Number of trajectories and samples per trajectory.
  int trajectories = 40;
  int steps = 40;
  // Time step of x_{t+1} = x_t + dt·u_t.
  double dt = 0.05;
  // Standard deviation of Gaussian noise on the recorded u.
  double noise = 0;
};

struct SeedExperimentOptions : TrajectoryPresetOptions {
  // The potential φ whose gradient is the null-space policy.
  SeedPotential potential = SeedPotential::kQuadratic;
};

// The seed experiment as a full spec (for variations: other schedules,
// tracking, force control, …).
GenerateSpec SeedExperimentSpec(const SeedExperimentOptions& options);

Dataset GenerateSeedExperiment(const SeedExperimentOptions& options);

struct ToyOptions {
  // One of the CCL toy's policies.
  ToyPolicy policy = ToyPolicy::kLinear;
  // Seed of the random numbers; use another one for a test set.
  uint64_t seed = 1;
  // Number of points.
  int samples = 500;
  // Standard deviation of Gaussian noise on u (CCL: 0.01).
  double noise = 0.01;
};

Dataset GenerateToy(const ToyOptions& options);

// Revisits (issue 21): `points` states x ~ U[−1, 1]^dim, each visited
// `visits` times under a constraint of its own, A ~ N(0, 1)^{k×dim} with k
// uniform in 1…dim−1, N = I − A⁺A, u = N a(x) + noise·ε; traj is the point,
// t the visit. Rows of one point share their state exactly, so Euclid
// reconstruction (`method: euclid`, tolerance 0) sees every point under
// `visits` different constraints: a point is resolved in full when its
// observations span R^dim, which needs visits ≥ dim (default dim + 1).
struct RevisitOptions {
  PolicySpec policy;  // any policy of datasets/simulation/generate_spec.h
  int dim = 3;
  int points = 200;
  int visits = 0;  // 0: dim + 1
  double noise = 0.0;
  uint64_t seed = 1;
};
Dataset GenerateRevisits(const RevisitOptions& options);

}  // namespace nullspace

#endif  // NULLSPACE_DATASETS_SIMULATION_PRESETS_H_
