#include "solvers/methods/policy_fit.h"

#include <glog/logging.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <functional>
#include <limits>
#include <numeric>
#include <sstream>

#include "base/format.h"
#include "base/stopwatch.h"
#include "problems/rows/kronecker_rows.h"
#include "solvers/linalg/ceres_linear_fit.h"
#include "solvers/linalg/linear_fit_report.h"
#include "solvers/linalg/linear_least_squares.h"
#include "solvers/methods/policy_features.h"
#include "solvers/selection/hyperparameter_search.h"
#include "solvers/selection/kmeans.h"
#include "solvers/selection/solver_path.h"
#include <nullspace/base/error.h>
#include <nullspace/models/local_linear_policy.h>
#include <nullspace/models/rbf_policy.h>

namespace nullspace::internal {
namespace {

// Width candidates, as multiples of the mean nearest-centre distance:
// 2^(i/2), i = −4…10. Wider than the potential's grid: a normalised RBF
// policy reproduces smooth (e.g. linear) fields only with σ well above the
// centre spacing, a local linear blend wants narrow fields.
const std::vector<double> kWidthFactors = {
    0.25, 0.3536, 0.5, 0.7071,  1.0,  1.4142,  2.0, 2.8284,
    4.0,  5.6569, 8.0, 11.3137, 16.0, 22.6274, 32.0};
// Ridge candidates, as multiples of tr(BᵀB)/(P·R) (the shared convention).
const std::vector<double> kRidgeFactors = {1e-2, 1e-4,  1e-6,
                                           1e-8, 1e-10, 1e-12};
constexpr int64_t kMinSearchSamples = 2000;
// `centres: auto` for an RBF policy: the potentials' rule per parameter
// (AutoCentreCount), with at most this many weights K·D. The cost is
// N·D(D+1)/2·K²/2 for the accumulation and 90 ridge solves of (K·D)³/3 in
// the search; past ~700 weights the search's solves alone cost more than
// the final fit at N = 10⁵ (D = 7: 100 centres; the unbounded rule gave 420
// and 727 s at N = 10⁵, issue 21). Constant in N beyond ~800 samples, so
// the cost stays linear in N.
constexpr int kMaxAutoPolicyWeights = 700;

// Every line of `text` indented by two spaces.
std::string Indent(const std::string& text) {
  std::istringstream lines(text);
  std::string out;
  for (std::string line; std::getline(lines, line);) out += "  " + line + "\n";
  return out;
}

// The features of a model linear in θ at a state x.
using FeatureMap = std::function<void(const double* x, double* features)>;

// PolicyResiduals as KroneckerRows (problems/rows/kronecker_rows.h) for a model
// that is linear in θ with per-sample features f_n: the rows of sample n are
// √s_n kron(f_n, r_j) with targets √s_n y_j, s_n an optional weight. The
// features are computed when asked for (a search touches only its
// subsample). Holds `residuals` by pointer: it must outlive the rows.
class PolicyRows : public KroneckerRows {
 public:
  // `samples` selects samples of `residuals` (empty: all); `weights`, when
  // not empty, has one entry per selected sample.
  PolicyRows(const PolicyResiduals* residuals, int features, FeatureMap map,
             VectorXd weights = VectorXd(), std::vector<int64_t> samples = {})
      : r_(residuals),
        features_(features),
        map_(std::move(map)),
        weights_(std::move(weights)),
        samples_(std::move(samples)) {
    if (samples_.empty()) {
      samples_.resize(static_cast<size_t>(r_->size()));
      std::iota(samples_.begin(), samples_.end(), int64_t{0});
    }
    CHECK(weights_.size() == 0 ||
          weights_.size() == static_cast<Eigen::Index>(samples_.size()));
    for (int64_t n : samples_) {
      max_rows_ = std::max<int>(max_rows_, static_cast<int>(r_->RowCount(n)));
    }
  }

