#include "solvers/policy_fit.h"

#include <ceres/ceres.h>
#include <glog/logging.h>

#include <Eigen/Cholesky>
#include <Eigen/Eigenvalues>
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>
#include <numeric>
#include <random>
#include <sstream>
#include <thread>

#include "base/error.h"
#include "models/local_linear_policy.h"
#include "models/rbf_policy.h"

namespace nullspace {
namespace {

// Candidate widths are base × 2^(i/2), i = −4…10; candidate ridge weights are
// c × (mean diagonal of the normal matrix).
constexpr double kWidthFactors[] = {0.25,   0.3536,  0.5,    0.7071,  1.0,
                                    1.4142, 2.0,     2.8284, 4.0,     5.6569,
                                    8.0,    11.3137, 16.0,   22.6274, 32.0};
constexpr double kRidgeFactors[] = {1e-10, 1e-8, 1e-6, 1e-4, 1e-3, 1e-2, 1e-1};

std::string Format(const char* format, double value) {
  char buffer[64];
  std::snprintf(buffer, sizeof(buffer), format, value);
  return buffer;
}

// Normal equations of a linear least-squares problem; only the lower
// triangle of h is maintained.
struct Normal {
  MatrixXd h;
  VectorXd g;
  explicit Normal(Eigen::Index p = 0)
      : h(MatrixXd::Zero(p, p)), g(VectorXd::Zero(p)) {}
  Normal& operator+=(const Normal& o) {
    h += o.h;
    g += o.g;
    return *this;
  }
  Normal operator-(const Normal& o) const {
    Normal out;
    out.h = h - o.h;
    out.g = g - o.g;
    return out;
  }
  double MeanDiagonal() const {
    return h.rows() > 0 ? h.diagonal().mean() : 0.0;
  }
};

// Adds sample n's rows, as kron(f_n, r_j) scaled by √weight, for every n in
// `samples` with weight > 0. θ index k·D + d (W row-major, a = Wᵀf).
void Accumulate(const PolicyResiduals& r, const RowMatrix& features,
                const VectorXd* weights, const std::vector<int64_t>& samples,
                Normal* out) {
  const int dim = r.dim;
  const Eigen::Index f_count = features.cols();
  const Eigen::Index p = f_count * dim;
  constexpr Eigen::Index kBatch = 256;
  RowMatrix batch(kBatch, p);
  VectorXd target(kBatch);
  Eigen::Index used = 0;
  auto flush = [&]() {
    if (used == 0) return;
    const auto b = batch.topRows(used);
    out->h.selfadjointView<Eigen::Lower>().rankUpdate(b.transpose());
    out->g.noalias() += b.transpose() * target.head(used);
    used = 0;
  };
  for (int64_t n : samples) {
    const double w = weights ? (*weights)(n) : 1.0;
    if (!(w > 0.0)) continue;
    const double scale = std::sqrt(w);
    for (int64_t j = r.begin[n]; j < r.begin[n + 1]; ++j) {
      if (used == kBatch) flush();
      double* row = batch.row(used).data();
      for (Eigen::Index k = 0; k < f_count; ++k) {
        const double fk = scale * features(n, k);
        for (int d = 0; d < dim; ++d) row[k * dim + d] = fk * r.rows(j, d);
      }
      target(used) = scale * r.targets(j);
      ++used;
    }
  }
  flush();
}

// (H + λI)⁻¹ g; a pseudo-inverse when H + λI is singular (λ = 0 given).
VectorXd SolveRidge(const Normal& n, double lambda) {
  MatrixXd a = n.h.selfadjointView<Eigen::Lower>();
  a.diagonal().array() += lambda;
  Eigen::LLT<MatrixXd> llt(a);
  if (llt.info() == Eigen::Success) {
    VectorXd x = llt.solve(n.g);
    if (x.allFinite()) return x;
  }
  Eigen::SelfAdjointEigenSolver<MatrixXd> eigen(a);
  const VectorXd& ev = eigen.eigenvalues();
  const double threshold = 1e-12 * std::max(ev.cwiseAbs().maxCoeff(), 1e-300);
  VectorXd inverse = VectorXd::Zero(ev.size());
  for (Eigen::Index i = 0; i < ev.size(); ++i) {
    if (ev(i) > threshold) inverse(i) = 1.0 / ev(i);
  }
  const MatrixXd& v = eigen.eigenvectors();
  return v * inverse.asDiagonal() * (v.transpose() * n.g);
}

// k-means++ seeding and Lloyd iterations; fewer centres than asked when
// the states have fewer distinct values.
RowMatrix KMeansCentres(const RowMatrix& x, int count, unsigned seed) {
  const Eigen::Index n = x.rows(), dim = x.cols();
  std::mt19937 rng(seed);
  std::vector<Eigen::Index> chosen;
  chosen.push_back(std::uniform_int_distribution<Eigen::Index>(0, n - 1)(rng));
  VectorXd nearest = (x.rowwise() - x.row(chosen[0])).rowwise().squaredNorm();
  while (static_cast<int>(chosen.size()) < count) {
    const double total = nearest.sum();
    if (!(total > 0.0)) break;
    double pick = std::uniform_real_distribution<double>(0.0, total)(rng);
    Eigen::Index next = n - 1;
    for (Eigen::Index i = 0; i < n; ++i) {
      pick -= nearest(i);
      if (pick < 0.0 && nearest(i) > 0.0) {
        next = i;
        break;
      }
    }
    if (!(nearest(next) > 0.0)) break;
    chosen.push_back(next);
    nearest =
        nearest.cwiseMin((x.rowwise() - x.row(next)).rowwise().squaredNorm());
  }
  RowMatrix centres(static_cast<Eigen::Index>(chosen.size()), dim);
  for (size_t k = 0; k < chosen.size(); ++k) {
    centres.row(static_cast<Eigen::Index>(k)) = x.row(chosen[k]);
  }
  const Eigen::Index k_count = centres.rows();
  std::vector<Eigen::Index> assignment(n, -1);
  for (int iteration = 0; iteration < 20; ++iteration) {
    bool changed = false;
    for (Eigen::Index i = 0; i < n; ++i) {
      Eigen::Index best = 0;
      (centres.rowwise() - x.row(i)).rowwise().squaredNorm().minCoeff(&best);
      if (assignment[i] != best) {
        assignment[i] = best;
        changed = true;
      }
    }
    if (!changed) break;
    RowMatrix sums = RowMatrix::Zero(k_count, dim);
    VectorXd counts = VectorXd::Zero(k_count);
    for (Eigen::Index i = 0; i < n; ++i) {
      sums.row(assignment[i]) += x.row(i);
      counts(assignment[i]) += 1.0;
    }
    for (Eigen::Index k = 0; k < k_count; ++k) {
      if (counts(k) > 0) centres.row(k) = sums.row(k) / counts(k);
    }
  }
  return centres;
}

// Mean distance from each centre to its nearest other centre (the RMS
// spread of the states for one centre; 1 when that is zero too).
double CentreSpacing(const RowMatrix& centres, const RowMatrix& x) {
  const Eigen::Index k = centres.rows();
  if (k >= 2) {
    double sum = 0.0;
    for (Eigen::Index i = 0; i < k; ++i) {
      double best = std::numeric_limits<double>::infinity();
      for (Eigen::Index j = 0; j < k; ++j) {
        if (j != i)
          best = std::min(best, (centres.row(i) - centres.row(j)).norm());
      }
      sum += best;
    }
    if (sum > 0.0 && std::isfinite(sum)) return sum / static_cast<double>(k);
  }
  const double spread =
      std::sqrt((x.rowwise() - centres.row(0)).rowwise().squaredNorm().mean());
  return spread > 0.0 && std::isfinite(spread) ? spread : 1.0;
}

std::unique_ptr<ceres::LossFunction> MakeLoss(LossKind kind, double scale) {
  switch (kind) {
    case LossKind::kNone:
      return nullptr;
    case LossKind::kHuber:
      return std::make_unique<ceres::HuberLoss>(scale);
    case LossKind::kCauchy:
      return std::make_unique<ceres::CauchyLoss>(scale);
  }
  return nullptr;
}

double Rho(const ceres::LossFunction* loss, double squared) {
  if (loss == nullptr) return squared;
  double rho[3];
  loss->Evaluate(squared, rho);
  return rho[0];
}

// Σ_n ρ(‖R_n a(x_n) − y_n‖²) over `samples` and the plain squared sum.
struct Loss {
  double robust = 0.0;
  double squared = 0.0;
  int64_t rows = 0;
};
Loss Evaluate(const PolicyModel& model, const PolicyResiduals& r,
              const std::vector<int64_t>& samples,
              const ceres::LossFunction* loss) {
  Loss out;
  VectorXd a(r.dim);
  for (int64_t n : samples) {
    model.Evaluate(r.x.row(n).data(), a.data());
    const Eigen::Index count = r.RowCount(n);
    const double s = (r.rows.middleRows(r.begin[n], count) * a -
                      r.targets.segment(r.begin[n], count))
                         .squaredNorm();
    out.squared += s;
    out.robust += Rho(loss, s);
    out.rows += count;
  }
  return out;
}

std::vector<int64_t> AllSamples(int64_t n) {
  std::vector<int64_t> all(static_cast<size_t>(n));
  std::iota(all.begin(), all.end(), int64_t{0});
  return all;
}

// The residual of one sample for Ceres: R_n Wᵀf_n − y_n with the Jacobian
// kron(f_n, r_j) written by hand (the parameters enter linearly).
class LinearBlockCost : public ceres::CostFunction {
 public:
  LinearBlockCost(const double* features, int feature_count,
                  const PolicyResiduals& r, int64_t sample)
      : features_(features),
        feature_count_(feature_count),
        dim_(r.dim),
        rows_(r.rows.data() + r.begin[sample] * r.dim),
        targets_(r.targets.data() + r.begin[sample]) {
    set_num_residuals(static_cast<int>(r.RowCount(sample)));
    mutable_parameter_block_sizes()->push_back(feature_count * r.dim);
  }

