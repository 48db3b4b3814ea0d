// nullspace solve PROBLEM.yaml [--output MODEL.json] [--threads N]
#include <gflags/gflags.h>

#include <chrono>
#include <cstdio>

#include "app/commands.h"
#include "base/error.h"
#include "datasets/csv.h"
#include "datasets/dataset.h"
#include "models/model_file.h"
#include "problems/problem_file.h"
#include "solvers/solve.h"
#include "solvers/streaming_solve.h"

DECLARE_string(output);
DECLARE_int32(threads);

namespace nullspace {

const char kSolveUsage[] =
    "usage: nullspace solve PROBLEM.yaml [--output MODEL.json] [--threads N]\n"
    "\n"
    "Learns the model a problem file describes (see docs/interface.md) and\n"
    "writes it as a model file. Prints what was learnt: the hyper-parameters\n"
    "chosen for `auto`, the solver's summary and the training fit.\n"
    "\n"
    "  --output FILE   model file (default: the problem's `output`)\n"
    "  --threads N     solver threads, 0 for all cores (default: the\n"
    "                  problem's solver.threads)\n";

int RunSolve(const std::vector<std::string>& positional) {
  if (positional.size() != 1) {
    throw InputError(
        "solve takes one problem file (see nullspace solve --help)");
  }
  ProblemSpec spec = ReadProblemFile(positional[0]);
  if (!FLAGS_output.empty()) spec.output = FLAGS_output;
  if (FLAGS_threads >= 0) spec.solver.threads = FLAGS_threads;
  // Large files for method potential without a robust loss are streamed
  // (solvers/streaming_solve.h); everything else is read whole.
  SolveResult result;
  double read_seconds = -1.0;  // not measured when streamed
  if (ShouldStream(spec)) {
    result = SolvePotentialStreaming(spec);
  } else {
    const auto start = std::chrono::steady_clock::now();
    const Dataset data = ReadDataset(spec.data, RequirementsFor(spec));
    read_seconds =
        std::chrono::duration<double>(std::chrono::steady_clock::now() - start)
            .count();
    result = Solve(spec, data);
  }
  if (!spec.reconstructed.empty() && result.reconstruction.rows() > 0) {
    WriteCsv(spec.reconstructed, result.reconstruction_columns,
             result.reconstruction);
  }
  WriteModelFile(spec.output, result.model);
  if (read_seconds >= 0.0) {
    std::printf("data: %s read in %.3f s\n", spec.data.c_str(), read_seconds);
  }
  std::fputs(result.report.c_str(), stdout);
  std::printf("model written to %s\n", spec.output.c_str());
  if (!spec.reconstructed.empty() && result.reconstruction.rows() > 0) {
    std::printf("reconstruction written to %s\n", spec.reconstructed.c_str());
  }
  return 0;
}

}  // namespace nullspace
