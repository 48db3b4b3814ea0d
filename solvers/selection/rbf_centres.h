// Where the centres of a radial-basis model come from: given explicitly
// (C++ API, e.g. to recover a known generating model), or k-means++ over the
// training states with the problem file's `centres` count, or — for
// `centres: auto` — AutoCentreCount(equations, D) (solvers/selection/kmeans.h).
//
//   RbfCentresOptions options;            // options.centres for fixed ones
//   RbfCentres placed = PlaceRbfCentres(spec, data.x, equations, options);
#ifndef NULLSPACE_SOLVERS_SELECTION_RBF_CENTRES_H_
#define NULLSPACE_SOLVERS_SELECTION_RBF_CENTRES_H_

#include <cstdint>
#include <nlohmann/json.hpp>
#include <optional>
#include <string>

#include "solvers/selection/kmeans.h"
#include <nullspace/base/matrix.h>
#include <nullspace/datasets/dataset.h>
#include <nullspace/problems/problem_file.h>

namespace nullspace::internal {

struct RbfCentresOptions {
  // Fixed centres (K×D); when set, the problem's `centres` is ignored.
  std::optional<RowMatrix> centres;
  // k-means settings; the seed is replaced by the problem's `seed`.
  KMeansOptions kmeans;
};

struct RbfCentres {
  RowMatrix centres;   // K×D
  int requested = 0;   // the count asked of k-means (0: given)
  std::string source;  // "given", "k-means++" or "k-means++ (auto count)"
  double length_scale = 1.0;  // MeanNearestCentreDistance

  // One report line.
  std::string Describe() const;
};

// `points`: the training states (N×D, N >= 1); `equations`: the number of
// scalar equations the fit will have (for the auto count). Throws
// InputError naming spec.path when given centres have the wrong dimension.
RbfCentres PlaceRbfCentres(const ProblemSpec& spec,
                           const ConstRowMatrixRef& points, int64_t equations,
                           const RbfCentresOptions& options);

// The report line of methods that assume orthogonal projections (the
// unknown-projection residual, integrate): says so, and — when the data
// carry N columns — warns if some N_n is not symmetric (W ≠ I).
std::string OrthogonalProjectionNote(const Dataset& data);

}  // namespace nullspace::internal

#endif  // NULLSPACE_SOLVERS_SELECTION_RBF_CENTRES_H_
