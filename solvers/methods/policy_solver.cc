// method: policy — a general policy a(x) fitted with the known-projection
// residual N_n a(x_n) − u_n or, with unknown projections, the inconsistency
// residual û_nᵀa(x_n) − ‖u_n‖ (solvers/methods/policy_residuals.h,
// solvers/methods/policy_fit.h).
#include <algorithm>
#include <cstdint>
#include <cstring>
#include <numeric>
#include <string>
#include <vector>

#include "solvers/methods/method_solvers.h"
#include "solvers/methods/policy_fit.h"
#include "solvers/methods/policy_residuals.h"
#include "solvers/selection/rbf_centres.h"
#include <nullspace/base/error.h>
#include <nullspace/solvers/selection/model_size_check.h>

namespace nullspace::internal {
namespace {

// A hash of a row's values (+0 and −0 alike, as == compares them).
uint64_t HashRow(const double* values, Eigen::Index count, uint64_t h) {
  for (Eigen::Index i = 0; i < count; ++i) {
    const double v = values[i] == 0.0 ? 0.0 : values[i];
    uint64_t bits = 0;
    std::memcpy(&bits, &v, sizeof(bits));
    h = (h ^ bits) * 0x100000001b3ULL;
    h ^= h >> 29;
  }
  return h;
}

// Rows that repeat another row exactly (same x and u): the rows sorted by
// a hash of their values and then the values, equal neighbours counted.
// (Grouping the states first built a group per state: 7 % of a 10⁵-sample
// solve.)
int64_t CountDuplicateSamples(const Dataset& data) {
  const int64_t n = data.size();
  const Eigen::Index dim = data.x.cols();
  std::vector<uint64_t> hash(static_cast<size_t>(n));
  for (int64_t r = 0; r < n; ++r) {
    hash[r] =
        HashRow(data.u.row(r).data(), dim,
                HashRow(data.x.row(r).data(), dim, 0xcbf29ce484222325ULL));
  }
  auto compare = [&](int64_t a, int64_t b) {
    for (const DataMatrix* m : {&data.x, &data.u}) {
      for (Eigen::Index c = 0; c < dim; ++c) {
        const double va = (*m)(a, c), vb = (*m)(b, c);
        if (va != vb) return va < vb ? -1 : 1;
      }
    }
    return 0;
  };
  std::vector<int64_t> order(static_cast<size_t>(n));
  std::iota(order.begin(), order.end(), int64_t{0});
  std::sort(order.begin(), order.end(), [&](int64_t a, int64_t b) {
    if (hash[a] != hash[b]) return hash[a] < hash[b];
    return compare(a, b) < 0;
  });
  int64_t duplicates = 0;
  for (int64_t i = 1; i < n; ++i) {
    if (hash[order[i]] == hash[order[i - 1]] &&
        compare(order[i], order[i - 1]) == 0) {
      ++duplicates;
    }
  }
  return duplicates;
}

}  // namespace

SolveResult SolvePolicy(const ProblemSpec& spec, const Dataset& data,
                        ProjectionMode projection) {
  const bool known = projection == ProjectionMode::kKnown;
  const PolicyResiduals residuals =
      known ? KnownProjectionResiduals(data) : InconsistencyResiduals(data);
  if (residuals.size() == 0) {
    ThrowInputError(data.path,
                    "every observation u is zero: the data cannot determine "
                    "a policy");
  }
  const PolicyFitOptions options = PolicyFitOptionsFromSpec(spec);
  if (options.type == ModelType::kRbf) {
    CheckNormalEquationsFit(
        spec, PolicyCentreCount(options, residuals.rows.rows(), data.dim),
        residuals.size(), data.dim);
  }
  const PolicyFit fit = FitPolicy(residuals, options);
  const int64_t duplicates = CountDuplicateSamples(data);

  SolveResult result;
  result.model.method = Method::kPolicy;
  result.model.projection =
      known ? ProjectionMode::kKnown : ProjectionMode::kUnknown;
  result.model.model = fit.model;
  result.model.hyperparameters = fit.Hyperparameters();
  result.model.training = {{"samples", data.size()},
                           {"fitted_samples", fit.samples},
                           {"zero_actions_left_out", residuals.left_out},
                           {"duplicate_samples", duplicates},
                           {"training_rms", fit.training_rms},
                           {"converged", fit.converged}};
  result.model.training.update(fit.training);
  std::string report =
      std::string("method: policy, projection ") +
      (known ? "known (residual N a − u)" : "unknown (residual ûᵀa − ‖u‖)") +
      ", " + std::to_string(data.size()) + " samples in " + data.path + "\n";
  if (!known) report += OrthogonalProjectionNote(data);
  if (residuals.left_out > 0) {
    report += "  warning: " + std::to_string(residuals.left_out) +
              " samples have u = 0 (no direction) and were left out\n";
  }
  if (duplicates > 0) {
    report += "  warning: " + std::to_string(duplicates) +
              " samples repeat an earlier sample exactly\n";
  }
  result.report = report + fit.report;
  result.converged = fit.converged;
  return result;
}

}  // namespace nullspace::internal
