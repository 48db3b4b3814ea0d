#include "solvers/methods/constraint_fit.h"

#include <ceres/ceres.h>

#include <Eigen/Eigenvalues>
#include <Eigen/SVD>
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <functional>
#include <limits>

#include "base/parallel_for.h"
#include "problems/rows/constraint_residual.h"
#include "solvers/linalg/ceres_options.h"
#include "solvers/linalg/linear_least_squares.h"
#include "solvers/methods/component_fit.h"
#include "solvers/methods/state_index.h"
#include "solvers/selection/hyperparameter_search.h"
#include "solvers/selection/rbf_centres.h"
#include <nullspace/base/error.h>
#include <nullspace/base/random.h>

namespace nullspace::internal {
namespace {

// Samples per Ceres residual block without a robust loss.
constexpr int64_t kBatch = 32;
constexpr double kInfinity = std::numeric_limits<double>::infinity();

// The motions in the space the rows act on: u (C = I) or J u (form task).
RowMatrix TaskMotions(const RowMatrix& u, const RowMatrix* jacobian, int m) {
  if (jacobian == nullptr) return u;
  const int dim = static_cast<int>(u.cols());
  RowMatrix c(u.rows(), m);
  for (int64_t n = 0; n < u.rows(); ++n) {
    c.row(n) = (Eigen::Map<const RowMatrix>(jacobian->row(n).data(), m, dim) *
                u.row(n).transpose())
                   .transpose();
  }
  return c;
}

// Eigen-decomposition of a weighted scatter Σ w_n c_n c_nᵀ: the k smallest
// eigenvectors as rows (k×m) and all eigenvalues ascending.
RowMatrix SmallestEigenvectors(const Eigen::MatrixXd& scatter, int k,
                               Eigen::VectorXd* values) {
  Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd> eigen(scatter);
  if (values != nullptr) *values = eigen.eigenvalues();
  return eigen.eigenvectors().leftCols(k).transpose();
}

// The orthogonal k×k R maximising tr(R W Tᵀ): W rotated onto T.
RowMatrix AlignTo(const RowMatrix& w, const RowMatrix& target) {
  Eigen::JacobiSVD<Eigen::MatrixXd> svd(
      target * w.transpose(), Eigen::ComputeFullU | Eigen::ComputeFullV);
  return svd.matrixU() * svd.matrixV().transpose() * w;
}

// Local eigenvector rows at every centre, aligned along a nearest-neighbour
// tree of the centres (Prim's order) so that neighbouring Λ_j agree in sign
// and rotation (otherwise their blend Σ b_j Λ_j could cancel).
RowMatrix LocalStart(const RowMatrix& features, const RowMatrix& c,
                     const RowMatrix& centres, const RowMatrix& constant,
                     int k) {
  const int kk = static_cast<int>(features.cols());
  const int m = static_cast<int>(c.cols());
  std::vector<RowMatrix> local(kk);
  for (int j = 0; j < kk; ++j) {
    const Eigen::MatrixXd scatter =
        c.transpose() * features.col(j).asDiagonal() * c;
    local[j] = SmallestEigenvectors(scatter, k, nullptr);
  }
  std::vector<char> done(kk, 0);
  std::vector<double> distance(kk, std::numeric_limits<double>::infinity());
  std::vector<int> parent(kk, -1);
  // The root is aligned to the constant solution.
  local[0] = AlignTo(local[0], constant);
  int next = 0;
  for (int step = 0; step < kk; ++step) {
    const int j = next;
    done[j] = 1;
    if (parent[j] >= 0) local[j] = AlignTo(local[j], local[parent[j]]);
    double best = std::numeric_limits<double>::infinity();
    next = -1;
    for (int i = 0; i < kk; ++i) {
      if (done[i]) continue;
      const double d = (centres.row(i) - centres.row(j)).squaredNorm();
      if (d < distance[i]) distance[i] = d, parent[i] = j;
      if (distance[i] < best) best = distance[i], next = i;
    }
    if (next < 0) break;
  }
  RowMatrix w(kk, int64_t{k} * m);
  for (int j = 0; j < kk; ++j) {
    w.row(j) = Eigen::Map<const Eigen::RowVectorXd>(local[j].data(), k * m);
  }
  return w;
}

struct Trial {
  RowMatrix w;
  double objective = std::numeric_limits<double>::infinity();
  bool converged = true;
  int iterations = 0;
};

// Σ‖P_M u‖² over the samples; +inf where M is rank deficient.
double Objective(const ConstraintSamples& samples, const RowMatrix& w) {
  Eigen::VectorXd r(ConstraintResidualSize(samples));
  double sum = 0.0;
  for (int64_t n = 0; n < samples.motions->rows(); ++n) {
    if (!ConstraintResidual(samples, n, w.data(), r.data(), nullptr)) {
      return std::numeric_limits<double>::infinity();
    }
    sum += r.squaredNorm();
  }
  return sum;
}

// Candidates of the held-out search are refined to a looser tolerance and
// at most this many iterations (enough to rank them).
constexpr int kSearchIterations = 15;

// At most this many samples (training and held-out parts together) take
// part in the width/λ search.
constexpr int64_t kMaxSearchSamples = 4000;

// `rows` itself when it has at most `count` entries, else a fixed-seed
// random subset of `count` of them in ascending order.
std::vector<int64_t> RandomSubset(std::vector<int64_t> rows, size_t count,
                                  uint64_t seed) {
  if (rows.size() <= count) return rows;
  Random rng(seed);
  rng.Shuffle(&rows);
  rows.resize(count);
  std::sort(rows.begin(), rows.end());
  return rows;
}

// `threads`: Ceres' threads (1 when the caller runs refinements on threads
// of its own).
Trial Refine(const ConstraintSamples& samples, RowMatrix w,
             const RowMatrix& prior, double ridge, const SolverSpec& solver,
             bool search, int threads) {
  const int64_t s = samples.motions->rows();
  const int p = static_cast<int>(w.size());
  ceres::Problem::Options problem_options;
  ceres::Problem problem(problem_options);
  const bool robust = solver.loss != LossKind::kNone;
  const int64_t batch = robust ? 1 : kBatch;
  for (int64_t begin = 0; begin < s; begin += batch) {
    problem.AddResidualBlock(
        new ConstraintCost(samples, begin, std::min(s, begin + batch)),
        robust ? MakeLoss(solver) : nullptr, w.data());
  }
  if (ridge > 0.0) {
    problem.AddResidualBlock(
        new ConstraintPriorCost(
            Eigen::Map<const Eigen::VectorXd>(prior.data(), p),
            std::sqrt(ridge * static_cast<double>(s))),
        nullptr, w.data());
  }
  Trial trial;
  if (!std::isfinite(Objective(samples, w))) return trial;  // bad start
  ProblemShape shape{s * ConstraintResidualSize(samples), p, false};
  ceres::Solver::Options options = MakeNonlinearSolverOptions(solver, shape);
  // The final fit stops at a relative decrease of 1e-7: the prior term
  // dominates the cost and, past that, LM grinds along the scale direction
  // the data term ignores (parabola: 101 → 29 iterations, test nPPE
  // 2.11e-5 → 2.10e-5).
  options.function_tolerance = search ? 1e-6 : 1e-7;
  options.num_threads = threads;
  if (search) {
    options.max_num_iterations =
        std::min(options.max_num_iterations, kSearchIterations);
  }
  ceres::Solver::Summary summary;
  ceres::Solve(options, &problem, &summary);  // glog: QuietCeresLogging
  trial.converged = summary.termination_type == ceres::CONVERGENCE;
  trial.iterations = static_cast<int>(summary.iterations.size());
  trial.objective = Objective(samples, w);
  trial.w = std::move(w);
  return trial;
}

// Runs task(i) for i in [0, count) on up to `threads` threads (each task on
// one thread; results go wherever the task writes them).
void RunOnThreads(int count, int threads,
                  const std::function<void(int)>& task) {
  const int workers = std::max(1, std::min(ResolveThreads(threads), count));
  RunWorkers(workers, [&](int t) {
    for (int i = t; i < count; i += workers) task(i);
  });
}

RowMatrix Rows(const ConstRowMatrixRef& m, const std::vector<int64_t>& rows) {
  RowMatrix out(static_cast<int64_t>(rows.size()), m.cols());
  for (size_t i = 0; i < rows.size(); ++i) out.row(i) = m.row(rows[i]);
  return out;
}

// A k×m matrix as the one-feature weights 1×(k·m), row-major.
RowMatrix Flat(const RowMatrix& m) {
  return Eigen::Map<const RowMatrix>(m.data(), 1, m.size());
}

// One k: the constant solution, or the RBF fit with its search.
struct RowsResult {
  std::shared_ptr<const ConstraintModel> model;
  double validation_error = 0.0, training_error = 0.0;
  double width = 0.0, regularization = 0.0;
  int centres = 0;
  bool converged = true;
  std::string search;
};

class Fitter {
 public:
  Fitter(const ProblemSpec& spec, const Dataset& data, const RowMatrix& u,
         const ConstraintFitOptions& options)
      : spec_(spec), data_(data), u_(u), options_(options) {
    dim_ = data.dim;
    task_ = spec.constraint.form == ConstraintForm::kTask;
    m_ = task_ ? data.task_rows : dim_;
    if (task_) jacobian_ = data.task_jacobian;
    c_ = TaskMotions(u_, task_ ? &jacobian_ : nullptr, m_);
    const std::vector<char> held =
        HeldOutMask(u_.rows(), options.validation_fraction, spec.seed);
    for (int64_t n = 0; n < u_.rows(); ++n) {
      (held[n] ? validation_ : train_).push_back(n);
    }
    // The width/λ search fits and scores at most kMaxSearchSamples of them
    // (fixed-seed subsets of both parts), so that its cost stops growing
    // with the data; the chosen model is fitted on every sample.
    const double f = options.validation_fraction;
    search_train_ = RandomSubset(
        train_, static_cast<size_t>(std::ceil((1.0 - f) * kMaxSearchSamples)),
        spec.seed);
    search_validation_ = RandomSubset(
        validation_, static_cast<size_t>(std::ceil(f * kMaxSearchSamples)),
        spec.seed + 1);
  }

