// nullspace solve PROBLEM.yaml [--output MODEL.json] [--threads N]
#include <gflags/gflags.h>

#include <cstdio>
#include <memory>

#include "app/commands.h"
#include "base/communicator.h"
#include "base/output_set.h"
#include <nullspace/base/error.h>
#include <nullspace/datasets/dataset.h>
#include <nullspace/datasets/io/csv.h>
#include <nullspace/datasets/io/recording.h>
#include <nullspace/models/model_file.h>
#include <nullspace/problems/problem_file.h>
#include <nullspace/solvers/solve.h>

DECLARE_string(output);
DECLARE_int32(threads);

namespace nullspace {

using internal::Communicator;
using internal::OutputSet;
using internal::World;

const char kSolveUsage[] =
    "usage: nullspace solve PROBLEM.yaml [--output MODEL.json] [--threads N]\n"
    "\n"
    "Learns the model a problem file describes (see docs/interface.md) and\n"
    "writes it as a model file. Prints what was learnt: the hyper-parameters\n"
    "chosen for `auto`, the solver's summary and the training fit.\n"
    "\n"
    "  --output FILE   model file (default: the problem's `output`; '-':\n"
    "                  standard output, and the report goes to stderr)\n"
    "  --threads N     solver threads, 0 for all cores, at most 1024\n"
    "                  (default: the problem's solver.threads)\n";

int RunSolve(const std::vector<std::string>& positional) {
  if (positional.size() != 1) {
    throw InputError(
        "solve takes one problem file (see nullspace solve --help)");
  }
  // Under mpirun every process reads the problem and solves; rank 0 alone
  // owns the outputs (base/communicator.h).
  Communicator& world = World();
  const bool writes = world.rank() == 0;
  ProblemSpec spec;
  std::unique_ptr<OutputSet> outputs;
  AtomicFile* model_file = nullptr;
  AtomicFile* reconstruction_file = nullptr;
  world.Agree([&] {
    spec = ReadProblemFile(positional[0]);
    if (!FLAGS_output.empty()) spec.output = FLAGS_output;
    if (!gflags::GetCommandLineFlagInfoOrDie("threads").is_default) {
      spec.solver.threads = FLAGS_threads;  // range checked in main.cc
    }
    if (!writes) return;
    // Every output is checked, and its temporary file made, before the
    // work; the model and the reconstruction are then replaced together.
    std::vector<std::string> inputs = DataFiles(spec);
    inputs.push_back(positional[0]);
    outputs = std::make_unique<OutputSet>(inputs);
    model_file = &outputs->Add(spec.output);
    if (!spec.reconstructed.empty())
      reconstruction_file = &outputs->Add(spec.reconstructed);
  });
  // Large files for method potential without a robust loss are streamed
  // (solvers/streaming_solve.h); everything else is read whole.
  const SolveResult result = Solve(spec);
  world.Agree([&] {
    if (!writes) return;
    // With the model on standard output, the report goes to standard error.
    std::FILE* report = model_file->is_standard_output() ? stderr : stdout;
    const bool reconstructed =
        reconstruction_file != nullptr && result.reconstruction.rows() > 0;
    if (reconstructed) {
      WriteCsv(reconstruction_file, result.reconstruction_columns,
               result.reconstruction);
    } else if (reconstruction_file != nullptr) {
      outputs->Remove(*reconstruction_file);
    }
    WriteModelFile(model_file, result.model);
    outputs->Commit();
    std::fputs(result.summary.FullReport().c_str(), report);
    std::fprintf(report, "model written to %s\n",
                 model_file->is_standard_output() ? "standard output"
                                                  : spec.output.c_str());
    if (reconstructed) {
      std::fprintf(report, "reconstruction written to %s\n",
                   spec.reconstructed.c_str());
    }
  });
  return 0;
}

}  // namespace nullspace