  bool Evaluate(double const* const* parameters, double* residuals,
                double** jacobians) const override {
    const double* theta = parameters[0];
    double a[64];
    std::vector<double> a_heap;
    double* policy = a;
    if (dim_ > 64) {
      a_heap.assign(dim_, 0.0);
      policy = a_heap.data();
    }
    for (int d = 0; d < dim_; ++d) policy[d] = 0.0;
    for (int k = 0; k < feature_count_; ++k) {
      for (int d = 0; d < dim_; ++d)
        policy[d] += features_[k] * theta[k * dim_ + d];
    }
    const int p = feature_count_ * dim_;
    for (int j = 0; j < num_residuals(); ++j) {
      const double* row = rows_ + j * dim_;
      double value = -targets_[j];
      for (int d = 0; d < dim_; ++d) value += row[d] * policy[d];
      residuals[j] = value;
      if (jacobians != nullptr && jacobians[0] != nullptr) {
        double* jac = jacobians[0] + j * p;
        for (int k = 0; k < feature_count_; ++k) {
          for (int d = 0; d < dim_; ++d)
            jac[k * dim_ + d] = features_[k] * row[d];
        }
      }
    }
    return true;
  }

 private:
  const double* features_;
  int feature_count_;
  int dim_;
  const double* rows_;
  const double* targets_;
};

// √λ θ: the ridge term as residuals.
class RidgeCost : public ceres::CostFunction {
 public:
  RidgeCost(int size, double lambda) : scale_(std::sqrt(lambda)) {
    set_num_residuals(size);
    mutable_parameter_block_sizes()->push_back(size);
  }
  bool Evaluate(double const* const* parameters, double* residuals,
                double** jacobians) const override {
    const int n = num_residuals();
    for (int i = 0; i < n; ++i) residuals[i] = scale_ * parameters[0][i];
    if (jacobians != nullptr && jacobians[0] != nullptr) {
      std::fill(jacobians[0], jacobians[0] + n * n, 0.0);
      for (int i = 0; i < n; ++i) jacobians[0][i * n + i] = scale_;
    }
    return true;
  }

