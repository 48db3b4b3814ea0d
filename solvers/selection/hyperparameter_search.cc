#include "solvers/selection/hyperparameter_search.h"

#include <glog/logging.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <functional>
#include <limits>
#include <map>
#include <numeric>
#include <optional>

#include "base/parallel_for.h"
#include "base/progress.h"
#include "solvers/linalg/blas.h"
#include "solvers/linalg/linear_least_squares.h"
#include "solvers/selection/held_out_rows.h"
#include <nullspace/base/error.h>
#include <nullspace/base/random.h>

namespace nullspace::internal {

std::vector<char> HeldOutMask(int64_t samples, double fraction, unsigned seed) {
  std::vector<char> mask(samples, 0);
  if (samples < 2) return mask;
  int64_t count = static_cast<int64_t>(std::llround(fraction * samples));
  count = std::clamp<int64_t>(count, 1, samples - 1);
  std::vector<int64_t> order(samples);
  std::iota(order.begin(), order.end(), 0);
  Random rng(seed);
  rng.Shuffle(&order);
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

std::vector<int> FoldAssignment(int64_t samples, int folds,
                                const HyperparameterSearchOptions& options) {
  std::vector<int> fold(samples, 0);
  std::vector<int64_t> ids = options.groups;
  std::sort(ids.begin(), ids.end());
  ids.erase(std::unique(ids.begin(), ids.end()), ids.end());
  const bool by_group = ids.size() >= 2;
  const int64_t units = by_group ? static_cast<int64_t>(ids.size()) : samples;
  std::vector<int64_t> order(units);
  std::iota(order.begin(), order.end(), 0);
  Random rng(options.seed);
  rng.Shuffle(&order);
  const int64_t f = std::max<int64_t>(1, std::min<int64_t>(folds, units));
  std::vector<int> unit_fold(units);
  for (int64_t i = 0; i < units; ++i) unit_fold[order[i]] = i % f;
  for (int64_t n = 0; n < samples; ++n) {
    fold[n] = by_group ? unit_fold[std::lower_bound(ids.begin(), ids.end(),
                                                    options.groups[n]) -
                                   ids.begin()]
                       : unit_fold[n];
  }
  return fold;
}

namespace {

// The fold of each of the search's samples, in [0, F), or −1 for samples
// left out of the search's subsample.
std::vector<int> PlanFolds(int64_t samples, int fold_count,
                           const HyperparameterSearchOptions& options) {
  std::vector<int> fold = FoldAssignment(samples, fold_count, options);
  if (options.max_samples > 0 && samples > options.max_samples) {
    // Keep a random fraction of the samples (of the groups) for the
    // search; the folds stay as they were on the kept ones.
    const double keep = static_cast<double>(options.max_samples) / samples;
    const std::vector<char> skip =
        options.groups.empty()
            ? HeldOutMask(samples, 1.0 - keep, options.seed + 1)
            : HeldOutMask(options.groups, 1.0 - keep, options.seed + 1);
    for (int64_t n = 0; n < samples; ++n) {
      if (skip[n]) fold[n] = -1;
    }
  }
  return fold;
}

// The held-out squared error of one fold's fit at one ridge.
struct HeldOutScore {
  bool scored = true;  // false: not solved (a local ridge search skipped it)
  bool ok = false;
  double squared = 0.0;
  std::string failure;  // SolveRidge's message when !ok
};

// solutions[f][r]: fold f's training sums solved at ridges[r]. Every
// (fold, ridge) pair is independent: the pairs are shared among threads,
// each solve single-threaded in BLAS. (Sharing folds only left one thread
// for the search of a wide model, where one fold is scored, and OpenBLAS'
// own threads then spun on sched_yield between its small calls: a quarter
// of the CPU samples of a policy solve, issue 21.)
std::vector<std::vector<RidgeSolution>> SolveFolds(
    const std::vector<NormalEquations>& train,
    const std::vector<double>& ridges, int threads) {
  const int folds = static_cast<int>(train.size());
  std::vector<std::vector<RidgeSolution>> solutions(
      folds, std::vector<RidgeSolution>(ridges.size()));
  const int pairs = folds * static_cast<int>(ridges.size());
  auto work = [&](int first, int stride) {
    for (int i = first; i < pairs; i += stride) {
      const int f = i / static_cast<int>(ridges.size());
      const size_t r = static_cast<size_t>(i) % ridges.size();
      solutions[f][r] = SolveRidge(train[f], ridges[r]);
    }
  };
  const int count = ParallelWorkers(pairs, threads, 1);
  // Several solves at once: each on its own thread; one: LAPACK may use
  // every core.
  std::optional<SingleThreadedBlas> single_threaded_blas;
  if (count > 1) single_threaded_blas.emplace();
  RunWorkers(count, [&](int worker) { work(worker, count); });
  return solutions;
}

// A solution's score, its squared error `squared` when it could be solved.
HeldOutScore Score(const RidgeSolution& solution, double squared) {
  HeldOutScore score;
  score.ok = solution.ok;
  if (solution.ok) {
    score.squared = squared;
  } else {
    score.failure = solution.message;
  }
  return score;
}

// scores[f][r]: fold f's training sums solved at ridges[r], scored on its
// held-out sums.
std::vector<std::vector<HeldOutScore>> ScoreFolds(
    const std::vector<NormalEquations>& train,
    const std::vector<NormalEquations>& held_out,
    const std::vector<double>& ridges, int threads) {
  const std::vector<std::vector<RidgeSolution>> solutions =
      SolveFolds(train, ridges, threads);
  std::vector<std::vector<HeldOutScore>> scores(solutions.size());
  for (size_t f = 0; f < solutions.size(); ++f) {
    for (const RidgeSolution& solution : solutions[f]) {
      scores[f].push_back(
          Score(solution,
                solution.ok ? SquaredResidual(held_out[f], solution.w) : 0.0));
    }
  }
  return scores;
}

// One training part solved at every ridge, scored row by row on the
// held-out samples (solvers/selection/held_out_rows.h): scores[0][r].
std::vector<std::vector<HeldOutScore>> ScoreHeldOutRows(
    const NormalEquations& train, const LinearRows& rows,
    const std::vector<int64_t>& held_out, const std::vector<double>& ridges,
    int threads) {
  const std::vector<RidgeSolution> solutions =
      SolveFolds({train}, ridges, threads)[0];
  std::vector<const VectorXd*> weights;
  for (const RidgeSolution& s : solutions) {
    weights.push_back(s.ok ? &s.w : nullptr);
  }
  const std::vector<double> squared =
      HeldOutSquaredResiduals(rows, held_out, weights, threads);
  std::vector<std::vector<HeldOutScore>> scores(1);
  for (size_t r = 0; r < solutions.size(); ++r) {
    scores[0].push_back(Score(solutions[r], squared[r]));
  }
  return scores;
}

// ScoreHeldOutRows for the ridges around the best only: `start` and its
// neighbours, then one ridge at a time towards a lower held-out error until
// the best has both neighbours scored (a local minimum of the grid). The
// others are returned unscored.
std::vector<std::vector<HeldOutScore>> ScoreHeldOutRowsAround(
    const NormalEquations& train, const LinearRows& rows,
    const std::vector<int64_t>& held_out, const std::vector<double>& ridges,
    size_t start, int threads) {
  const size_t count = ridges.size();
  std::vector<std::vector<HeldOutScore>> scores(
      1, std::vector<HeldOutScore>(count));
  for (HeldOutScore& score : scores[0]) score.scored = false;
  auto score = [&](const std::vector<size_t>& which) {
    std::vector<double> subset;
    for (size_t r : which) subset.push_back(ridges[r]);
    std::vector<HeldOutScore> got =
        ScoreHeldOutRows(train, rows, held_out, subset, threads)[0];
    for (size_t i = 0; i < which.size(); ++i) {
      scores[0][which[i]] = std::move(got[i]);
    }
  };
  start = std::min(start, count - 1);
  std::vector<size_t> first;
  for (size_t r = start > 0 ? start - 1 : 0;
       r <= std::min(start + 1, count - 1); ++r) {
    first.push_back(r);
  }
  score(first);
  auto error = [&](size_t r) {
    const HeldOutScore& s = scores[0][r];
    return s.ok ? s.squared : std::numeric_limits<double>::infinity();
  };
  while (true) {
    size_t best = count;
    for (size_t r = 0; r < count; ++r) {
      if (scores[0][r].scored && (best == count || error(r) < error(best))) {
        best = r;
      }
    }
    if (best > 0 && !scores[0][best - 1].scored) {
      score({best - 1});
    } else if (best + 1 < count && !scores[0][best + 1].scored) {
      score({best + 1});
    } else {
      break;
    }
  }
  return scores;
}

}  // namespace

HyperparameterChoice SearchHyperparameters(
    const RowsForWidth& rows_for_width, double length_scale,
    std::optional<double> fixed_width, std::optional<double> fixed_ridge,
    const HyperparameterSearchOptions& options, const std::string& path) {
  if (!(length_scale > 0.0) || !std::isfinite(length_scale)) {
    ThrowInputError(path, "the states have no finite length scale");
  }
  CHECK(!options.width_factors.empty() && !options.ridge_factors.empty());
  HyperparameterChoice choice;
  choice.length_scale = length_scale;
  choice.width_searched = !fixed_width.has_value();
  choice.ridge_searched = !fixed_ridge.has_value();

  // A Gaussian width must be finite with a finite 1/σ².
  auto usable = [](double width) {
    return width > 0.0 && std::isfinite(width) &&
           std::isfinite(1.0 / (width * width));
  };
  std::vector<double> widths;
  if (fixed_width) {
    if (!usable(*fixed_width)) {
      ThrowInputError(path, "model.width " + std::to_string(*fixed_width) +
                                " is too small or too large for a Gaussian "
                                "basis");
    }
    widths.push_back(*fixed_width);
  } else {
    for (double f : options.width_factors) {
      if (usable(f * length_scale)) widths.push_back(f * length_scale);
    }
    std::sort(widths.begin(), widths.end(), std::greater<double>());
    if (widths.empty()) {
      ThrowInputError(path, "the states' scale gives no usable Gaussian width");
    }
  }

  double best_error = std::numeric_limits<double>::infinity();
  bool found = false;
  std::string last_failure;
  int wider_left = fixed_width ? 0 : options.wider_widths;
  std::map<int, std::vector<int>> plans;  // folds by fold count
  // On a terminal only (base/progress.h); the count grows when wider widths
  // are added.
  Progress progress("solve: hyper-parameter search", 0, "widths");
  // One width's candidates, added to `choice`: whether the samples could
  // validate it (when not, the search ends) and the best held-out error at
  // this width.
  struct WidthScore {
    bool validated = false;
    double best = 0.0;
  };
  int last_best_ridge = -1;  // index of the last width's best ridge
  auto evaluate = [&](double width) -> WidthScore {
    std::unique_ptr<LinearRows> rows = rows_for_width(width);
    CHECK(rows != nullptr);
    const int64_t samples = rows->num_samples();
    CHECK(options.groups.empty() ||
          static_cast<int64_t>(options.groups.size()) == samples);
    // Fold of every sample (of its group), and the search's subsample.
    const int fold_count =
        rows->num_parameters() <= options.all_folds_max_parameters
            ? options.folds
            : std::max(2, static_cast<int>(
                              std::lround(1.0 / options.validation_fraction)));
    // The samples are the same for every width: the folds are too.
    auto cached = plans.find(fold_count);
    if (cached == plans.end()) {
      cached =
          plans.emplace(fold_count, PlanFolds(samples, fold_count, options))
              .first;
    }
    const std::vector<int>& fold = cached->second;
    const int folds =
        fold.empty() ? 0 : *std::max_element(fold.begin(), fold.end()) + 1;
    int nonempty = 0;
    {
      std::vector<char> seen(static_cast<size_t>(std::max(folds, 0)), 0);
      for (int f : fold) {
        if (f >= 0) seen[f] = 1;
      }
      nonempty = static_cast<int>(std::count(seen.begin(), seen.end(), 1));
    }
    const int p = rows->num_parameters();
    // A wide model with the option set holds out the first fold only and
    // scores its rows directly (held_out_rows.h): only the training part
    // is accumulated.
    const bool rows_scored = options.score_held_out_rows && nonempty >= 2 &&
                             p > options.all_folds_max_parameters;
    std::vector<NormalEquations> parts;
    NormalEquations total;  // every sample's sums (not when rows_scored)
    std::vector<NormalEquations> train;
    std::vector<int64_t> held_samples;
    std::vector<double> held_yy;  // Σ‖y‖² of each evaluated fold
    bool can_validate = false;
    int evaluated = 0;
    double scale = 0.0;
    if (rows_scored) {
      std::vector<int> train_part(fold.size(), -1);
      for (size_t n = 0; n < fold.size(); ++n) {
        if (fold[n] > 0) train_part[n] = 0;
        if (fold[n] == 0) held_samples.push_back(static_cast<int64_t>(n));
      }
      train =
          AccumulatePartNormalEquations(*rows, train_part, 1, options.threads);
      const HeldOutSums held = SumHeldOut(*rows, held_samples, options.threads);
      held_yy.push_back(held.yy);
      can_validate = true;
      evaluated = 1;
      const int64_t all_rows = train[0].rows + held.rows;
      scale = all_rows > 0 ? (train[0].lhs.trace() + held.trace) /
                                 (static_cast<double>(p) * all_rows)
                           : 0.0;
      choice.train_samples = train[0].samples;
      choice.validation_samples = held.samples;
    } else {
      // Each fold's sums in one pass over the samples; a fold's training
      // part is everything else.
      parts = folds > 0 ? AccumulatePartNormalEquations(*rows, fold, folds,
                                                        options.threads)
                        : std::vector<NormalEquations>(1);
      total = NormalEquations(p);
      for (int f = 0; f < folds; ++f) total.Add(parts[f]);
      can_validate = nonempty >= 2;
      if (!can_validate && !fixed_width && width != length_scale) {
        // Too few samples to hold any out: width = the length scale, on the
        // same samples.
        width = length_scale;
        rows = rows_for_width(width);
        std::vector<int> kept(fold.size(), 0);
        for (size_t n = 0; n < fold.size(); ++n) {
          if (fold[n] < 0) kept[n] = -1;
        }
        total = std::move(
            AccumulatePartNormalEquations(*rows, kept, 1, options.threads)[0]);
      }
      // Folds whose held-out error is measured: all of them when a solve is
      // cheap, else the first (one 1/F hold-out, as a plain split).
      evaluated = !can_validate                           ? 0
                  : p <= options.all_folds_max_parameters ? folds
                                                          : 1;
      train.resize(evaluated);
      for (int f = 0; f < evaluated; ++f) {
        train[f] = total;
        train[f].Subtract(parts[f]);
        held_yy.push_back(parts[f].yy);
      }
      choice.train_samples = can_validate ? train[0].samples : total.samples;
      choice.validation_samples = can_validate ? parts[0].samples : 0;
      scale = total.rows > 0
                  ? total.lhs.trace() / (static_cast<double>(p) * total.rows)
                  : 0.0;
    }
    choice.folds = evaluated;
    choice.planned_folds = folds;
    choice.max_parameters_all_folds = options.all_folds_max_parameters;
    choice.parameters = p;
    choice.unit = options.unit;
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
    // Around the last width's best ridge (the error is close to unimodal
    // in the ridge too, and its best moves little from one width to the
    // next), or every ridge.
    const bool around = rows_scored && options.local_ridge_search &&
                        !fixed_ridge && last_best_ridge >= 0 &&
                        ridges.size() > 3;
    const std::vector<std::vector<HeldOutScore>> scores =
        around ? ScoreHeldOutRowsAround(train[0], *rows, held_samples, ridges,
                                        static_cast<size_t>(last_best_ridge),
                                        options.threads)
        : rows_scored ? ScoreHeldOutRows(train[0], *rows, held_samples, ridges,
                                         options.threads)
                      : ScoreFolds(train, parts, ridges, options.threads);
    int width_best_ridge = -1;
    double width_best = std::numeric_limits<double>::infinity();  // this σ's
    for (size_t r = 0; r < ridges.size(); ++r) {
      if (evaluated > 0 && !scores[0][r].scored) continue;  // skipped
      const double ridge = ridges[r];
      HyperparameterCandidate candidate;
      candidate.width = width;
      candidate.ridge = ridge;
      candidate.ok = true;
      if (!can_validate) {
        const RidgeSolution solution = SolveRidge(total, ridge);
        candidate.ok = solution.ok;
        if (!solution.ok) last_failure = solution.message;
      }
      double squared = 0.0, denominator = 0.0;
      for (int f = 0; f < evaluated && candidate.ok; ++f) {
        const HeldOutScore& score = scores[f][r];
        if (!score.ok) {
          candidate.ok = false;
          last_failure = score.failure;
          break;
        }
        squared += score.squared;
        denominator += held_yy[f];
      }
      if (candidate.ok && can_validate) {
        candidate.validation_error =
            squared / (denominator > 0.0 ? denominator : 1.0);
        if (!std::isfinite(candidate.validation_error)) {
          candidate.ok = false;
          last_failure =
              "the held-out error is not finite (the values overflow double "
              "precision)";
        }
      }
      choice.candidates.push_back(candidate);
      if (!candidate.ok) continue;
      const double error = can_validate ? candidate.validation_error : 0.0;
      if (error < width_best) {
        width_best = error;
        width_best_ridge = static_cast<int>(r);
      }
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
    if (width_best_ridge >= 0) last_best_ridge = width_best_ridge;
    return {can_validate, width_best};
  };
  // Each width is evaluated once; a second pass over it reuses its score.
  std::map<double, WidthScore> tried;
  auto try_width = [&](double width) {
    const auto known = tried.find(width);
    if (known != tried.end()) return known->second;
    progress.Set(static_cast<int64_t>(tried.size()));
    const WidthScore score = evaluate(width);
    tried.emplace(width, score);
    if (score.validated) {
      VLOG(1) << "hyper-parameter search: width " << width << " ("
              << width / length_scale << " × the length scale): best "
              << "held-out error " << score.best;
    }
    return score;
  };
  // Validation error is close to unimodal in the width: a pass over the
  // widths stops once it has stopped improving: `width_patience` widths
  // without a gain on the best of the pass.
  // (Nothing counts before the first candidate that could be fitted.)
  // A width within `width_plateau` of the best neither gains nor
  // counts: on a flat stretch of wide, smooth models the order of nearly
  // equal errors is noise, and the narrower widths past it can be far
  // better (the 7-link arm's unknown projection: 4.64e-3, 4.66e-3,
  // 4.68e-3, then 3e-5 four widths later).
  struct Pass {
    double best = std::numeric_limits<double>::infinity();
    double best_width = 0.0;
    int without_gain = 0;
  };
  // Counts one width; true when the pass is to stop.
  auto count = [&](double width, const WidthScore& score, Pass* pass) {
    const bool gain = score.best < pass->best * (1.0 - 1e-9) ||
                      (std::isinf(pass->best) && std::isfinite(score.best));
    if (gain) {
      pass->best = score.best;
      pass->best_width = width;
    }
    if (std::isinf(pass->best)) return false;
    const bool on_plateau =
        options.width_plateau > 0.0 &&
        score.best <= pass->best * (1.0 + options.width_plateau);
    if (gain) {
      pass->without_gain = 0;
    } else if (!on_plateau) {
      ++pass->without_gain;
    }
    return options.width_patience > 0 &&
           pass->without_gain >= options.width_patience;
  };
  // The widest width tried is the best of the pass: the grid (relative to
  // the centre spacing, which says little when centres crowd along
  // trajectories) may end too early, so go on doubling while that
  // improves.
  auto go_wider = [&](double widest, const Pass& pass) {
    return std::isfinite(pass.best) && pass.best_width == widest &&
           wider_left > 0 && usable(2.0 * widest);
  };
  // From the widest down (and past the widest while it is the best).
  auto widest_first = [&]() {
    Pass pass;
    for (size_t i = 0; i < widths.size(); ++i) {
      const WidthScore score = try_width(widths[i]);
      if (!score.validated) return;
      const bool stop =
          count(widths[i], score, &pass) || i + 1 == widths.size();
      if (!stop) continue;
      const double widest =
          *std::max_element(widths.begin(), widths.begin() + i + 1);
      if (go_wider(widest, pass)) {
        widths.resize(i + 1);
        widths.push_back(2.0 * widest);
        --wider_left;
        pass.without_gain = 0;
        continue;
      }
      return;
    }
  };
  // From the grid's width nearest start_width_factor × the length scale,
  // wider until the patience runs out (past the grid's widest while that
  // is the best), then narrower from the start until it runs out again:
  // each side is searched as far past the best as the widest-first order
  // searches past it, without the widths far from it on the other.
  // False when the samples could not validate.
  auto middle_out = [&]() {
    const double wanted = std::log(options.start_width_factor * length_scale);
    size_t start = 0;
    for (size_t i = 1; i < widths.size(); ++i) {
      if (std::abs(std::log(widths[i]) - wanted) <
          std::abs(std::log(widths[start]) - wanted)) {
        start = i;
      }
    }
    Pass wider;
    double widest = 0.0;
    // Wider is a smaller index (widths are sorted widest first).
    for (ptrdiff_t i = static_cast<ptrdiff_t>(start);; --i) {
      double width = 0.0;
      if (i >= 0) {
        width = widths[static_cast<size_t>(i)];
      } else {
        if (!go_wider(widest, wider)) break;
        width = 2.0 * widest;
        --wider_left;
        wider.without_gain = 0;
      }
      widest = std::max(widest, width);
      const WidthScore score = try_width(width);
      if (!score.validated) return false;
      if (count(width, score, &wider)) break;
    }
    // The widths from the best down to the start were worse than the best:
    // they count on the narrow side, as they would from the widest down.
    // (A best past the grid's widest is wider than index 0.)
    const auto best_in_grid =
        std::find(widths.begin(), widths.end(), wider.best_width);
    const ptrdiff_t best_index =
        best_in_grid == widths.end() ? -1 : best_in_grid - widths.begin();
    Pass narrower = wider;
    narrower.without_gain =
        std::isinf(wider.best) ? 0
                               : static_cast<int>(std::clamp<ptrdiff_t>(
                                     static_cast<ptrdiff_t>(start) - best_index,
                                     0, options.width_patience));
    for (size_t i = start + 1; i < widths.size(); ++i) {
      const WidthScore score = try_width(widths[i]);
      if (!score.validated) return false;
      if (count(widths[i], score, &narrower)) break;
    }
    return true;
  };
  // A middle-out search is trusted when its best fit explains at least
  // half of the held-out targets; otherwise (every width near the start
  // fits nothing, say, because the length scale misjudges the data: the
  // errors on the way to the good widths need not fall) the widths are
  // searched from the widest down as well.
  constexpr double kTrustedError = 0.5;
  if (options.start_width_factor > 0.0 && !fixed_width &&
      options.width_patience > 0 && widths.size() > 2) {
    if (middle_out() && !(found && best_error <= kTrustedError)) {
      widest_first();
    }
  } else {
    widest_first();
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
      // Every fold held out in turn, or — when a solve is expensive — the
      // first only, as a plain split.
      char folds_text[192];
      if (folds < planned_folds) {
        std::snprintf(folds_text, sizeof(folds_text),
                      "the first of %d folds held out (%lld train / %lld "
                      "held-out %s; %lld parameters, all folds only up to "
                      "%d)",
                      planned_folds, static_cast<long long>(train_samples),
                      static_cast<long long>(validation_samples), unit.c_str(),
                      static_cast<long long>(parameters),
                      max_parameters_all_folds);
      } else {
        std::snprintf(folds_text, sizeof(folds_text),
                      "%d fold%s (%lld train / %lld held-out %s in the first)",
                      folds, folds == 1 ? "" : "s",
                      static_cast<long long>(train_samples),
                      static_cast<long long>(validation_samples), unit.c_str());
      }
      std::snprintf(line, sizeof(line),
                    "held-out validation: %s, %zu candidates, best relative "
                    "error %.6e (length scale %.6g)\n",
                    folds_text, candidates.size(), validation_error,
                    length_scale);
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
    json["validation_folds"] = folds;
  }
  return json;
}

}  // namespace nullspace::internal