  int task_rows() const { return m_; }

  // The eigenvalues of Σ c cᵀ (ascending) and its k smallest eigenvectors.
  RowMatrix Constant(int k, Eigen::VectorXd* values) const {
    return SmallestEigenvectors(c_.transpose() * c_, k, values);
  }

  RowsResult Fit(int k) {
    const RowMatrix constant = Constant(k, nullptr);
    RowsResult result;
    const bool rbf = spec_.constraint.form != ConstraintForm::kConstant;
    if (!rbf) {
      result.model = std::make_shared<ConstraintModel>(
          "constant", dim_, k, m_, std::nullopt, Flat(constant));
      result.centres = 0;
    } else {
      FitRbf(k, constant, &result);
    }
    // Scores of the chosen model: held-out (refit without the held-out
    // part for the constant form, whose choice involves no search) and
    // training.
    if (!rbf) {
      const RowMatrix c_train = Rows(c_, train_);
      const RowMatrix w_train =
          SmallestEigenvectors(c_train.transpose() * c_train, k, nullptr);
      result.validation_error = Score(
          ConstraintModel("constant", dim_, k, m_, std::nullopt, Flat(w_train)),
          validation_);
    }
    result.training_error = Score(*result.model, All());
    return result;
  }

 private:
  std::vector<int64_t> All() const {
    std::vector<int64_t> all(static_cast<size_t>(u_.rows()));
    for (int64_t n = 0; n < u_.rows(); ++n) all[n] = n;
    return all;
  }

