#include "solvers/hyperparameter_search.h"

#include <glog/logging.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>
#include <numeric>
#include <random>

#include "base/error.h"
#include "solvers/linear_least_squares.h"

namespace nullspace {

std::vector<char> HeldOutMask(int64_t samples, double fraction, unsigned seed) {
  std::vector<char> mask(samples, 0);
  if (samples < 2) return mask;
  int64_t count = static_cast<int64_t>(std::llround(fraction * samples));
  count = std::clamp<int64_t>(count, 1, samples - 1);
  std::vector<int64_t> order(samples);
  std::iota(order.begin(), order.end(), 0);
  std::mt19937_64 rng(seed);
  std::shuffle(order.begin(), order.end(), rng);
  for (int64_t i = 0; i < count; ++i) mask[order[i]] = 1;
  return mask;
}

std::vector<char> HeldOutMask(const std::vector<int64_t>& groups,
                              double fraction, unsigned seed) {
  std::vector<int64_t> ids = groups;
  std::sort(ids.begin(), ids.end());
  ids.erase(std::unique(ids.begin(), ids.end()), ids.end());
  const int64_t count = static_cast<int64_t>(ids.size());
  if (count < 2) {
    return HeldOutMask(static_cast<int64_t>(groups.size()), fraction, seed);
  }
  const std::vector<char> id_mask = HeldOutMask(count, fraction, seed);
  std::vector<char> mask(groups.size(), 0);
  for (size_t n = 0; n < groups.size(); ++n) {
    const int64_t index =
        std::lower_bound(ids.begin(), ids.end(), groups[n]) - ids.begin();
    mask[n] = id_mask[index];
  }
  return mask;
}

HyperparameterChoice SearchHyperparameters(
    const RowsForWidth& rows_for_width, double length_scale,
    std::optional<double> fixed_width, std::optional<double> fixed_ridge,
    const HyperparameterSearchOptions& options, const std::string& path) {
  CHECK(length_scale > 0.0);
  CHECK(!options.width_factors.empty() && !options.ridge_factors.empty());
  HyperparameterChoice choice;
  choice.length_scale = length_scale;
  choice.width_searched = !fixed_width.has_value();
  choice.ridge_searched = !fixed_ridge.has_value();

  std::vector<double> widths;
  if (fixed_width) {
    widths.push_back(*fixed_width);
  } else {
    for (double f : options.width_factors) widths.push_back(f * length_scale);
  }

  double best_error = std::numeric_limits<double>::infinity();
  bool found = false;
  std::string last_failure;
  for (double width : widths) {
    std::unique_ptr<LinearRows> rows = rows_for_width(width);
    CHECK(rows != nullptr);
    const int64_t samples = rows->num_samples();
    CHECK(options.groups.empty() ||
          static_cast<int64_t>(options.groups.size()) == samples);
    std::vector<char> mask =
        options.groups.empty()
            ? HeldOutMask(samples, options.validation_fraction, options.seed)
            : HeldOutMask(options.groups, options.validation_fraction,
                          options.seed);
    if (options.max_samples > 0 && samples > options.max_samples) {
      // Keep a random fraction of the samples (of the groups) for the
      // search; the split stays as it was on the kept ones.
      const double keep = static_cast<double>(options.max_samples) / samples;
      const std::vector<char> skip =
          options.groups.empty()
              ? HeldOutMask(samples, 1.0 - keep, options.seed + 1)
              : HeldOutMask(options.groups, 1.0 - keep, options.seed + 1);
      for (int64_t n = 0; n < samples; ++n) {
        if (skip[n]) mask[n] = kSkipSample;
      }
    }
    const bool can_validate =
        std::find(mask.begin(), mask.end(), 1) != mask.end() &&
        std::find(mask.begin(), mask.end(), 0) != mask.end();
    if (!can_validate && !fixed_width && width != length_scale) {
      // Too few samples to hold any out: width = the length scale.
      width = length_scale;
      rows = rows_for_width(width);
    }
    NormalEquations train, validation;
    AccumulateNormalEquations(*rows, can_validate ? mask : std::vector<char>{},
                              options.threads, &train, &validation);
    choice.train_samples = train.samples;
    choice.validation_samples = can_validate ? validation.samples : 0;
    const int p = rows->num_parameters();
    const double scale =
        train.rows > 0
            ? train.lhs.trace() / (static_cast<double>(p) * train.rows)
            : 0.0;
    std::vector<double> ridges;
    if (fixed_ridge) {
      ridges.push_back(*fixed_ridge);
    } else if (!can_validate) {
      // Nothing to validate on: the middle of the grid.
      ridges.push_back(options.ridge_factors[options.ridge_factors.size() / 2] *
                       scale);
    } else {
      for (double f : options.ridge_factors) ridges.push_back(f * scale);
    }
    for (double ridge : ridges) {
      HyperparameterCandidate candidate;
      candidate.width = width;
      candidate.ridge = ridge;
      const RidgeSolution solution = SolveRidge(train, ridge);
      candidate.ok = solution.ok;
      if (!solution.ok) last_failure = solution.message;
      if (solution.ok && can_validate) {
        const double denominator = validation.yy > 0.0 ? validation.yy : 1.0;
        candidate.validation_error =
            SquaredResidual(validation, solution.w) / denominator;
        if (!std::isfinite(candidate.validation_error)) candidate.ok = false;
      }
      choice.candidates.push_back(candidate);
      if (!candidate.ok) continue;
      const double error = can_validate ? candidate.validation_error : 0.0;
      // Strictly better only: ties keep the earlier (larger) ridge.
      if (!found || error < best_error * (1.0 - 1e-9)) {
        found = true;
        best_error = error;
        choice.width = width;
        choice.ridge = ridge;
        choice.validated = can_validate;
        choice.validation_error = can_validate ? error : 0.0;
      }
      if (!can_validate) break;  // nothing to compare against
    }
    if (!can_validate) break;
  }
  if (!found) {
    ThrowInputError(
        path,
        "no width/regularization candidate could be fitted: " + last_failure);
  }
  return choice;
}

std::string HyperparameterChoice::Describe() const {
  char line[512];
  std::string out;
  std::snprintf(line, sizeof(line),
                "width %.6g (%s), regularization %.6g (%s)\n", width,
                width_searched ? "auto" : "given", ridge,
                ridge_searched ? "auto" : "given");
  out += line;
  if (width_searched || ridge_searched) {
    if (validated) {
      std::snprintf(line, sizeof(line),
                    "held-out validation: %lld train / %lld held-out samples, "
                    "%zu candidates, best relative error %.6e "
                    "(length scale %.6g)\n",
                    static_cast<long long>(train_samples),
                    static_cast<long long>(validation_samples),
                    candidates.size(), validation_error, length_scale);
    } else {
      std::snprintf(line, sizeof(line),
                    "held-out validation: too few samples, defaults used\n");
    }
    out += line;
  }
  return out;
}

nlohmann::json HyperparameterChoice::ToJson() const {
  nlohmann::json json = {{"width", width},
                         {"regularization", ridge},
                         {"width_auto", width_searched},
                         {"regularization_auto", ridge_searched},
                         {"length_scale", length_scale}};
  if (validated) {
    json["validation_error"] = validation_error;
    json["validation_samples"] = validation_samples;
  }
  return json;
}

}  // namespace nullspace
