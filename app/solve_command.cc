// nullspace solve PROBLEM.yaml [--output MODEL.json] [--threads N]
#include <gflags/gflags.h>

#include <cstdio>

#include "app/commands.h"
#include "base/error.h"
#include "datasets/csv.h"
#include "datasets/dataset.h"
#include "models/model_file.h"
#include "problems/problem_file.h"
#include "solvers/solve.h"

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
  const SolveResult result = Solve(spec);
  if (!spec.reconstructed.empty() && result.reconstruction.rows() > 0) {
    WriteCsv(spec.reconstructed, result.reconstruction_columns,
             result.reconstruction);
  }
  WriteModelFile(spec.output, result.model);
  std::fputs(result.summary.FullReport().c_str(), stdout);
  std::printf("model written to %s\n", spec.output.c_str());
  if (!spec.reconstructed.empty() && result.reconstruction.rows() > 0) {
    std::printf("reconstruction written to %s\n", spec.reconstructed.c_str());
  }
  return 0;
}

}  // namespace nullspace