  // Σ‖A u‖² / Σ‖u‖² of `model` over the samples `rows`.
  double Score(const ConstraintModel& model,
               const std::vector<int64_t>& rows) const {
    double annihilated = 0.0, energy = 0.0;
    RowMatrix a;
    for (const int64_t n : rows) {
      const double* j = task_ ? jacobian_.row(n).data() : nullptr;
      if (!model.Rows(data_.x.row(n).data(), j, &a)) {
        return std::numeric_limits<double>::infinity();
      }
      annihilated += (a * u_.row(n).transpose()).squaredNorm();
      energy += u_.row(n).squaredNorm();
    }
    return annihilated / std::max(energy, 1e-300);
  }

  ConstraintSamples SamplesOf(const RowMatrix& features, const RowMatrix& u,
                              const RowMatrix* jacobian, int k) const {
    ConstraintSamples s;
    s.features = &features;
    s.motions = &u;
    s.task_jacobian = jacobian;
    s.rows = k;
    s.task_rows = m_;
    return s;
  }

  // The prior's weights W₀: the constant solution at each of `kk` centres.
  RowMatrix Prior(const RowMatrix& constant, int kk, int k) const {
    RowMatrix prior(kk, int64_t{k} * m_);
    for (int j = 0; j < kk; ++j) {
      prior.row(j) =
          Eigen::Map<const Eigen::RowVectorXd>(constant.data(), k * m_);
    }
    return prior;
  }

