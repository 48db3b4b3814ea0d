// Internal helpers shared by the simulators (not part of the public API).
#ifndef NULLSPACE_DATASETS_SIMULATION_SIMULATION_UTIL_H_
#define NULLSPACE_DATASETS_SIMULATION_SIMULATION_UTIL_H_

#include <Eigen/Core>
#include <cstdint>
#include <string>

#include <nullspace/base/random.h>
#include <nullspace/datasets/dataset.h>
#include <nullspace/datasets/simulation/arm_dynamics.h>
#include <nullspace/datasets/simulation/policy.h>

namespace nullspace::internal {

// Checks the shared options; throws InputError naming `what`.
void CheckSimulationOptions(const std::string& what, int dim,
                            const Policy& policy, int trajectories, int steps,
                            double dt, const Eigen::VectorXd& start_low,
                            const Eigen::VectorXd& start_high, double noise);

// Throws InputError unless `weight` (RmrcOptions::weight) is empty or a
// symmetric positive definite dim × dim matrix.
void CheckRmrcWeight(const Eigen::MatrixXd& weight, int dim);

// Allocates every column of a data set of `samples` rows.
Dataset AllocateDataset(int dim, int64_t samples, bool with_phi);

// Writes sample `n`: x, u, N, a, phi, traj, t.
void StoreSample(int64_t n, int64_t traj, double t, const Eigen::VectorXd& x,
                 const Eigen::VectorXd& u, const Eigen::MatrixXd& projection,
                 const Eigen::VectorXd& a, const Policy& policy, Dataset* data);

// Throws InputError when a state or action is not finite.
void CheckFinite(const Eigen::VectorXd& v, const char* what, int64_t traj,
                 int step);

// The recorded action u = N a, plus noise·𝒩(0, 1) on every joint when
// noise > 0.
Eigen::VectorXd ObservedAction(const Eigen::MatrixXd& projection,
                               const Eigen::VectorXd& action, double noise,
                               Random* rng);

// A force-controlled sample interval: `substeps` RK4 steps of length h from
// time t, then (q, q̇) checked to be finite (InputError naming traj, step).
void Rk4Substeps(const ArmDynamics::AccelerationFunction& closed_loop, double t,
                 double h, int substeps, int64_t traj, int step,
                 Eigen::VectorXd* q, Eigen::VectorXd* qdot);

}  // namespace nullspace::internal

#endif  // NULLSPACE_DATASETS_SIMULATION_SIMULATION_UTIL_H_