  int num_features() const override { return features_; }
  int block_dim() const override { return r_->dim; }
  int64_t num_samples() const override {
    return static_cast<int64_t>(samples_.size());
  }
  int max_rows() const override { return max_rows_; }
  int NumRows(int64_t n) const override {
    return static_cast<int>(r_->RowCount(samples_[n]));
  }
  void Factors(int64_t n, double* features, double* block,
               double* target) const override {
    const int64_t s = samples_[n];
    map_(r_->x.row(s).data(), features);
    const double scale = weights_.size() > 0 ? std::sqrt(weights_(n)) : 1.0;
    const int dim = r_->dim;
    int row = 0;
    for (int64_t j = r_->begin[s]; j < r_->begin[s + 1]; ++j, ++row) {
      for (int d = 0; d < dim; ++d)
        block[row * dim + d] = scale * r_->rows(j, d);
      target[row] = scale * r_->targets(j);
    }
  }

  const std::vector<int64_t>& samples() const { return samples_; }

 private:
  const PolicyResiduals* r_;
  int features_;
  FeatureMap map_;
  VectorXd weights_;
  std::vector<int64_t> samples_;
  int max_rows_ = 0;
};

// The local fits of one width: for field k, features [x − c_k; 1] and
// weights w_k(x_n), over the samples the field sees (w > 1e-12).
std::vector<std::unique_ptr<PolicyRows>> LocalRows(const PolicyResiduals& r,
                                                   const RowMatrix& centres,
                                                   double width) {
  std::vector<std::unique_ptr<PolicyRows>> out;
  const int dim = r.dim;
  const double scale = -0.5 / (width * width);
  for (Eigen::Index c = 0; c < centres.rows(); ++c) {
    const VectorXd w =
        (scale * (r.x.rowwise() - centres.row(c)).rowwise().squaredNorm())
            .array()
            .exp();
    std::vector<int64_t> seen;
    for (int64_t n = 0; n < r.size(); ++n) {
      if (w(n) > 1e-12) seen.push_back(n);
    }
    if (seen.empty()) {
      out.push_back(nullptr);  // no data in this field
      continue;
    }
    VectorXd seen_weights(static_cast<Eigen::Index>(seen.size()));
    for (size_t i = 0; i < seen.size(); ++i) seen_weights(i) = w(seen[i]);
    const VectorXd centre = centres.row(c).transpose();
    out.push_back(std::make_unique<PolicyRows>(
        &r, dim + 1,
        [centre, dim](const double* x, double* f) {
          for (int d = 0; d < dim; ++d) f[d] = x[d] - centre(d);
          f[dim] = 1.0;
        },
        std::move(seen_weights), std::move(seen)));
  }
  return out;
}

std::shared_ptr<LocalLinearPolicy> LocalModel(
    const std::vector<VectorXd>& thetas, const RowMatrix& centres, double width,
    int dim) {
  RowMatrix w(centres.rows() * (dim + 1), dim);
  for (Eigen::Index c = 0; c < centres.rows(); ++c) {
    w.middleRows(c * (dim + 1), dim + 1) =
        Eigen::Map<const RowMatrix>(thetas[c].data(), dim + 1, dim);
  }
  return std::make_shared<LocalLinearPolicy>(centres, width, std::move(w));
}

// Σ‖R_n a(x_n) − y_n‖² and Σ‖y_n‖² over the samples with mask[n] == want.
void MaskedError(const PolicyModel& model, const PolicyResiduals& r,
                 const std::vector<char>& mask, char want, double* squared,
                 double* target) {
  *squared = 0.0;
  *target = 0.0;
  VectorXd a(r.dim);
  for (int64_t n = 0; n < r.size(); ++n) {
    if (!mask.empty() && mask[n] != want) continue;
    model.Evaluate(r.x.row(n).data(), a.data());
    const Eigen::Index count = r.RowCount(n);
    const auto y = r.targets.segment(r.begin[n], count);
    *squared += (r.rows.middleRows(r.begin[n], count) * a - y).squaredNorm();
    *target += y.squaredNorm();
  }
}

// The local linear fit: search (held-out, blended prediction), then the
// final per-field fits.
void FitLocalLinear(const PolicyResiduals& r, const PolicyFitOptions& options,
                    const RowMatrix& centres, PolicyFit* fit,
                    std::string* details) {
  const int dim = r.dim;
  const int p = (dim + 1) * dim;
  std::vector<double> widths;
  if (options.width) {
    widths.push_back(*options.width);
  } else {
    for (double f : kWidthFactors) widths.push_back(f * fit->length_scale);
  }
  const std::vector<double> ridges =
      options.regularization ? std::vector<double>{*options.regularization}
                             : kRidgeFactors;
  const bool search = widths.size() > 1 || ridges.size() > 1;
  const std::vector<char> mask =
      HeldOutMask(r.size(), options.validation_fraction, options.seed);
  const bool can_validate =
      search && std::find(mask.begin(), mask.end(), 1) != mask.end();

  // Mean diagonal per row over the fields' training systems.
  auto scale_of = [&](const std::vector<NormalEquations>& systems) {
    double sum = 0.0;
    int count = 0;
    for (const NormalEquations& e : systems) {
      if (e.rows == 0) continue;
      sum += e.lhs.trace() / (static_cast<double>(p) * e.rows);
      ++count;
    }
    return count > 0 ? sum / count : 1.0;
  };
  auto solve_all = [&](const std::vector<NormalEquations>& systems,
                       double ridge) {
    std::vector<VectorXd> thetas;
    for (const NormalEquations& e : systems) {
      RidgeSolution s;
      if (e.rows > 0) s = SolveRidge(e, ridge);
      thetas.push_back(s.ok ? s.w : VectorXd(VectorXd::Zero(p)));
    }
    return thetas;
  };

  double best_width = options.width ? *options.width : fit->length_scale;
  double best_factor = ridges[ridges.size() / 2];
  if (can_validate) {
    double best_error = std::numeric_limits<double>::infinity();
    for (double width : widths) {
      const auto rows = LocalRows(r, centres, width);
      std::vector<NormalEquations> train;
      for (const auto& field : rows) {
        train.emplace_back(p);
        if (!field) continue;
        std::vector<char> field_mask;
        for (int64_t n : field->samples()) field_mask.push_back(mask[n]);
        NormalEquations held(p);
        AccumulateNormalEquations(*field, field_mask, options.solver.threads,
                                  &train.back(), &held);
      }
      const double scale = scale_of(train);
      for (double ridge : ridges) {
        const double lambda = options.regularization ? ridge : ridge * scale;
        const auto model =
            LocalModel(solve_all(train, lambda), centres, width, dim);
        double squared = 0.0, target = 0.0;
        MaskedError(*model, r, mask, 1, &squared, &target);
        const double error = squared / (target > 0.0 ? target : 1.0);
        if (std::isfinite(error) && error < best_error * (1.0 - 1e-9)) {
          best_error = error;
          best_width = width;
          best_factor = ridge;
        }
      }
    }
    fit->validated = true;
    fit->validation_error = best_error;
  }

  // Final fits on all samples.
  const auto rows = LocalRows(r, centres, best_width);
  std::vector<NormalEquations> all;
  for (const auto& field : rows) {
    all.emplace_back(p);
    if (field) {
      NormalEquations unused(p);
      AccumulateNormalEquations(*field, {}, options.solver.threads, &all.back(),
                                &unused);
    }
  }
  const double lambda =
      options.regularization ? best_factor : best_factor * scale_of(all);
  std::vector<VectorXd> thetas = solve_all(all, lambda);
  if (options.solver.loss != LossKind::kNone) {
    int stopped = 0;
    for (size_t c = 0; c < rows.size(); ++c) {
      if (!rows[c]) continue;
      const CeresLinearFit robust =
          FitLinearRowsWithCeres(*rows[c], lambda, options.solver, thetas[c]);
      if (robust.w.allFinite()) thetas[c] = robust.w;
      if (!robust.converged) ++stopped;
    }
    fit->converged = stopped == 0;
    *details +=
        "  robust loss " + std::string(ToString(options.solver.loss)) +
        " per local model (Ceres): " + std::to_string(rows.size() - stopped) +
        " of " + std::to_string(rows.size()) + " converged\n";
  }
  fit->width = best_width;
  fit->regularization = lambda;
  fit->width_auto = !options.width.has_value();
  fit->regularization_auto = !options.regularization.has_value();
  fit->model = LocalModel(thetas, centres, best_width, dim);
  if (fit->validated) {
    *details += "  held-out validation (blended prediction): " +
                std::to_string(std::count(mask.begin(), mask.end(), 1)) +
                " held-out samples, " + std::to_string(widths.size()) +
                " widths × " + std::to_string(ridges.size()) +
                " ridge weights, best relative error " +
                Format("%.4e", fit->validation_error) + "\n";
  } else if (search) {
    *details += "  held-out validation: too few samples, defaults used\n";
  }
}

int AutoLocalModels(const PolicyResiduals& r) {
  const int64_t k = r.size() / (2 * r.dim * (static_cast<int64_t>(r.dim) + 1));
  return static_cast<int>(std::clamp<int64_t>(k, 1, 100));
}

// The RBF policy's features (normalised or not) at width `width`.
std::unique_ptr<PolicyRows> MakeRbfRows(const PolicyResiduals& r,
                                        const RowMatrix& centres, double width,
                                        bool normalised) {
  auto features =
      std::make_shared<const PolicyFeatures>(centres, width, normalised);
  return std::make_unique<PolicyRows>(
      &r, static_cast<int>(centres.rows()),
      [features](const double* x, double* f) { (*features)(x, f); });
}

}  // namespace

std::unique_ptr<KroneckerRows> RbfPolicyRows(const PolicyResiduals& residuals,
                                             const RowMatrix& centres,
                                             double width, bool normalised) {
  return MakeRbfRows(residuals, centres, width, normalised);
}

PolicyFitOptions PolicyFitOptionsFromSpec(const ProblemSpec& spec) {
  PolicyFitOptions o;
  o.type = spec.model.type;
  o.centres = spec.model.centres;
  o.width = spec.model.width;
  o.regularization = spec.model.regularization;
  o.solver = spec.solver;
  o.seed = spec.seed;
  return o;
}

nlohmann::json PolicyFit::Hyperparameters() const {
  nlohmann::json h = SettingsJson();
  h["type"] = ToString(type);
  h["loss"] = ToString(loss);
  if (type == ModelType::kRbf) h["normalised"] = normalised;
  if (validated) h["validation_error"] = validation_error;
  return h;
}

double ResidualRms(const PolicyModel& model, const PolicyResiduals& r) {
  double squared = 0.0, target = 0.0;
  MaskedError(model, r, {}, 0, &squared, &target);
  return r.rows.rows() > 0
             ? std::sqrt(squared / static_cast<double>(r.rows.rows()))
             : 0.0;
}

int PolicyCentreCount(const PolicyFitOptions& options, int64_t equations,
                      int dim) {
  if (options.centres) return *options.centres;
  return std::min(AutoCentreCount(equations / dim, dim),
                  std::max(1, kMaxAutoPolicyWeights / dim));
}

RbfPolicyChoice ChooseRbfPolicy(const PolicyResiduals& r,
                                const PolicyFitOptions& options,
                                int64_t equations) {
  const auto start = std::chrono::steady_clock::now();
  const int dim = r.dim;
  RbfPolicyChoice out;
  out.asked = PolicyCentreCount(options, equations, dim);
  KMeansOptions kmeans;
  kmeans.seed = options.seed;
  out.centres = KMeansCentres(r.x, out.asked, kmeans);
  out.length_scale = MeanNearestCentreDistance(out.centres, r.x);
  out.centres_seconds = SecondsSince(start);

  HyperparameterSearchOptions search;
  search.width_factors = kWidthFactors;
  search.ridge_factors = kRidgeFactors;
  // A bounded subsample: 8 samples per weight, 2000…20 000 (each costs
  // the same in the Kronecker accumulation, whatever its rows).
  const int weights = static_cast<int>(out.centres.rows()) * dim;
  search.max_samples =
      std::clamp<int64_t>(int64_t{8} * weights, kMinSearchSamples, 20000);
  // Every width while the whole data set is searched: with this fine grid
  // the held-out error of small data sets has local minima (the sinusoid
  // toy stops at a bad one). On a subsample of a larger one the shared
  // rule (two widths without gain) — measured on the 7-link arm, N = 10⁵,
  // K = 100: the same width as the whole grid (unknown projection), a
  // wider one with a better test nUPE (known: 3.7e-4 against 5.3e-4),
  // at a third of the search's cost.
  // Widths on a plateau (held-out errors within 5 %) do not count: on the
  // same arm with the unknown projection the widest three widths were
  // within 1 % of each other, and stopping there chose σ = 32× the length
  // scale (test nUPE 9.2e-2) over 2.8× four widths further (1.0e-3).
  search.width_patience = r.size() > search.max_samples ? 2 : 0;
  search.width_plateau = 0.05;
  // From 4× the length scale outwards, not from the widest down: on 40
  // data sets of the 7-link arm (5 policies, 2·10⁴ and 10⁵ samples,
  // noise 0 and 0.01, projection known and unknown) 293 widths instead of
  // 343, the same choices on 38 (the other two, sinusoidal, 10⁵, unknown:
  // 5.7× instead of 22.6×, test nUPE 2.4 instead of 3.5); the target case
  // of issue 21 (limit cycle, 10⁵, unknown) 6 widths instead of 10.
  search.start_width_factor = 4.0;
  // One fold held out (700 weights > all_folds_max_parameters): its rows
  // are scored directly, only the training part is accumulated (the 7-link
  // arm, N = 10⁵, unknown projection: the search 0.76 → 0.60 CPU-s, the
  // same choice).
  search.score_held_out_rows = true;
  // And only the ridges around the last width's best are solved.
  search.local_ridge_search = true;
  search.validation_fraction = options.validation_fraction;
  search.seed = options.seed;
  search.threads = options.solver.threads;
  out.choice = SearchHyperparameters(
      [&](double width) -> std::unique_ptr<LinearRows> {
        return MakeRbfRows(r, out.centres, width, options.normalised);
      },
      out.length_scale, options.width, options.regularization, search, r.path);
  out.search_seconds = SecondsSince(start) - out.centres_seconds;
  return out;
}

PolicyFit FitPolicy(const PolicyResiduals& r, const PolicyFitOptions& options) {
  if (r.size() == 0 || r.rows.rows() == 0) {
    ThrowInputError(
        r.path, "no samples to fit the policy to" +
                    (r.left_out > 0 ? " (all " + std::to_string(r.left_out) +
                                          " have u = 0 or no information)"
                                    : std::string()));
  }
  PolicyFit fit;
  fit.type = options.type;
  fit.normalised = options.normalised;
  fit.loss = options.solver.loss;
  fit.samples = r.size();
  fit.rows = r.rows.rows();
  fit.left_out = r.left_out;
  const int dim = r.dim;

  fit.centres_auto = !options.centres.has_value();
  const auto start = std::chrono::steady_clock::now();
  double centres_seconds = 0.0, search_seconds = 0.0;
  std::string details;
  int asked = 0;
  RowMatrix centres;
  if (options.type == ModelType::kRbf) {
    const RbfPolicyChoice chosen = ChooseRbfPolicy(r, options, r.rows.rows());
    asked = chosen.asked;
    centres = chosen.centres;
    fit.length_scale = chosen.length_scale;
    centres_seconds = chosen.centres_seconds;
    search_seconds = chosen.search_seconds;
    const HyperparameterChoice& choice = chosen.choice;
    fit.centres = static_cast<int>(centres.rows());
    const std::unique_ptr<PolicyRows> rows =
        MakeRbfRows(r, centres, choice.width, options.normalised);
    // Without a robust loss a large problem goes to the normal equations
    // (solvers/selection/solver_path.h's rule; Kronecker-structured,
    // solvers/linalg/kronecker_normal_equations.h), small ones to Ceres.
    const SolverPathChoice path = ChooseSolverPath(
        options.solver, r.rows.rows(), rows->num_parameters(), 1.0, r.path);
    SolverSpec final_solver = options.solver;
    if (path.path == SolverPath::kNormalEquations) {
      final_solver.linear_solver = LinearSolverKind::kNormalEquations;
    }
    const FinalLinearFit final_fit =
        FitLinearRowsFinal(*rows, choice.ridge, final_solver, r.path);
    fit.training["path"] = ToString(path.path);
    fit.training["path_reason"] = path.reason;
    fit.width = choice.width;
    fit.regularization = choice.ridge;
    fit.width_auto = choice.width_searched;
    fit.regularization_auto = choice.ridge_searched;
    fit.validated = choice.validated;
    fit.validation_error = choice.validation_error;
    fit.converged = final_fit.converged;
    fit.training.update(final_fit.training);
    fit.model = std::make_shared<RbfPolicy>(
        GaussianRbf(centres, choice.width),
        RowMatrix(Eigen::Map<const RowMatrix>(final_fit.w.data(),
                                              centres.rows(), dim)),
        options.normalised);
    details = Indent(choice.Describe()) +
              "  solver path: " + ToString(path.path) + " (" + path.reason +
              ")\n" + Indent(final_fit.report);
  } else {
    asked = options.centres ? *options.centres : AutoLocalModels(r);
    KMeansOptions kmeans;
    kmeans.seed = options.seed;
    centres = KMeansCentres(r.x, asked, kmeans);
    fit.centres = static_cast<int>(centres.rows());
    fit.length_scale = MeanNearestCentreDistance(centres, r.x);
    centres_seconds = SecondsSince(start);
    FitLocalLinear(r, options, centres, &fit, &details);
  }
  const double fit_seconds =
      SecondsSince(start) - centres_seconds - search_seconds;
  // The RBF fit's rows are the residuals: their RMS is already known.
  fit.training_rms = fit.training.contains("rms_residual")
                         ? fit.training["rms_residual"].get<double>()
                         : ResidualRms(*fit.model, r);
  fit.training["training_rms"] = fit.training_rms;

  std::ostringstream out;
  out << "policy fit: " << fit.model->type() << " (" << r.kind << " residual), "
      << fit.samples << " samples, " << fit.rows << " residual rows";
  if (r.left_out > 0) out << ", " << r.left_out << " left out";
  out << "\n  centres: " << fit.centres
      << (fit.centres_auto ? " (auto, k-means++)" : " (k-means++)");
  if (fit.centres < asked) {
    out << " (only " << fit.centres << " distinct states)";
  }
  out << ", length scale " << Format("%.4g", fit.length_scale) << "\n";
  if (options.type != ModelType::kRbf) {  // the RBF search describes itself
    out << "  width: " << Format("%.4g", fit.width)
        << (fit.width_auto
                ? " (auto, " + Format("%.3g", fit.width / fit.length_scale) +
                      " × length scale)"
                : " (given)")
        << ", regularization: " << Format("%.4g", fit.regularization)
        << (fit.regularization_auto ? " (auto)" : " (given)") << "\n";
  }
  out << details;
  {
    char line[160];
    std::snprintf(line, sizeof(line),
                  "  time: centres %.3f s, hyper-parameter search %.3f s, "
                  "final fit %.3f s\n",
                  centres_seconds, search_seconds, fit_seconds);
    out << line;
  }
  out << "  training RMS residual: " << Format("%.4g", fit.training_rms)
      << "\n";
  fit.report = out.str();
  return fit;
}

}  // namespace nullspace::internal