  // Best of the starts for one width and prior weight on the samples `rows`.
  Trial BestStart(const RowMatrix& features, const RowMatrix& centres,
                  const std::vector<int64_t>& rows, const RowMatrix& constant,
                  int k, double ridge, int starts, bool final,
                  int threads) const {
    const RowMatrix f = Rows(features, rows);
    const RowMatrix u = Rows(u_, rows);
    const RowMatrix c = Rows(c_, rows);
    RowMatrix jac;
    if (task_) jac = Rows(jacobian_, rows);
    const ConstraintSamples samples =
        SamplesOf(f, u, task_ ? &jac : nullptr, k);
    const RowMatrix prior =
        Prior(constant, static_cast<int>(features.cols()), k);
    const RowMatrix local = LocalStart(f, c, centres, constant, k);
    std::vector<RowMatrix> guesses = {local, prior};
    Random rng(spec_.seed);
    while (static_cast<int>(guesses.size()) < starts) {
      RowMatrix g = local;
      for (int64_t i = 0; i < g.size(); ++i) g.data()[i] += 0.3 * rng.Normal();
      guesses.push_back(g);
    }
    guesses.resize(static_cast<size_t>(std::max(1, starts)));
    // Every start gets the short refinement; the best is then refined to
    // convergence (unless this is a candidate of the search).
    // The starts run on threads of their own when `threads` > 1 (each
    // Ceres solve then on one); the lowest objective wins, ties the
    // earlier start, so the result does not depend on the thread count.
    std::vector<Trial> trials(guesses.size());
    const int count = static_cast<int>(guesses.size());
    RunOnThreads(count, threads, [&](int i) {
      trials[i] = Refine(samples, guesses[i], prior, ridge, spec_.solver, true,
                         count > 1 && threads > 1 ? 1 : threads);
    });
    Trial best;
    for (Trial& t : trials) {
      if (t.objective < best.objective) best = std::move(t);
    }
    if (!final || !std::isfinite(best.objective)) return best;
    return Refine(samples, best.w, prior, ridge, spec_.solver, false, threads);
  }

