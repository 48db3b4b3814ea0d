// nullspace evaluate --model MODEL.json --data TEST.csv
#include <gflags/gflags.h>

#include <cstdio>

#include "app/commands.h"
#include "problems/column_mapping_file.h"
#include "solvers/methods/method_solvers.h"
#include <nullspace/base/error.h>
#include <nullspace/datasets/dataset.h>
#include <nullspace/datasets/io/recording.h>
#include <nullspace/datasets/metrics.h>
#include <nullspace/models/model_file.h>

DECLARE_string(model);
DECLARE_string(data);
DECLARE_string(columns);

namespace nullspace {

using internal::ParseColumnMappingText;
using internal::PredictProjections;

const char kEvaluateUsage[] =
    "usage: nullspace evaluate --model MODEL.json --data TEST.csv "
    "[--columns MAPPING]\n"
    "\n"
    "Prints, one per line as `name value`, the metrics that TEST.csv's\n"
    "columns allow (docs/metrics.md):\n"
    "  nUPE             needs a1…aD\n"
    "  nCPE             needs a1…aD and N1_1…ND_D\n"
    "  nOCE             needs u1…uD and N1_1…ND_D (no ground truth)\n"
    "  potential_error  needs phi and a potential model\n"
    "For a component model (v̂ of raw commands):\n"
    "  nNPE             needs u1…uD (the raw commands)\n"
    "  nUPE_v           needs v1…vD\n"
    "For a constraint model (N̂ = I − AᵀA):\n"
    "  nPOE             needs u1…uD (null-space motions)\n"
    "  nPPE             needs a1…aD and N1_1…ND_D\n"
    "\n"
    "  --columns MAPPING  which columns (or HDF5 datasets) hold x, u, N, …,\n"
    "                     as a problem file's columns: key, e.g.\n"
    "                     '{x: q, u: derivative, t: time}' "
    "(docs/recordings.md)\n";

namespace {

// The metrics of component and constraint models (docs/metrics.md).
template <typename Metric>
int EvaluateRawModels(const ModelFile& model, const Dataset& data,
                      const Metric& metric) {
  if (model.constraint) {
    const bool can = data.has_u() || (data.has_a() && data.has_projection());
    if (!can) {
      ThrowInputError(FLAGS_data,
                      "has nothing to evaluate a constraint model against "
                      "(needs u1…uD, or a1…aD and N1_1…ND_D)");
    }
    const RowMatrix projections = PredictProjections(*model.constraint, data);
    std::printf("samples %lld\n", static_cast<long long>(data.size()));
    if (data.has_u()) metric("nPOE", [&] { return Npoe(data.u, projections); });
    if (data.has_a() && data.has_projection()) {
      metric("nPPE",
             [&] { return Nppe(data.a, data.projection, projections); });
    }
    return 0;
  }
  if (!data.has_u() && !data.has_v()) {
    ThrowInputError(FLAGS_data,
                    "has nothing to evaluate a component model against "
                    "(needs u1…uD or v1…vD)");
  }
  const RowMatrix v = model.model->EvaluateRows(data.x);
  if (!v.allFinite()) {
    ThrowInputError(FLAGS_model, "the model's predictions are not finite");
  }
  std::printf("samples %lld\n", static_cast<long long>(data.size()));
  if (data.has_u()) metric("nNPE", [&] { return Nnpe(data.u, v); });
  if (data.has_v()) metric("nUPE_v", [&] { return Nupe(data.v, v); });
  return 0;
}

}  // namespace

int RunEvaluate(const std::vector<std::string>& positional) {
  if (!positional.empty()) {
    throw InputError("evaluate takes no positional arguments, got '" +
                     positional[0] + "'");
  }
  if (FLAGS_model.empty() || FLAGS_data.empty()) {
    throw InputError("evaluate needs --model and --data");
  }
  const ModelFile model = ReadModelFile(FLAGS_model);
  const Dataset data =
      ReadRecording(FLAGS_data, {},
                    FLAGS_columns.empty()
                        ? ColumnMapping()
                        : ParseColumnMappingText(FLAGS_columns, "--columns"));
  if (data.dim != model.dim()) {
    ThrowInputError(FLAGS_data,
                    "has states of dimension " + std::to_string(data.dim) +
                        " but the model " + FLAGS_model + " has dimension " +
                        std::to_string(model.dim()));
  }
  auto metric = [&](const char* name, auto compute) {
    try {
      std::printf("%s %.6e\n", name, compute());
    } catch (const InputError& e) {
      ThrowInputError(FLAGS_data, e.what());
    }
  };
  if (model.method == Method::kComponent || model.constraint) {
    return EvaluateRawModels(model, data, metric);
  }
  const bool potential = model.model->has_potential();
  const bool observed = data.has_u() && data.has_projection();
  if (!data.has_a() && !(data.has_phi() && potential) && !observed) {
    ThrowInputError(FLAGS_data,
                    "has no ground truth to evaluate against "
                    "(needs a1…aD, phi for a potential model, or "
                    "u1…uD with N1_1…ND_D for nOCE)");
  }
  const RowMatrix predicted = model.model->EvaluateRows(data.x);
  VectorXd phi(data.size());
  for (int64_t n = 0; n < data.size() && potential; ++n) {
    phi(n) = model.model->Potential(data.x.row(n).data());
  }
  if (!predicted.allFinite() || !phi.allFinite()) {
    ThrowInputError(FLAGS_model, "the model's predictions are not finite");
  }
  std::printf("samples %lld\n", static_cast<long long>(data.size()));
  if (data.has_a()) {
    metric("nUPE", [&] { return Nupe(data.a, predicted); });
    if (data.has_projection()) {
      metric("nCPE", [&] { return Ncpe(data.a, predicted, data.projection); });
    }
  }
  if (observed) {
    metric("nOCE", [&] { return Noce(data.u, predicted, data.projection); });
  }
  if (data.has_phi() && potential) {
    metric("potential_error", [&] { return PotentialError(data.phi, phi); });
  }
  return 0;
}

}  // namespace nullspace
