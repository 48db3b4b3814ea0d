// Checks that a data set can determine a model at all, before any solver
// runs: data that carry no information are an InputError naming the file,
// never a NaN, a crash or a silently meaningless model.
//
// `CheckTrainingData` rejects, with a message that says what is wrong:
//   - no samples, or no u columns;
//   - every action u_n zero (nothing was observed; with an unknown
//     projection such samples are also left out, so nothing would remain);
//   - with a known projection, every N_n zero (the constraints remove every
//     degree of freedom everywhere), or no sample whose N_n and u_n are both
//     non-zero;
//   - for trajectory methods, no trajectory with two or more samples;
//   - every sample at one and the same state (a model over the state space
//     has no length scale to be fitted with);
//   - states or actions whose magnitudes leave the range in which the
//     solvers' squared sums are representable (kSmallestScale …
//     kLargestScale): the data must be rescaled, and the message says by
//     how much.
// The rules are the same for every method and do not depend on the units
// of the data within that range. An action u_n counts as zero (no direction
// observed) when ‖u_n‖ <= kZeroActionRelative · max_m ‖u_m‖ (IsZeroAction),
// everywhere in the project.
// Degenerate but determined data (one sample, D = 1, fewer samples than
// parameters) pass: the solvers' regularisation decides them.
#ifndef NULLSPACE_DATASETS_TRAINING_CHECKS_H_
#define NULLSPACE_DATASETS_TRAINING_CHECKS_H_

#include <string>
#include <vector>

#include <nullspace/datasets/dataset.h>

namespace nullspace::internal {

// ‖u_n‖ <= kZeroActionRelative · max‖u‖ is a zero action.
inline constexpr double kZeroActionRelative = 1e-12;
// The magnitudes of states and actions the checks accept: their squares
// (and sums of many of them) stay normal doubles.
inline constexpr double kSmallestScale = 1e-100;
inline constexpr double kLargestScale = 1e100;

// ‖u_n‖ of every row, computed without overflow or underflow.
VectorXd ActionNorms(const ConstRowMatrixRef& u);
// The zero-action rule above, given ActionNorms and their maximum.
inline bool IsZeroAction(double norm, double largest) {
  return !(norm > kZeroActionRelative * largest) || !(norm > 0.0);
}

struct TrainingChecks {
  // The projection N is known and used (projection: known).
  bool known_projection = false;
  // The method integrates along trajectories (integrate).
  bool trajectories = false;
};

// Throws InputError naming `data.path` when the data cannot determine any
// model; see the header comment.
void CheckTrainingData(const Dataset& data, const TrainingChecks& checks);

// The magnitude rule alone, for data seen in chunks: `largest_u` and
// `largest_x` are the largest |u_nd| and |x_nd| over the file.
void CheckDataScale(const std::string& path, double largest_u,
                    double largest_x);

}  // namespace nullspace::internal

#endif  // NULLSPACE_DATASETS_TRAINING_CHECKS_H_
