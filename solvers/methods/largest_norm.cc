#include "solvers/methods/largest_norm.h"

#include <glog/logging.h>

#include <sstream>

#include "solvers/methods/policy_residuals.h"
#include "solvers/methods/state_index.h"
#include <nullspace/base/error.h>

namespace nullspace::internal {

std::vector<int64_t> SelectLargestNorm(const RowMatrix& x, const RowMatrix& u,
                                       double radius) {
  CHECK_EQ(x.rows(), u.rows());
  CHECK(radius >= 0.0);
  const VectorXd norms = u.rowwise().stableNorm();
  const StateIndex index(x);
  std::vector<int64_t> kept;
  for (int64_t n = 0; n < x.rows(); ++n) {
    bool largest = true;
    for (int64_t m : index.Within(x.row(n).data(), radius)) {
      if (norms(m) > norms(n) || (norms(m) == norms(n) && m < n)) {
        largest = false;
        break;
      }
    }
    if (largest) kept.push_back(n);
  }
  return kept;
}

namespace {

PolicyFit FitRows(const RowMatrix& x, const RowMatrix& u,
                  const std::vector<int64_t>& rows, const PolicyFitOptions& o,
                  const std::string& path) {
  RowMatrix xs(static_cast<Eigen::Index>(rows.size()), x.cols());
  RowMatrix us(static_cast<Eigen::Index>(rows.size()), u.cols());
  for (size_t i = 0; i < rows.size(); ++i) {
    xs.row(static_cast<Eigen::Index>(i)) = x.row(rows[i]);
    us.row(static_cast<Eigen::Index>(i)) = u.row(rows[i]);
  }
  return FitPolicy(DirectResiduals(xs, us, path), o);
}

}  // namespace

LargestNormTraining TrainWithLargestNorm(const RowMatrix& x, const RowMatrix& u,
                                         const LargestNormOptions& options,
                                         const std::string& path) {
  CHECK_EQ(x.rows(), u.rows());
  CHECK_GE(x.rows(), 1);
  const VectorXd norms = u.rowwise().stableNorm();
  std::vector<int64_t> kept;
  for (int64_t n = 0; n < x.rows(); ++n) {
    if (norms(n) > 0.0) kept.push_back(n);
  }
  if (kept.empty()) {
    ThrowInputError(path, "every observation u is zero: nothing to learn");
  }
  LargestNormTraining out;
  PolicyFitOptions fit_options = options.fit;
  PolicyFit fit = FitRows(x, u, kept, fit_options, path);
  // Keep the first fit's choices so that later fits differ only in data.
  fit_options.centres = fit.centres;
  fit_options.width = fit.width;
  fit_options.regularization = fit.regularization;
  out.models.push_back(fit.model);
  out.history.push_back({static_cast<int64_t>(kept.size()), fit.training_rms});

  VectorXd prediction(x.cols());
  for (int iteration = 0; iteration < options.max_iterations; ++iteration) {
    std::vector<int64_t> next;
    for (int64_t n = 0; n < x.rows(); ++n) {
      if (!(norms(n) > 0.0)) continue;
      fit.model->Evaluate(x.row(n).data(), prediction.data());
      if (norms(n) >= (1.0 - options.slack) * prediction.norm()) {
        next.push_back(n);
      }
    }
    if (next == kept) {
      out.converged = true;
      break;
    }
    if (static_cast<int>(next.size()) < options.min_samples) break;
    kept = std::move(next);
    fit = FitRows(x, u, kept, fit_options, path);
    out.models.push_back(fit.model);
    out.history.push_back(
        {static_cast<int64_t>(kept.size()), fit.training_rms});
  }
  out.model = fit.model;
  out.kept = kept;

  std::ostringstream report;
  report << "largest-norm training (Lemma 3.1): " << out.history.size()
         << " fits, kept samples";
  for (const LargestNormIteration& h : out.history) report << " " << h.kept;
  report << (out.converged ? " (converged)" : " (stopped)") << "\n";
  out.report = report.str();
  return out;
}

}  // namespace nullspace::internal
