#include "solvers/solve_summary.h"

#include <cmath>
#include <cstdio>

#include <nullspace/models/model_file.h>

namespace nullspace {
namespace {

std::string StringField(const nlohmann::json& json, const char* key) {
  const auto it = json.find(key);
  return it != json.end() && it->is_string() ? it->get<std::string>() : "";
}

double NumberField(const nlohmann::json& json, const char* key) {
  const auto it = json.find(key);
  return it != json.end() && it->is_number() ? it->get<double>() : std::nan("");
}

}  // namespace

std::string SolveSummary::BriefReport() const {
  std::string line =
      std::string(ToString(method)) + ", projection " + ToString(projection);
  if (samples >= 0) line += ", " + std::to_string(samples) + " samples";
  if (!solver_path.empty()) line += ", " + solver_path;
  line += converged ? ", converged" : ", NOT converged";
  if (std::isfinite(relative_residual)) {
    char buffer[64];
    std::snprintf(buffer, sizeof(buffer), ", relative residual %.3e",
                  relative_residual);
    line += buffer;
  }
  char buffer[64];
  std::snprintf(buffer, sizeof(buffer), ", %.3f s", solve_seconds);
  return line + buffer + (streamed ? " (streamed)\n" : "\n");
}

std::string SolveSummary::FullReport() const {
  std::string out;
  if (read_seconds >= 0.0) {
    char buffer[64];
    std::snprintf(buffer, sizeof(buffer), " read in %.3f s\n", read_seconds);
    out = "data: " + data_path + buffer;
  }
  return out + solver_report;
}

SolveSummary SummariseSolve(const ProblemSpec& spec, ProjectionMode projection,
                            const ModelFile& model, const std::string& report,
                            bool converged) {
  SolveSummary summary;
  summary.method = spec.method;
  summary.projection = projection;
  summary.data_path = spec.data;
  summary.dim = model.dim();
  summary.converged = converged;
  summary.solver_report = report;
  const nlohmann::json& training = model.training;
  if (training.is_object()) {
    summary.solver_path = StringField(training, "path");
    if (summary.solver_path.empty()) {
      summary.solver_path = StringField(training, "solver");
    }
    summary.solver_path_reason = StringField(training, "path_reason");
    summary.rms_residual = NumberField(training, "rms_residual");
    summary.relative_residual = NumberField(training, "relative_residual");
    const double samples = NumberField(training, "samples");
    if (std::isfinite(samples)) summary.samples = static_cast<int64_t>(samples);
  }
  return summary;
}

}  // namespace nullspace
