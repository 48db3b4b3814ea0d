// libFuzzer target: the problem-file reader (problems/problem_file.h).
//
// Any text must give a ProblemSpec or an InputError; anything else is a bug.
// A returned spec must satisfy what the reader promises (data and output
// named, numbers finite and in range).
#include <cmath>
#include <cstdint>
#include <cstdlib>
#include <string>

#include <nullspace/base/error.h>
#include <nullspace/problems/problem_file.h>

namespace {

void Check(bool ok) {
  if (!ok) std::abort();
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  const std::string text(reinterpret_cast<const char*>(data), size);
  try {
    const nullspace::ProblemSpec spec =
        nullspace::ParseProblem(text, "fuzz/problem.yaml");
    Check(!spec.data.empty());
    Check(!spec.output.empty());
    Check(std::isfinite(spec.tolerance) && spec.tolerance >= 0.0);
    Check(!spec.model.centres || *spec.model.centres >= 1);
    Check(!spec.model.width ||
          (std::isfinite(*spec.model.width) && *spec.model.width > 0.0));
    Check(!spec.model.regularization ||
          (std::isfinite(*spec.model.regularization) &&
           *spec.model.regularization >= 0.0));
    Check(std::isfinite(spec.solver.loss_scale) &&
          spec.solver.loss_scale > 0.0);
    Check(spec.solver.max_iterations >= 1);
    Check(spec.solver.threads >= 0);
  } catch (const nullspace::InputError&) {
  }
  return 0;
}
