#include "datasets/training_checks.h"

#include <string>

#include "base/error.h"

namespace nullspace {

void CheckTrainingData(const Dataset& data, const TrainingChecks& checks) {
  if (data.size() == 0) ThrowInputError(data.path, "no samples to learn from");
  if (!data.has_u()) {
    ThrowInputError(data.path, "no action columns u1…uD (needed for training)");
  }
  const int64_t n = data.size();
  int64_t moving = 0;  // samples with u ≠ 0
  for (int64_t i = 0; i < n; ++i) moving += data.u.row(i).isZero(0.0) ? 0 : 1;
  if (moving == 0) {
    ThrowInputError(data.path,
                    "every action u is zero: the data show no motion to learn "
                    "a policy from (check the u columns)");
  }
  if (checks.known_projection && data.has_projection()) {
    int64_t open = 0;    // samples with N ≠ 0
    int64_t useful = 0;  // samples with N ≠ 0 and u ≠ 0
    for (int64_t i = 0; i < n; ++i) {
      const bool has_n = !data.projection.row(i).isZero(0.0);
      open += has_n ? 1 : 0;
      useful += has_n && !data.u.row(i).isZero(0.0) ? 1 : 0;
    }
    if (open == 0) {
      ThrowInputError(data.path,
                      "every projection N is zero: the constraints remove "
                      "every degree of freedom, so no policy can be seen");
    }
    if (useful == 0) {
      ThrowInputError(data.path,
                      "no sample has both a non-zero projection N and a "
                      "non-zero action u: nothing to learn from");
    }
  }
  if (checks.trajectories && data.has_traj()) {
    bool pair = false;
    for (int64_t i = 1; i < n && !pair; ++i) {
      pair = data.traj[static_cast<size_t>(i)] ==
             data.traj[static_cast<size_t>(i - 1)];
    }
    if (!pair) {
      ThrowInputError(data.path,
                      "no trajectory has two consecutive samples: "
                      "integration needs at least one step");
    }
  }
}

}  // namespace nullspace