 private:
  double scale_;
};

// Robust refinement of θ (in place) over `samples` with per-sample weights.
bool RobustRefine(const PolicyResiduals& r, const RowMatrix& features,
                  const VectorXd* weights, const std::vector<int64_t>& samples,
                  double lambda, const PolicyFitOptions& options,
                  VectorXd* theta, std::string* summary_line) {
  const std::unique_ptr<ceres::LossFunction> base =
      MakeLoss(options.loss, options.loss_scale);
  ceres::Problem::Options problem_options;
  problem_options.cost_function_ownership = ceres::TAKE_OWNERSHIP;
  problem_options.loss_function_ownership = ceres::TAKE_OWNERSHIP;
  ceres::Problem problem(problem_options);
  const int f_count = static_cast<int>(features.cols());
  for (int64_t n : samples) {
    const double w = weights ? (*weights)(n) : 1.0;
    if (!(w > 0.0)) continue;
    problem.AddResidualBlock(
        new LinearBlockCost(features.row(n).data(), f_count, r, n),
        new ceres::ScaledLoss(base.get(), w, ceres::DO_NOT_TAKE_OWNERSHIP),
        theta->data());
  }
  if (problem.NumResidualBlocks() == 0) return true;
  if (lambda > 0.0) {
    problem.AddResidualBlock(
        new RidgeCost(static_cast<int>(theta->size()), lambda), nullptr,
        theta->data());
  }
  ceres::Solver::Options solver;
  solver.linear_solver_type = ceres::DENSE_NORMAL_CHOLESKY;
  solver.max_num_iterations = options.max_iterations;
  solver.num_threads =
      options.threads > 0
          ? options.threads
          : std::max(1, static_cast<int>(std::thread::hardware_concurrency()));
  solver.logging_type = ceres::SILENT;
  solver.function_tolerance = 1e-10;
  solver.parameter_tolerance = 1e-10;
  ceres::Solver::Summary summary;
  ceres::Solve(solver, &problem, &summary);
  if (summary_line != nullptr) *summary_line = summary.BriefReport();
  return summary.termination_type == ceres::CONVERGENCE;
}

// ----- the two model types -----

// Everything a width candidate needs: features (RBF) or local coordinates
// and receptive-field weights (local linear).
struct Design {
  RowMatrix features;                  // RBF: N×K
  std::vector<RowMatrix> local;        // local linear: K × (N×(D+1))
  std::vector<VectorXd> local_weight;  // local linear: K × N
};

Design MakeDesign(const PolicyResiduals& r, const RowMatrix& centres,
                  double width, const PolicyFitOptions& options) {
  Design design;
  const Eigen::Index n = r.size(), k = centres.rows(), dim = r.dim;
  if (options.type == ModelType::kRbf) {
    const RbfPolicy probe(GaussianRbf(centres, width), RowMatrix::Zero(k, dim),
                          options.normalised);
    design.features.resize(n, k);
    for (Eigen::Index i = 0; i < n; ++i) {
      probe.Features(r.x.row(i).data(), design.features.row(i).data());
    }
    return design;
  }
  const double scale = -0.5 / (width * width);
  for (Eigen::Index c = 0; c < k; ++c) {
    RowMatrix local(n, dim + 1);
    local.leftCols(dim) = r.x.rowwise() - centres.row(c);
    local.col(dim).setOnes();
    VectorXd w =
        (scale * local.leftCols(dim).rowwise().squaredNorm()).array().exp();
    // Ignore samples the field does not see (keeps the sums short).
    for (Eigen::Index i = 0; i < n; ++i) {
      if (w(i) < 1e-12) w(i) = 0.0;
    }
    design.local.push_back(std::move(local));
    design.local_weight.push_back(std::move(w));
  }
  return design;
}

// The normal equations of every system (one for RBF, K for local linear)
// over `samples`.
std::vector<Normal> Normals(const PolicyResiduals& r, const Design& design,
                            const std::vector<int64_t>& samples,
                            ModelType type) {
  std::vector<Normal> out;
  if (type == ModelType::kRbf) {
    out.emplace_back(design.features.cols() * r.dim);
    Accumulate(r, design.features, nullptr, samples, &out.back());
    return out;
  }
  for (size_t c = 0; c < design.local.size(); ++c) {
    out.emplace_back(design.local[c].cols() * r.dim);
    Accumulate(r, design.local[c], &design.local_weight[c], samples,
               &out.back());
  }
  return out;
}

double MeanDiagonal(const std::vector<Normal>& normals) {
  double sum = 0.0;
  for (const Normal& n : normals) sum += n.MeanDiagonal();
  return normals.empty() ? 0.0 : sum / static_cast<double>(normals.size());
}

std::shared_ptr<PolicyModel> BuildModel(const std::vector<VectorXd>& thetas,
                                        const RowMatrix& centres, double width,
                                        int dim,
                                        const PolicyFitOptions& options) {
  const Eigen::Index k = centres.rows();
  if (options.type == ModelType::kRbf) {
    RowMatrix w = Eigen::Map<const RowMatrix>(thetas[0].data(), k, dim);
    return std::make_shared<RbfPolicy>(GaussianRbf(centres, width),
                                       std::move(w), options.normalised);
  }
  RowMatrix w(k * (dim + 1), dim);
  for (Eigen::Index c = 0; c < k; ++c) {
    w.middleRows(c * (dim + 1), dim + 1) =
        Eigen::Map<const RowMatrix>(thetas[c].data(), dim + 1, dim);
  }
  return std::make_shared<LocalLinearPolicy>(centres, width, std::move(w));
}

std::vector<VectorXd> SolveAll(const std::vector<Normal>& normals,
                               double lambda) {
  std::vector<VectorXd> thetas;
  thetas.reserve(normals.size());
  for (const Normal& n : normals) thetas.push_back(SolveRidge(n, lambda));
  return thetas;
}

int AutoCentres(const PolicyResiduals& r, const PolicyFitOptions& options) {
  const int64_t n = r.size();
  int64_t k = options.type == ModelType::kRbf
                  ? n / 5
                  : n / (2 * r.dim * (static_cast<int64_t>(r.dim) + 1));
  const int64_t cap = options.type == ModelType::kRbf
                          ? options.max_centres
                          : std::min(options.max_centres, 100);
  return static_cast<int>(std::clamp<int64_t>(k, 1, cap));
}

}  // namespace

PolicyFitOptions PolicyFitOptionsFromSpec(const ProblemSpec& spec) {
  PolicyFitOptions o;
  o.type = spec.model.type;
  o.centres = spec.model.centres;
  o.width = spec.model.width;
  o.regularization = spec.model.regularization;
  o.loss = spec.solver.loss;
  o.loss_scale = spec.solver.loss_scale;
  o.max_iterations = spec.solver.max_iterations;
  o.threads = spec.solver.threads;
  o.seed = spec.seed;
  return o;
}

nlohmann::json PolicyFit::Hyperparameters() const {
  nlohmann::json h = {
      {"type", ToString(type)},
      {"centres", centres},
      {"width", width},
      {"regularization", regularization},
      {"centres_auto", centres_auto},
      {"width_auto", width_auto},
      {"regularization_auto", regularization_auto},
      {"loss", ToString(loss)},
  };
  if (type == ModelType::kRbf) h["normalised"] = normalised;
  if (validated) h["validation_rms"] = validation_rms;
  return h;
}

double ResidualRms(const PolicyModel& model, const PolicyResiduals& r) {
  const Loss loss = Evaluate(model, r, AllSamples(r.size()), nullptr);
  return loss.rows > 0
             ? std::sqrt(loss.squared / static_cast<double>(loss.rows))
             : 0.0;
}

PolicyFit FitPolicy(const PolicyResiduals& r, const PolicyFitOptions& options) {
  if (r.size() == 0) {
    ThrowInputError(
        r.path, "no samples to fit the policy to" +
                    (r.left_out > 0 ? " (all " + std::to_string(r.left_out) +
                                          " have u = 0 or no information)"
                                    : std::string()));
  }
  CHECK_GE(options.folds, 2);
  PolicyFit fit;
  fit.type = options.type;
  fit.normalised = options.normalised;
  fit.loss = options.loss;
  fit.samples = r.size();
  fit.rows = r.rows.rows();
  fit.left_out = r.left_out;
  const int dim = r.dim;
  const std::unique_ptr<ceres::LossFunction> loss =
      MakeLoss(options.loss, options.loss_scale);

  fit.centres_auto = !options.centres.has_value();
  const int asked =
      options.centres ? *options.centres : AutoCentres(r, options);
  const RowMatrix centres = KMeansCentres(r.x, asked, options.seed);
  fit.centres = static_cast<int>(centres.rows());
  const double spacing = CentreSpacing(centres, r.x);

  std::vector<double> widths;
  fit.width_auto = !options.width.has_value();
  if (options.width) {
    widths.push_back(*options.width);
  } else {
    for (double f : kWidthFactors) widths.push_back(f * spacing);
  }
  fit.regularization_auto = !options.regularization.has_value();
  std::vector<double> ridges;  // relative factors, or the given λ
  if (options.regularization) {
    ridges.push_back(*options.regularization);
  } else {
    ridges.assign(std::begin(kRidgeFactors), std::end(kRidgeFactors));
  }
  const bool search = widths.size() > 1 || ridges.size() > 1;
  const int folds = options.folds;
  const bool can_validate = r.size() >= 2 * folds;

  double best_width = fit.width_auto ? spacing : widths[0];
  double best_ridge = ridges.size() > 1 ? 1e-6 : ridges[0];
  if (search && can_validate) {
    // Folds by a seeded shuffle.
    std::vector<int64_t> order = AllSamples(r.size());
    std::mt19937 rng(options.seed + 7919u);
    std::shuffle(order.begin(), order.end(), rng);
    std::vector<std::vector<int64_t>> fold_samples(folds);
    for (size_t i = 0; i < order.size(); ++i) {
      fold_samples[i % folds].push_back(order[i]);
    }
    for (auto& f : fold_samples) std::sort(f.begin(), f.end());
    double best_score = std::numeric_limits<double>::infinity();
    double best_rms = 0.0;
    for (double width : widths) {
      const Design design = MakeDesign(r, centres, width, options);
      std::vector<std::vector<Normal>> parts;
      for (int f = 0; f < folds; ++f) {
        parts.push_back(Normals(r, design, fold_samples[f], options.type));
      }
      std::vector<Normal> total = parts[0];
      for (int f = 1; f < folds; ++f) {
        for (size_t s = 0; s < total.size(); ++s) total[s] += parts[f][s];
      }
      const double diagonal = MeanDiagonal(total);
      for (double ridge : ridges) {
        const double lambda =
            fit.regularization_auto ? ridge * diagonal : ridge;
        double score = 0.0, squared = 0.0;
        int64_t rows = 0;
        for (int f = 0; f < folds; ++f) {
          std::vector<Normal> train;
          for (size_t s = 0; s < total.size(); ++s) {
            train.push_back(total[s] - parts[f][s]);
          }
          const auto model =
              BuildModel(SolveAll(train, lambda), centres, width, dim, options);
          const Loss l = Evaluate(*model, r, fold_samples[f], loss.get());
          score += l.robust;
          squared += l.squared;
          rows += l.rows;
        }
        if (std::isfinite(score) && score < best_score) {
          best_score = score;
          best_width = width;
          best_ridge = ridge;
          best_rms = std::sqrt(squared / std::max<int64_t>(rows, 1));
        }
      }
    }
    fit.validated = true;
    fit.validation_rms = best_rms;
  }

  // Final fit on all samples.
  const std::vector<int64_t> all = AllSamples(r.size());
  const Design design = MakeDesign(r, centres, best_width, options);
  const std::vector<Normal> normals = Normals(r, design, all, options.type);
  const double lambda =
      fit.regularization_auto ? best_ridge * MeanDiagonal(normals) : best_ridge;
  std::vector<VectorXd> thetas = SolveAll(normals, lambda);
  std::string ceres_line;
  if (options.loss != LossKind::kNone) {
    if (options.type == ModelType::kRbf) {
      fit.converged = RobustRefine(r, design.features, nullptr, all, lambda,
                                   options, &thetas[0], &ceres_line);
    } else {
      for (size_t c = 0; c < thetas.size(); ++c) {
        fit.converged &=
            RobustRefine(r, design.local[c], &design.local_weight[c], all,
                         lambda, options, &thetas[c], &ceres_line);
      }
    }
  }
  fit.width = best_width;
  fit.regularization = lambda;
  fit.model = BuildModel(thetas, centres, best_width, dim, options);
  fit.training_rms = ResidualRms(*fit.model, r);

  std::ostringstream out;
  out << "policy fit: " << fit.model->type() << " (" << r.kind << " residual), "
      << fit.samples << " samples, " << fit.rows << " residual rows";
  if (r.left_out > 0) out << ", " << r.left_out << " left out";
  out << "\n";
  out << "  centres: " << fit.centres
      << (fit.centres_auto ? " (auto, k-means++)" : "");
  if (fit.centres < asked)
    out << " (only " << fit.centres << " distinct states)";
  out << "\n  width: " << Format("%.4g", fit.width)
      << (fit.width_auto
              ? " (auto: " + Format("%.3g", best_width / spacing) +
                    " × centre spacing " + Format("%.3g", spacing) + ")"
              : "")
      << "\n  regularization: " << Format("%.4g", fit.regularization)
      << (fit.regularization_auto
              ? " (auto: " + Format("%.0e", best_ridge) + " × mean diagonal)"
              : "")
      << "\n";
  if (fit.validated) {
    out << "  held-out validation (" << folds << " folds, " << widths.size()
        << " widths × " << ridges.size() << " ridge weights): RMS residual "
        << Format("%.4g", fit.validation_rms) << "\n";
  } else if (search) {
    out << "  too few samples for " << folds
        << "-fold validation: default width and ridge used\n";
  }
  out << "  training RMS residual: " << Format("%.4g", fit.training_rms)
      << "\n";
  if (options.loss != LossKind::kNone) {
    out << "  robust loss " << ToString(options.loss) << " (scale "
        << options.loss_scale << "): " << ceres_line
        << (fit.converged ? "" : " — did not converge") << "\n";
  }
  fit.report = out.str();
  return fit;
}

}  // namespace nullspace
