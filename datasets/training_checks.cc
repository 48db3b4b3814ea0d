#include "datasets/training_checks.h"

#include <cmath>
#include <cstdio>
#include <string>

#include <nullspace/base/error.h>

namespace nullspace::internal {
namespace {

std::string Magnitude(double value) {
  char text[32];
  std::snprintf(text, sizeof(text), "%.3g", value);
  return text;
}

// Throws when `largest` (the largest |value| of the data's `what`, named
// `symbol`) is outside kSmallestScale … kLargestScale.
void CheckScale(const std::string& path, double largest, const char* what,
                const char* symbol) {
  const bool too_large = largest > kLargestScale;
  if (!too_large && !(largest > 0.0 && largest < kSmallestScale)) return;
  ThrowInputError(
      path,
      std::string("the ") + what + " are too " +
          (too_large ? "large" : "small") + " for double precision (largest |" +
          symbol + "| " + Magnitude(largest) +
          (too_large ? ", at most " + Magnitude(kLargestScale) + " accepted"
                     : ", at least " + Magnitude(kSmallestScale) + " needed") +
          "): rescale " + symbol + " (change its units)");
}

double LargestMagnitude(const ConstRowMatrixRef& m) {
  return m.size() > 0 ? m.cwiseAbs().maxCoeff() : 0.0;
}

}  // namespace

void CheckDataScale(const std::string& path, double largest_u,
                    double largest_x) {
  CheckScale(path, largest_u, "actions", "u");
  CheckScale(path, largest_x, "states", "x");
}

VectorXd ActionNorms(const ConstRowMatrixRef& u) {
  VectorXd norms(u.rows());
  for (Eigen::Index i = 0; i < u.rows(); ++i) norms(i) = u.row(i).stableNorm();
  return norms;
}

void CheckTrainingData(const Dataset& data, const TrainingChecks& checks) {
  if (data.size() == 0) ThrowInputError(data.path, "no samples to learn from");
  if (!data.has_u()) {
    ThrowInputError(data.path, "no action columns u1…uD (needed for training)");
  }
  const int64_t n = data.size();
  const VectorXd norms = ActionNorms(data.u);
  const double largest = norms.maxCoeff();
  int64_t moving = 0;  // samples with u ≠ 0
  for (int64_t i = 0; i < n; ++i) {
    moving += IsZeroAction(norms(i), largest) ? 0 : 1;
  }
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
      useful += has_n && !IsZeroAction(norms(i), largest) ? 1 : 0;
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
  CheckDataScale(data.path, LargestMagnitude(data.u), LargestMagnitude(data.x));
  // One state: spread of x negligible against its size in every column.
  const double spread =
      (data.x.colwise().maxCoeff() - data.x.colwise().minCoeff()).maxCoeff();
  const double size = data.x.cwiseAbs().maxCoeff();
  if (!(spread > 1e-12 * size) || !(spread > 0.0)) {
    ThrowInputError(data.path,
                    "every sample is at the same state x: the data cannot "
                    "determine a model over the state space (record "
                    "demonstrations at different states)");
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

}  // namespace nullspace::internal
