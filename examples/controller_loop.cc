// A learnt null-space policy inside a fixed-rate control loop.
//
//   controller_loop MODEL.json [RATE_HZ [SECONDS [x1,x2,...]]]
//
// Loads a model file written by `nullspace solve`, then runs a loop at
// RATE_HZ (default 1000) for SECONDS (default 1): every tick it evaluates
// the policy a(x) at the current state and integrates x ← x + Δt·a(x), the
// motion of an unconstrained robot following its secondary policy. It prints
// the evaluation time per call (mean, max), the ticks that overran their
// period, and for potential models φ at the start and the end (φ rises: the
// policy climbs its potential).
//
// Everything the loop touches is allocated before it starts:
// PolicyModel::Evaluate takes raw pointers and never allocates
// (tests/simulate/evaluate_allocation_test.cc checks this), so the loop is
// safe for a real-time thread.
#include <algorithm>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <exception>
#include <sstream>
#include <string>
#include <thread>
#include <vector>

#include <nullspace/base/error.h>
#include <nullspace/models/model_file.h>

namespace {

std::vector<double> ParseState(const std::string& text, int dim) {
  std::vector<double> x;
  std::stringstream stream(text);
  std::string field;
  while (std::getline(stream, field, ',')) x.push_back(std::stod(field));
  if (static_cast<int>(x.size()) != dim) {
    throw nullspace::InputError(
        "the start state '" + text + "' has " + std::to_string(x.size()) +
        " entries but the model has dimension " + std::to_string(dim));
  }
  return x;
}

int Run(int argc, char** argv) {
  if (argc < 2 || argc > 5) {
    std::fprintf(stderr,
                 "usage: controller_loop MODEL.json [RATE_HZ [SECONDS "
                 "[x1,x2,...]]]\n");
    return 1;
  }
  const nullspace::ModelFile file = nullspace::ReadModelFile(argv[1]);
  const nullspace::PolicyModel& policy = *file.model;
  const int dim = policy.dim();
  const double rate = argc > 2 ? std::atof(argv[2]) : 1000.0;
  const double seconds = argc > 3 ? std::atof(argv[3]) : 1.0;
  if (!(rate > 0.0 && rate <= 1e6) || !(seconds > 0.0 && seconds <= 3600.0)) {
    throw nullspace::InputError(
        "RATE_HZ must be in (0, 1e6] and SECONDS in "
        "(0, 3600]");
  }
  // All state of the loop, allocated once.
  std::vector<double> x =
      argc > 4 ? ParseState(argv[4], dim) : std::vector<double>(dim, 0.0);
  std::vector<double> a(dim, 0.0);
  const double dt = 1.0 / rate;
  const long ticks = static_cast<long>(seconds * rate + 0.5);
  const double phi_start =
      policy.has_potential() ? policy.Potential(x.data()) : 0.0;

  using Clock = std::chrono::steady_clock;
  const auto period = std::chrono::duration_cast<Clock::duration>(
      std::chrono::duration<double>(dt));
  double total_ns = 0.0, max_ns = 0.0;
  long overruns = 0;
  auto next = Clock::now() + period;
  for (long tick = 0; tick < ticks; ++tick) {
    const auto begin = Clock::now();
    policy.Evaluate(x.data(), a.data());  // no allocation, no locks
    const auto end = Clock::now();
    for (int d = 0; d < dim; ++d) x[d] += dt * a[d];
    const double ns =
        std::chrono::duration<double, std::nano>(end - begin).count();
    total_ns += ns;
    max_ns = std::max(max_ns, ns);
    if (Clock::now() > next) ++overruns;
    std::this_thread::sleep_until(next);
    next += period;
  }

  std::printf("model %s: %s, D = %d\n", argv[1], policy.type().c_str(), dim);
  std::printf(
      "ticks %ld at %.0f Hz, evaluation mean %.0f ns, max %.0f ns, "
      "overruns %ld\n",
      ticks, rate, total_ns / static_cast<double>(ticks), max_ns, overruns);
  std::printf("final x =");
  for (int d = 0; d < dim; ++d) std::printf(" %.6f", x[d]);
  std::printf("\n");
  if (policy.has_potential()) {
    std::printf("phi start %.6f, end %.6f\n", phi_start,
                policy.Potential(x.data()));
  }
  return 0;
}

}  // namespace

int main(int argc, char** argv) {
  try {
    return Run(argc, argv);
  } catch (const std::exception& e) {
    std::fprintf(stderr, "error: %s\n", e.what());
    return 1;
  }
}
