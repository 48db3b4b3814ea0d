#include "solvers/selection/rbf_centres.h"

#include <algorithm>
#include <cmath>
#include <cstdio>

#include <nullspace/base/error.h>
#include <nullspace/datasets/dataset.h>
#include <nullspace/solvers/selection/model_size_check.h>

namespace nullspace::internal {

RbfCentres PlaceRbfCentres(const ProblemSpec& spec,
                           const ConstRowMatrixRef& points, int64_t equations,
                           const RbfCentresOptions& options) {
  RbfCentres placed;
  if (options.centres) {
    if (options.centres->cols() != points.cols() ||
        options.centres->rows() < 1) {
      ThrowInputError(spec.path, "the given centres must be K×" +
                                     std::to_string(points.cols()));
    }
    placed.centres = *options.centres;
    placed.source = "given";
  } else {
    KMeansOptions kmeans = options.kmeans;
    kmeans.seed = spec.seed;
    kmeans.threads = spec.solver.threads;
    placed.requested =
        spec.model.centres
            ? *spec.model.centres
            : AutoCentreCount(equations, static_cast<int>(points.cols()));
    if (placed.requested < 1) {
      ThrowInputError(spec.path, "model.centres must be at least 1");
    }
    CheckNormalEquationsFit(spec, placed.requested, points.rows(), 1);
    placed.centres = KMeansCentres(points, placed.requested, kmeans);
    placed.source = spec.model.centres ? "k-means++" : "k-means++ (auto count)";
  }
  placed.length_scale = MeanNearestCentreDistance(placed.centres, points);
  if (!placed.centres.allFinite() || !std::isfinite(placed.length_scale)) {
    ThrowInputError(spec.data.empty() ? spec.path : spec.data,
                    "the states are too large to place basis centres "
                    "(distances overflow); rescale the data");
  }
  return placed;
}

std::string RbfCentres::Describe() const {
  char line[256];
  std::snprintf(line, sizeof(line),
                "centres: %lld from %s%s, mean nearest-centre distance %.6g\n",
                static_cast<long long>(centres.rows()), source.c_str(),
                (requested > 0 && requested != centres.rows())
                    ? " (fewer distinct states than requested)"
                    : "",
                length_scale);
  return line;
}

std::string OrthogonalProjectionNote(const Dataset& data) {
  std::string note = "assumes orthogonal projections (N symmetric, W = I)\n";
  if (!data.has_projection()) return note;
  double worst = 0.0;
  for (int64_t n = 0; n < data.size(); ++n) {
    const auto projection = data.Projection(n);
    worst = std::max(
        worst, (projection - projection.transpose()).cwiseAbs().maxCoeff());
  }
  if (worst > 1e-8) {
    char line[256];
    std::snprintf(line, sizeof(line),
                  "WARNING: the data's N columns are not symmetric (largest "
                  "|N - N^T| %.3g): the residual is biased; use projection: "
                  "known\n",
                  worst);
    note += line;
  }
  return note;
}

}  // namespace nullspace::internal
