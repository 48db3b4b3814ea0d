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
//   - for trajectory methods, no trajectory with two or more samples.
// Degenerate but determined data (one sample, one state, D = 1, fewer
// samples than parameters) pass: the solvers' regularisation decides them.
#ifndef NULLSPACE_DATASETS_TRAINING_CHECKS_H_
#define NULLSPACE_DATASETS_TRAINING_CHECKS_H_

#include "datasets/dataset.h"

namespace nullspace {

struct TrainingChecks {
  // The projection N is known and used (projection: known).
  bool known_projection = false;
  // The method integrates along trajectories (integrate).
  bool trajectories = false;
};

// Throws InputError naming `data.path` when the data cannot determine any
// model; see the header comment.
void CheckTrainingData(const Dataset& data, const TrainingChecks& checks);

}  // namespace nullspace

#endif  // NULLSPACE_DATASETS_TRAINING_CHECKS_H_
