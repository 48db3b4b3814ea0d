// nullspace predict --model MODEL.json --input POINTS.csv --output OUT.csv
#include <cmath>
#include <cstdio>

#include <gflags/gflags.h>

#include "app/commands.h"
#include "base/error.h"
#include "datasets/csv.h"
#include "datasets/dataset.h"
#include "models/model_file.h"

DECLARE_string(model);
DECLARE_string(input);
DECLARE_string(output);

namespace nullspace {

const char kPredictUsage[] =
    "usage: nullspace predict --model MODEL.json --input POINTS.csv "
    "--output OUT.csv\n"
    "\n"
    "Evaluates a model at the x columns of POINTS.csv and writes OUT.csv with\n"
    "columns x1…xD, a1…aD and, for potential models, phi.\n";

int RunPredict(const std::vector<std::string>& positional) {
  if (!positional.empty()) {
    throw InputError("predict takes no positional arguments, got '" +
                     positional[0] + "'");
  }
  if (FLAGS_model.empty() || FLAGS_input.empty() || FLAGS_output.empty()) {
    throw InputError("predict needs --model, --input and --output");
  }
  const ModelFile model = ReadModelFile(FLAGS_model);
  const Dataset points = ReadDataset(FLAGS_input);
  const int dim = model.dim();
  if (points.dim != dim) {
    ThrowInputError(FLAGS_input, "has states of dimension " +
                                     std::to_string(points.dim) +
                                     " but the model " + FLAGS_model +
                                     " has dimension " + std::to_string(dim));
  }
  const bool potential = model.model->has_potential();
  std::vector<std::string> columns;
  for (const char* prefix : {"x", "a"}) {
    for (int d = 1; d <= dim; ++d) columns.push_back(prefix + std::to_string(d));
  }
  if (potential) columns.push_back("phi");
  RowMatrix out(points.size(), static_cast<int64_t>(columns.size()));
  for (int64_t n = 0; n < points.size(); ++n) {
    out.row(n).head(dim) = points.x.row(n);
    model.model->Evaluate(points.x.row(n).data(), out.row(n).data() + dim);
    if (potential) out(n, 2 * dim) = model.model->Potential(points.x.row(n).data());
    if (!out.row(n).allFinite()) {
      ThrowInputError(FLAGS_input, points.LineOf(n), 0,
                      "the model's prediction is not finite here");
    }
  }
  WriteCsv(FLAGS_output, columns, out);
  return 0;
}

}  // namespace nullspace
