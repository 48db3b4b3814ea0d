// An up-front check that a model's normal equations fit in this machine's
// memory, before k-means or any accumulation allocates them: `centres:
// 200001` used to be clamped to the number of samples and then to allocate
// K² doubles per thread (~80 GB at 10⁵ samples) until the system killed
// the process. The error names the problem file's `model.centres` line and
// the memory the model would need:
//
//   error: problem.yaml:7: model.centres: 200001 centres (100000 states
//   at most) give 100000 weights, whose normal equations need
//   298 GiB (4 copies of 100000² doubles); this machine has 24 GiB: ask
//   for fewer centres (or centres: auto)
//
//   CheckNormalEquationsFit(spec, requested, samples, weights_per_centre);
#ifndef NULLSPACE_SOLVERS_SELECTION_MODEL_SIZE_CHECK_H_
#define NULLSPACE_SOLVERS_SELECTION_MODEL_SIZE_CHECK_H_

#include <cstdint>
#include <string>

#include <nullspace/problems/problem_file.h>

namespace nullspace {

// Bytes the normal equations of `weights` parameters need on `threads`
// accumulation threads: one P×P sum per thread, the merged sum and its
// Cholesky factor.
double NormalEquationsBytes(int64_t weights, int threads);

// Physical memory of this machine in bytes (0 when unknown).
double PhysicalMemoryBytes();

// The 1-based line of a dotted key ("model.centres") in the YAML file at
// `path`; 0 when the file or key cannot be read.
int64_t ProblemKeyLine(const std::string& path, const std::string& key);

// Throws InputError (spec.path, the line of model.centres) when `centres`
// centres — at most `samples` of them are placed, k-means++ needs distinct
// states — of `weights_per_centre` weights each need more memory for their
// normal equations than the machine has.
void CheckNormalEquationsFit(const ProblemSpec& spec, int64_t centres,
                             int64_t samples, int weights_per_centre);

}  // namespace nullspace

#endif  // NULLSPACE_SOLVERS_SELECTION_MODEL_SIZE_CHECK_H_
