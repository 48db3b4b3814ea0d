// Held-out validation of the Gaussian width σ and the ridge weight λ of a
// linear-in-the-weights radial-basis fit, on the fast normal-equations path
// (solvers/linalg/linear_least_squares.h).
//
// The caller supplies the problem as a function of the width (the basis
// changes with σ, the samples and residual do not) and a length scale of the
// data, normally the mean nearest-centre distance (solvers/selection/kmeans.h).
// Widths are tried at `width_factors` × length scale, from the widest down
// until `width_patience` widths have been worse (by more than
// `width_plateau`) than the best so far, and past the
// widest (doubling, `wider_widths` times at most) while it is the best; for
// each, the folds' normal equations are accumulated in one pass and every
// ridge candidate — `ridge_factors` × the mean diagonal of the training
// normal matrix per row, tr(BᵀB)/(P·R), so the grid follows the data's
// scale — is solved by Cholesky and scored on the held-out samples with the
// same residual as training: relative error Σ‖B w − y‖² / Σ‖y‖². The
// lowest wins; on ties the larger ridge. The split is a fixed-seed random
// subset of the samples, or of groups of samples (options.groups: trajectories)
// so that held-out samples are not neighbours of training ones.
//
//   HyperparameterChoice choice = SearchHyperparameters(
//       rows_for_width, length_scale, spec.model.width,
//       spec.model.regularization, options);
//   report += choice.Describe();
//
// Values fixed by the problem file (non-empty optionals) are not searched.
#ifndef NULLSPACE_SOLVERS_SELECTION_HYPERPARAMETER_SEARCH_H_
#define NULLSPACE_SOLVERS_SELECTION_HYPERPARAMETER_SEARCH_H_

#include <cstdint>
#include <functional>
#include <memory>
#include <nlohmann/json.hpp>
#include <optional>
#include <string>
#include <vector>

#include "problems/rows/linear_rows.h"