  void FitRbf(int k, const RowMatrix& constant, RowsResult* result) {
    const int64_t s = u_.rows();
    // Fewer centres than a policy fit's: the rows vary slowly, and the
    // prior ties them to the constant solution (s/8 "equations"; s/4 was
    // measured on the parabola, 1000 and 2100 samples: 31 and 65 centres,
    // test nPPE 2.1e-5 and 2.8e-6 in 0.14 and 0.87 s CPU, where 20 and 31
    // centres give 4.1e-5 and 3.7e-6 in 0.08 and 0.26 s — the fit's cost
    // grows as samples × centres², and CCL's learner reaches 1e-2–0.4).
    const RbfCentres placed = PlaceRbfCentres(spec_, data_.x, s / 8 + 1, {});
    result->centres = static_cast<int>(placed.centres.rows());
    std::vector<double> widths, ridges;
    if (spec_.model.width) {
      widths = {*spec_.model.width};
    } else {
      for (double f : options_.width_factors) {
        widths.push_back(f * placed.length_scale);
      }
    }
    if (spec_.model.regularization) {
      ridges = {*spec_.model.regularization};
    } else {
      ridges = options_.ridge_factors;
    }
    double best_error = std::numeric_limits<double>::infinity();
    double best_width = widths.front(), best_ridge = ridges.front();
    const bool search = widths.size() > 1 || ridges.size() > 1;
    const int threads = ResolveThreads(spec_.solver.threads);
    const QuietCeresLogging quiet;  // for the threads' ceres::Solve calls
    if (search) {
      // Every width/λ pair on threads of its own; the results are read in
      // the grid's order (ties: the earlier), whatever the thread count.
      const int count = static_cast<int>(widths.size() * ridges.size());
      std::vector<double> errors(count, kInfinity);
      RunOnThreads(count, threads, [&](int i) {
        const double width = widths[i / ridges.size()];
        const double ridge = ridges[i % ridges.size()];
        const RowMatrix features = NormalisedFeatureMatrix(
            GaussianRbf(placed.centres, width), data_.x);
        const Trial t = BestStart(features, placed.centres, search_train_,
                                  constant, k, ridge, 1, false, 1);
        if (std::isfinite(t.objective)) {
          const ConstraintModel model(task_ ? "task" : "state", dim_, k, m_,
                                      GaussianRbf(placed.centres, width), t.w);
          errors[i] = Score(model, search_validation_);
        }
      });
      for (int i = 0; i < count; ++i) {
        const double width = widths[i / ridges.size()];
        const double ridge = ridges[i % ridges.size()];
        char line[160];
        std::snprintf(line, sizeof line,
                      "    k %d, width %.4g, λ %.3g: held-out Σ‖Au‖²/Σ‖u‖² "
                      "%.4e\n",
                      k, width, ridge, errors[i]);
        result->search += line;
        if (errors[i] < best_error) {
          best_error = errors[i];
          best_width = width;
          best_ridge = ridge;
        }
      }
    }
    if (search && !std::isfinite(best_error)) {
      ThrowInputError(data_.path,
                      "constraint learning: no width and regularization gave "
                      "rows of full rank (degenerate data)");
    }
    const GaussianRbf basis(placed.centres, best_width);
    const RowMatrix features = NormalisedFeatureMatrix(basis, data_.x);
    Trial t;
    if (static_cast<int64_t>(search_train_.size() + search_validation_.size()) <
        s) {
      // Many samples: the starts are compared on the search's samples, and
      // only the best is refined on every sample (4 starts on 10⁵ samples
      // were most of the fit's time).
      std::vector<int64_t> rows = search_train_;
      rows.insert(rows.end(), search_validation_.begin(),
                  search_validation_.end());
      std::sort(rows.begin(), rows.end());
      const Trial start =
          BestStart(features, placed.centres, rows, constant, k, best_ridge,
                    spec_.constraint.starts, false, threads);
      if (std::isfinite(start.objective)) {
        const ConstraintSamples samples =
            SamplesOf(features, u_, task_ ? &jacobian_ : nullptr, k);
        t = Refine(samples, start.w,
                   Prior(constant, static_cast<int>(features.cols()), k),
                   best_ridge, spec_.solver, false, threads);
      }
    } else {
      t = BestStart(features, placed.centres, All(), constant, k, best_ridge,
                    spec_.constraint.starts, true, threads);
    }
    if (!std::isfinite(t.objective)) {
      ThrowInputError(data_.path,
                      "constraint learning: the rows are rank deficient at "
                      "some sample from every start (degenerate data)");
    }
    result->model = std::make_shared<ConstraintModel>(task_ ? "task" : "state",
                                                      dim_, k, m_, basis, t.w);
    result->width = best_width;
    result->regularization = best_ridge;
    result->converged = t.converged;
    if (search) {
      result->validation_error = best_error;
    } else {  // fixed width and λ: still a held-out score (for rows: auto)
      const Trial held = BestStart(features, placed.centres, search_train_,
                                   constant, k, best_ridge, 1, false, threads);
      result->validation_error =
          std::isfinite(held.objective)
              ? Score(ConstraintModel(task_ ? "task" : "state", dim_, k, m_,
                                      basis, held.w),
                      search_validation_)
              : std::numeric_limits<double>::infinity();
    }
  }

