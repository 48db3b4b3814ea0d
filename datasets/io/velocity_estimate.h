// Velocities from recorded positions (the problem file's `u: derivative`,
// docs/recordings.md): within each trajectory, the derivative at t_n of the
// quadratic through three neighbouring samples — central (n−1, n, n+1) inside,
// one-sided (the first or last three) at the ends, two samples giving their
// difference quotient — so the estimate is exact for positions quadratic in
// t, on any spacing of the times. An optional moving average of `window`
// samples (odd), centred and cut at the trajectory's ends, then smooths the
// estimates: ũ_n = mean of u_m over |m − n| ≤ window/2 within the
// trajectory.
#ifndef NULLSPACE_DATASETS_IO_VELOCITY_ESTIMATE_H_
#define NULLSPACE_DATASETS_IO_VELOCITY_ESTIMATE_H_

#include <nullspace/base/matrix.h>
#include <nullspace/datasets/dataset.h>

namespace nullspace {

// dx/dt of `data` (x and t needed; trajectories are the runs of equal
// `traj`, or the whole data set without one). Throws InputError naming the
// file and line when the times do not increase within a trajectory, a
// trajectory has fewer than 2 samples, or a trajectory id comes back after
// another one.
RowMatrix EstimateVelocities(const Dataset& data, int window = 1);

}  // namespace nullspace

#endif  // NULLSPACE_DATASETS_IO_VELOCITY_ESTIMATE_H_
