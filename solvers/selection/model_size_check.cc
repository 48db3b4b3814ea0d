#include "solvers/selection/model_size_check.h"

#include <unistd.h>
#include <yaml-cpp/yaml.h>

#include <algorithm>
#include <cstdio>
#include <fstream>
#include <sstream>

#include "base/parallel_for.h"
#include "base/yaml_reader.h"
#include "solvers/linalg/linear_least_squares.h"
#include <nullspace/base/error.h>

namespace nullspace {

using internal::LoadYamlDocument;
using internal::ResolveThreads;

double NormalEquationsBytes(int64_t weights, int threads) {
  const double p = static_cast<double>(weights);
  return (ResolveThreads(threads) + 2) * p * p * sizeof(double);
}

double PhysicalMemoryBytes() {
  const long pages = sysconf(_SC_PHYS_PAGES);
  const long page = sysconf(_SC_PAGESIZE);
  if (pages <= 0 || page <= 0) return 0.0;
  return static_cast<double>(pages) * static_cast<double>(page);
}

int64_t ProblemKeyLine(const std::string& path, const std::string& key) {
  try {
    std::ifstream in(path);
    if (!in) return 0;
    std::stringstream text;
    text << in.rdbuf();
    // The project's loader (base/yaml_reader.h): yaml-cpp's own can loop on
    // some malformed files.
    YAML::Node node = LoadYamlDocument(text.str(), path);
    std::istringstream parts(key);
    std::string part;
    while (std::getline(parts, part, '.')) {
      if (!node.IsMap()) return 0;
      node = node[part];
      if (!node.IsDefined()) return 0;
    }
    return node.Mark().line + 1;
  } catch (const std::exception&) {
    return 0;
  }
}

void CheckNormalEquationsFit(const ProblemSpec& spec, int64_t centres,
                             int64_t samples, int weights_per_centre) {
  const int64_t placed = std::max<int64_t>(1, std::min(centres, samples));
  const int64_t weights = placed * weights_per_centre;
  const double need = NormalEquationsBytes(weights, spec.solver.threads);
  const double have = PhysicalMemoryBytes();
  if (have <= 0.0 || need <= have) return;
  constexpr double kGiB = 1024.0 * 1024.0 * 1024.0;
  char message[512];
  std::snprintf(
      message, sizeof(message),
      "model.centres: %lld centres%s give %lld weights, whose normal "
      "equations need %.0f GiB (%d copies of %lld² doubles); this machine "
      "has %.0f GiB: ask for fewer centres (or centres: auto)",
      static_cast<long long>(centres),
      placed < centres
          ? (" (" + std::to_string(samples) + " states at most)").c_str()
          : "",
      static_cast<long long>(weights), need / kGiB,
      ResolveThreads(spec.solver.threads) + 2, static_cast<long long>(weights),
      have / kGiB);
  ThrowInputError(spec.path, ProblemKeyLine(spec.path, "model.centres"), 0,
                  message);
}

}  // namespace nullspace