namespace nullspace::internal {

struct HyperparameterSearchOptions {
  // Candidate widths, as multiples of the length scale. They are tried from
  // the widest down (wide Gaussians are the smooth end, and the cheap end of
  // the grid is last) until `width_patience` widths since the last gain
  // have been clearly worse than the best held-out error so far (see
  // width_plateau); 0 tries them all.
  std::vector<double> width_factors = {0.5, 1.0, 2.0,  2.8, 4.0,
                                       5.6, 8.0, 11.0, 16.0};
  // Candidate ridge weights, as multiples of tr(BᵀB)/(P·R) of the training
  // part.
  // (A finer grid of either was measured to choose worse on new data.)
  std::vector<double> ridge_factors = {1e-2, 1e-4, 1e-6, 1e-8, 1e-10, 1e-12};
  int width_patience = 2;
  // > 0 (with a patience): the search starts at the grid's width nearest
  // this multiple of the length scale and goes wider, then narrower, each
  // way until the patience runs out, instead of from the widest down. The
  // same choice where the held-out error has one minimum, in fewer widths
  // when that minimum is far from the grid's wide end. When the best it
  // finds explains less than half of the held-out targets, the widths are
  // searched from the widest down as well.
  double start_width_factor = 0.0;
  // A width whose best held-out error is within this fraction of the best
  // so far (a plateau) does not count against the patience; 0: every
  // width without a gain counts.
  double width_plateau = 0.0;
  // When the widest width tried is the best, up to this many more are tried,
  // each twice the last, while they improve.
  int wider_widths = 4;
  // Folds of the cross-validation: every sample (every group) is held out
  // once, the error is summed over the folds.
  int folds = 10;
  // Above this many parameters a solve is expensive: the samples are split
  // into 1/validation_fraction folds and only the first is held out.
  int all_folds_max_parameters = 400;
  // When only the first fold is evaluated: score its samples row by row
  // (solvers/selection/held_out_rows.h) instead of accumulating its normal
  // equations, and accumulate only the training part. The same errors up
  // to rounding (the direct sums have no cancellation), at 1/F less
  // accumulation and one P×P sum per width instead of F.
  bool score_held_out_rows = false;
  // With score_held_out_rows: after the first width, solve only the
  // ridges around the last width's best (it and its neighbours, then
  // towards a lower error until the best has both neighbours), not all of
  // them. The same choice where the held-out error has one minimum in the
  // ridge, at 2–3 solves a width instead of ridge_factors.size().
  bool local_ridge_search = false;
  // Fraction of the samples held out when only one fold is evaluated.
  double validation_fraction = 0.2;
  // Seed of the held-out split.
  unsigned seed = 1;
  // Threads for the accumulation, 0: all cores.
  int threads = 0;
  // At most about this many samples (or whole groups) take part in the
  // search, a fixed-seed random subset, so that the many candidates stay
  // cheap on large data sets; the final fit uses every sample. 0: all.
  int64_t max_samples = 20000;
  // Optional group id per sample of the LinearRows (e.g. its trajectory).
  // When set (and there are at least two groups), whole groups are held
  // out, so that validation measures generalisation to new trajectories
  // rather than interpolation between neighbours of one trajectory.
  std::vector<int64_t> groups;
  // What one sample of the LinearRows is, for the report ("samples", or
  // "trajectories" when each row block is a whole trajectory).
  std::string unit = "samples";
};

// The problem for one width. Must return the same samples and residual for
// every width.
using RowsForWidth = std::function<std::unique_ptr<LinearRows>(double width)>;

struct HyperparameterCandidate {
  double width = 0.0;
  double ridge = 0.0;
  double validation_error = 0.0;  // relative held-out error, see above
  bool ok = false;                // false: the system could not be solved
};

struct HyperparameterChoice {
  double width = 0.0;             // chosen σ
  double ridge = 0.0;             // chosen λ
  double length_scale = 0.0;      // what the width factors multiplied
  bool width_searched = false;    // false: fixed by the caller
  bool ridge_searched = false;    // false: fixed by the caller
  bool validated = false;         // a held-out error was computed
  double validation_error = 0.0;  // of the choice, when validated
  int64_t train_samples = 0;
  int64_t validation_samples = 0;    // of the first fold
  int folds = 0;                     // folds whose held-out error was summed
  int planned_folds = 0;             // folds the samples were dealt into
  int max_parameters_all_folds = 0;  // above it only the first is evaluated
  int64_t parameters = 0;            // of the last width tried
  std::string unit = "samples";      // HyperparameterSearchOptions::unit
  std::vector<HyperparameterCandidate> candidates;  // all tried

  // Lines for the solve report: the choice, its held-out error and the
  // search it came from.
  std::string Describe() const;
  // {"width", "regularization", "width_auto", "regularization_auto",
  //  "length_scale", "validation_error", "validation_samples"} for the model
  // file's "hyperparameters".
  nlohmann::json ToJson() const;
};

// held_out[n] = 1 for a fixed-seed random round(fraction·samples) of the
// samples (at least 1 and at most samples − 1 when samples >= 2).
std::vector<char> HeldOutMask(int64_t samples, double fraction, unsigned seed);

// fold[n] in [0, F) for each of `samples` samples, F = min(folds, units):
// whole groups when options.groups has at least two distinct ids (units are
// groups), else single samples, dealt round-robin in an order shuffled with
// options.seed.
std::vector<int> FoldAssignment(int64_t samples, int folds,
                                const HyperparameterSearchOptions& options);

// Throws InputError (with `path`) when no candidate can be solved, when the
// length scale is not finite and positive, or when a fixed width is unusable
// (1/σ² not finite). Requires a non-empty grid (CHECKed).
HyperparameterChoice SearchHyperparameters(
    const RowsForWidth& rows_for_width, double length_scale,
    std::optional<double> fixed_width, std::optional<double> fixed_ridge,
    const HyperparameterSearchOptions& options, const std::string& path);

}  // namespace nullspace::internal

#endif  // NULLSPACE_SOLVERS_SELECTION_HYPERPARAMETER_SEARCH_H_
