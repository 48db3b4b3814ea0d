// Learning a policy from raw commands, and from a learnt constraint.
//
// `observations: raw` (methods policy and potential): the u columns hold the
// raw command u = u_task + N a. Three stages, each reported:
//   1. component learning (solvers/methods/component_fit.h) gives v̂(x) ≈ N a;
//   2. constraint learning on v̂ (solvers/methods/constraint_fit.h, the
//   problem's
//      `constraint:` section) gives N̂(x) = I − AᵀA;
//   3. the method runs with projection known: N_n = N̂(x_n) and the
//      null-space observation N̂_n u_n (the task part, in A's row space,
//      is removed; the raw command is used rather than the smoothed v̂).
// Stages 1 and 2 choose their own centres, widths and regularisation (the
// problem's `model:` section is the policy's); they share `solver:` and
// `seed`.
//
// `projection: FILE.json` (a model file of method constraint): N_n =
// N̂(x_n) of that model, projection known.
#ifndef NULLSPACE_SOLVERS_METHODS_RAW_PIPELINE_H_
#define NULLSPACE_SOLVERS_METHODS_RAW_PIPELINE_H_

#include <nlohmann/json.hpp>
#include <string>

#include <nullspace/datasets/dataset.h>
#include <nullspace/problems/problem_file.h>
#include <nullspace/solvers/solve.h>

namespace nullspace::internal {

struct PreparedData {
  Dataset data;  // u and N columns as the method sees them
  std::string report;
  nlohmann::json stages = nlohmann::json::object();  // for "training"
};

// True for `observations: raw` and for `projection: FILE.json`.
bool UsesLearntProjection(const ProblemSpec& spec);

// The two cases above: prepares the data (below), then Solve() with the
// projection known; the stages' lines come first in the report and the
// model's "training" gets "stages". Throws InputError for methods other than
// policy and potential.
SolveResult SolveWithLearntProjection(const ProblemSpec& spec,
                                      const Dataset& data);

PreparedData LearnProjectionFromRaw(const ProblemSpec& spec,
                                    const Dataset& data);

// Throws InputError when the file is not a constraint model of the data's
// dimension.
PreparedData ApplyConstraintModel(const ProblemSpec& spec, const Dataset& data);

}  // namespace nullspace::internal

#endif  // NULLSPACE_SOLVERS_METHODS_RAW_PIPELINE_H_
