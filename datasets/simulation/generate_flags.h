// The flags of `nullspace generate PRESET` (docs/datasets.md) as values, and
// the presets they adjust: one place that decides what each flag does and
// which combinations are refused, shared by the command line and the Python
// module (nullspace.generate), so both give the same data and messages.
//
//   GenerateFlags flags;
//   flags.trajectories = 80;
//   flags.seed = 2;
//   std::string summary;
//   Dataset data = GenerateFromPreset("seed", flags, &summary);
#ifndef NULLSPACE_DATASETS_SIMULATION_GENERATE_FLAGS_H_
#define NULLSPACE_DATASETS_SIMULATION_GENERATE_FLAGS_H_

#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include <nullspace/datasets/dataset.h>
#include <nullspace/datasets/simulation/generate_spec.h>

namespace nullspace {

// Every member is a flag of `nullspace generate`; empty: not given.
struct GenerateFlags {
  std::optional<std::string> potential;  // seed: quadratic | sinusoidal
  std::optional<std::string> policy;     // toy, arm, point
  std::optional<uint64_t> seed;
  std::optional<int> trajectories;
  std::optional<int> steps;
  std::optional<int> samples;  // toy
  std::optional<double> noise;
  std::optional<double> dt;
  std::optional<int> links;                // arm
  std::optional<std::string> lengths;      // arm: "L1,L2,…"
  std::optional<int> dim;                  // point
  std::optional<std::string> constraints;  // "A,B,…"
  std::optional<std::string> constraint;   // fixed | switching | continuous
  std::optional<double> switch_rate;
  std::optional<double> rotation_rate;
  std::optional<bool> tracking;
  std::optional<double> target_speed;
  std::optional<std::string> control;    // rmrc | force
  std::optional<std::string> weighting;  // force: rac | osf
  std::optional<double> gravity;         // force
  std::optional<std::string> record;  // raw (datasets/simulation/raw_presets.h)
  std::optional<int> task_row;        // two_link_task: 0 (x) or 1 (y)
  // Not a flag: the command line's run shows a progress line.
  bool show_progress = false;

  // The names of the flags given ("trajectories", …).
  std::vector<std::string> Given() const;
};

// Applies the flags given on top of `spec` (a preset's or a spec file's).
// `seed_preset`: the spec is the seed preset's (which alone takes
// --potential). Throws InputError for values and combinations refused.
void ApplyGenerateFlags(const GenerateFlags& flags, bool seed_preset,
                        GenerateSpec* spec);

// Simulates PRESET (seed, toy, arm, point, revisit, or a raw-command preset
// of datasets/simulation/raw_presets.h) adjusted by `flags`; --record raw
// records the raw commands of the rmrc presets. `summary` (may be null)
// receives what `generate` reports after "wrote N samples ", e.g. "(40
// trajectories x 40 steps, D = 3, rmrc control) of seed (quadratic)". Throws
// InputError.
Dataset GenerateFromPreset(const std::string& preset,
                           const GenerateFlags& flags, std::string* summary);

// The summary above for a data set simulated from `spec`; `what` names the
// preset or spec file.
std::string GenerateSummary(const GenerateSpec& spec, const Dataset& data,
                            const std::string& what);

}  // namespace nullspace

#endif  // NULLSPACE_DATASETS_SIMULATION_GENERATE_FLAGS_H_