  const ProblemSpec& spec_;
  const Dataset& data_;
  const RowMatrix& u_;
  const ConstraintFitOptions& options_;
  int dim_ = 0, m_ = 0;
  bool task_ = false;
  RowMatrix jacobian_, c_;
  std::vector<int64_t> train_, validation_;
  std::vector<int64_t> search_train_, search_validation_;  // ⊆ the above
};

// Revisited states whose motions c_n (in the rows' m-dimensional space)
// span more than m − k dimensions: with one constraint at a state they lie
// in its (m − k)-dimensional null space. Sets the fit's counts; returns the
// warning line (empty when every revisit is consistent).
std::string CheckRevisits(const Dataset& used, const RowMatrix& c, int k,
                          ConstraintFit* fit) {
  const int m = static_cast<int>(c.cols());
  const StateIndex index(used.x);
  double worst = 0.0;
  int64_t worst_row = -1;
  for (const StateGroup& group : GroupStates(index, 0.0)) {
    if (group.rows.size() < 2) continue;
    ++fit->revisited_states;
    RowMatrix motions(static_cast<int64_t>(group.rows.size()), m);
    for (size_t i = 0; i < group.rows.size(); ++i) {
      motions.row(static_cast<int64_t>(i)) = c.row(group.rows[i]);
    }
    const Eigen::VectorXd sigma = Eigen::JacobiSVD<Eigen::MatrixXd>(motions)
                                      .singularValues();  // descending
    const double total = sigma.squaredNorm();
    if (!(total > 0.0)) continue;
    const int keep = std::max(0, m - k);
    const double outside = sigma.size() > keep
                               ? sigma.tail(sigma.size() - keep).squaredNorm()
                               : 0.0;
    const double share = outside / total;
    if (share > kInconsistentShare) {
      ++fit->inconsistent_states;
      if (share > worst) worst = share, worst_row = group.rows.front();
    }
  }
  if (fit->inconsistent_states == 0) return "";
  char line[400];
  std::snprintf(line, sizeof line,
                "  warning: the constraint is inconsistent between visits of "
                "the same state: at %lld of %lld revisited states the motions "
                "span more than m − k = %d dimensions (worst at line %lld: "
                "%.3g of their energy outside); no single A(x) explains "
                "them\n",
                static_cast<long long>(fit->inconsistent_states),
                static_cast<long long>(fit->revisited_states), m - k,
                static_cast<long long>(used.LineOf(worst_row)), worst);
  return line;
}

}  // namespace

nlohmann::json ConstraintFit::Hyperparameters() const {
  nlohmann::json errors = nlohmann::json::array();
  for (const double e : rows_errors) {
    errors.push_back(std::isfinite(e) ? nlohmann::json(e) : nlohmann::json());
  }
  return {{"rows", rows},
          {"rows_auto", rows_auto},
          {"rows_errors", errors},
          {"centres", centres},
          {"revisited_states", revisited_states},
          {"inconsistent_states", inconsistent_states},
          {"width", width},
          {"regularization", regularization},
          {"validation_error", std::isfinite(validation_error)
                                   ? nlohmann::json(validation_error)
                                   : nlohmann::json()}};
}

ConstraintFit FitConstraint(const ProblemSpec& spec, const Dataset& data,
                            const ConstRowMatrixRef& motions,
                            const ConstraintFitOptions& options) {
  const int dim = data.dim;
  const bool task = spec.constraint.form == ConstraintForm::kTask;
  if (task && !data.has_task_jacobian()) {
    ThrowInputError(data.path,
                    "'constraint: {form: task}' needs the task Jacobian "
                    "columns J1_1…Jm_D");
  }
  if (dim < 2) {
    ThrowInputError(data.path,
                    "constraint learning needs D >= 2 (k rows with k < D)");
  }
  // Motions that are zero carry no direction and are left out.
  const double largest =
      motions.rows() > 0 ? motions.rowwise().norm().maxCoeff() : 0.0;
  if (!(largest > 0.0)) {
    ThrowInputError(data.path,
                    "every null-space motion u is zero: nothing for the "
                    "constraint rows to annihilate");
  }
  std::vector<int64_t> kept;
  for (int64_t n = 0; n < motions.rows(); ++n) {
    if (motions.row(n).norm() > 1e-12 * largest) kept.push_back(n);
  }
  const Dataset used = data.Subset(kept);
  const RowMatrix u = Rows(motions, kept);
  ConstraintFit fit;
  fit.samples = static_cast<int64_t>(kept.size());
  fit.zero_motions = motions.rows() - fit.samples;
  Fitter fitter(spec, used, u, options);
  const int m = fitter.task_rows();
  const int most = std::min(dim, m + 1) - 1;
  if (spec.constraint.rows && *spec.constraint.rows >= dim) {
    ThrowInputError(spec.path,
                    "constraint.rows is " +
                        std::to_string(*spec.constraint.rows) +
                        " but k must be below D = " + std::to_string(dim) +
                        " (k ≥ D rows leave no null space)");
  }
  if (spec.constraint.rows && *spec.constraint.rows > m) {
    ThrowInputError(spec.path, "constraint.rows is " +
                                   std::to_string(*spec.constraint.rows) +
                                   " but the task Jacobian has only " +
                                   std::to_string(m) + " rows");
  }
  if (fit.samples < 2) {
    ThrowInputError(data.path,
                    "constraint learning needs at least 2 non-zero motions");
  }
  // Are k rows determined? The motions must span m − k dimensions (for the
  // state-dependent forms: at least globally).
  Eigen::VectorXd values;
  fitter.Constant(1, &values);
  const double top = values.maxCoeff();
  int span = 0;
  for (int i = 0; i < values.size(); ++i) span += values[i] > 1e-12 * top;
  auto determined = [&](int k) { return span >= m - k; };
  std::vector<int> candidates;
  if (spec.constraint.rows) {
    const int k = *spec.constraint.rows;
    if (!determined(k) || (spec.constraint.form == ConstraintForm::kConstant &&
                           values.size() > k && !(values[k] > 1e-12 * top))) {
      ThrowInputError(
          data.path,
          "the motions span only " + std::to_string(span) + " of " +
              std::to_string(m) + " dimensions: " + std::to_string(k) +
              " constraint rows are not determined (the data "
              "must span " +
              std::to_string(m - k) + "; too few or too similar samples)");
    }
    candidates = {k};
  } else {
    fit.rows_auto = true;
    for (int k = 1; k <= most; ++k) candidates.push_back(k);
  }
  RowsResult chosen;
  std::string search;
  int chosen_k = 0;
  for (const int k : candidates) {
    RowsResult r = fitter.Fit(k);
    fit.rows_errors.push_back(r.validation_error);
    search += r.search;
    char line[160];
    std::snprintf(line, sizeof line,
                  "    k %d: held-out Σ‖Au‖²/Σ‖u‖² %.4e, training %.4e\n", k,
                  r.validation_error, r.training_error);
    search += line;
    const bool pass =
        !fit.rows_auto || r.validation_error <= kRowsAutoThreshold;
    if (pass || chosen_k == 0) {
      if (pass || !chosen.model) {
        chosen = std::move(r);
        chosen_k = k;
      }
    }
    if (fit.rows_auto && !pass) break;  // more rows only annihilate less
  }
  std::string warning;
  if (fit.rows_auto && !(fit.rows_errors.front() <= kRowsAutoThreshold)) {
    char line[200];
    std::snprintf(line, sizeof line,
                  "  warning: even one row leaves %.3g of the motions' energy "
                  "(threshold %.3g): the data may not be constrained; k = 1 "
                  "kept\n",
                  fit.rows_errors.front(), kRowsAutoThreshold);
    warning = line;
  }
  warning += CheckRevisits(
      used, TaskMotions(u, task ? &used.task_jacobian : nullptr, m), chosen_k,
      &fit);
  fit.model = chosen.model;
  fit.rows = chosen_k;
  fit.centres = chosen.centres;
  fit.width = chosen.width;
  fit.regularization = chosen.regularization;
  fit.validation_error = chosen.validation_error;
  fit.training_error = chosen.training_error;
  fit.converged = chosen.converged;
  char line[300];
  std::snprintf(line, sizeof line,
                "  constraint fit: form %s, k = %d row%s%s, %lld motions "
                "(%lld zero left out)",
                ToString(spec.constraint.form), fit.rows,
                fit.rows == 1 ? "" : "s", fit.rows_auto ? " (auto)" : "",
                static_cast<long long>(fit.samples),
                static_cast<long long>(fit.zero_motions));
  fit.report = line;
  if (fit.centres > 0) {
    std::snprintf(
        line, sizeof line, ", %d centres, width %.4g, prior λ %.3g, %d start%s",
        fit.centres, fit.width, fit.regularization, spec.constraint.starts,
        spec.constraint.starts == 1 ? "" : "s");
    fit.report += line;
  }
  std::snprintf(line, sizeof line,
                "\n  Σ‖Au‖²/Σ‖u‖²: training %.4e, held-out %.4e\n",
                fit.training_error, fit.validation_error);
  fit.report += line + warning + search;
  return fit;
}

}  // namespace nullspace::internal
