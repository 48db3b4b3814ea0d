#include "datasets/simulation/generate_flags.h"

#include <sstream>

#include <nullspace/base/error.h>
#include <nullspace/datasets/simulation/constraint_schedule.h>
#include <nullspace/datasets/simulation/force_control.h>
#include <nullspace/datasets/simulation/policy.h>
#include <nullspace/datasets/simulation/presets.h>
#include <nullspace/datasets/simulation/raw_presets.h>

namespace nullspace {
namespace {

std::vector<std::string> SplitList(const std::string& text) {
  std::vector<std::string> items;
  std::stringstream stream(text);
  std::string item;
  while (std::getline(stream, item, ',')) {
    const size_t begin = item.find_first_not_of(' ');
    const size_t end = item.find_last_not_of(' ');
    if (begin == std::string::npos) {
      throw InputError("empty entry in the list '" + text + "'");
    }
    items.push_back(item.substr(begin, end - begin + 1));
  }
  return items;
}

double ParseNumber(const std::string& text, const char* flag) {
  try {
    size_t used = 0;
    const double value = std::stod(text, &used);
    if (used == text.size()) return value;
  } catch (const std::exception&) {
  }
  throw InputError(std::string("--") + flag + ": '" + text +
                   "' is not a number");
}

Dataset GenerateToyFromFlags(const GenerateFlags& flags, std::string* summary) {
  for (const std::string& flag : flags.Given()) {
    if (flag != "policy" && flag != "samples" && flag != "noise" &&
        flag != "seed") {
      throw InputError("--" + flag +
                       " does not apply to the toy preset (its flags are "
                       "--policy, --samples, --noise, --seed)");
    }
  }
  ToyOptions options;
  if (flags.policy) options.policy = ParseToyPolicy(*flags.policy);
  if (flags.samples) options.samples = *flags.samples;
  if (flags.noise) options.noise = *flags.noise;
  options.seed = flags.seed.value_or(1);
  Dataset data = GenerateToy(options);
  if (summary != nullptr) {
    *summary =
        std::string("of the ") + ToyPolicyName(options.policy) + " toy (D = 2)";
  }
  return data;
}

Dataset GenerateRevisitsFromFlags(const GenerateFlags& flags,
                                  std::string* summary) {
  for (const std::string& flag : flags.Given()) {
    if (flag != "policy" && flag != "dim" && flag != "trajectories" &&
        flag != "steps" && flag != "noise" && flag != "seed") {
      throw InputError("--" + flag +
                       " does not apply to the revisit preset (its flags "
                       "are --dim, --policy, --trajectories, --steps, "
                       "--noise, --seed)");
    }
  }
  RevisitOptions options;
  if (flags.dim) options.dim = *flags.dim;
  if (flags.policy) options.policy.kind = ParsePolicyKind(*flags.policy);
  if (flags.trajectories) options.points = *flags.trajectories;
  if (flags.steps) options.visits = *flags.steps;
  if (flags.noise) options.noise = *flags.noise;
  options.seed = flags.seed.value_or(1);
  Dataset data = GenerateRevisits(options);
  if (summary != nullptr) {
    *summary = "(" + std::to_string(options.points) +
               " points revisited, D = " + std::to_string(data.dim) + ")";
  }
  return data;
}

}  // namespace

std::vector<std::string> GenerateFlags::Given() const {
  std::vector<std::string> given;
  auto add = [&given](const auto& flag, const char* name) {
    if (flag) given.push_back(name);
  };
  add(potential, "potential");
  add(policy, "policy");
  add(seed, "seed");
  add(trajectories, "trajectories");
  add(steps, "steps");
  add(samples, "samples");
  add(noise, "noise");
  add(dt, "dt");
  add(links, "links");
  add(lengths, "lengths");
  add(dim, "dim");
  add(constraints, "constraints");
  add(constraint, "constraint");
  add(switch_rate, "switch_rate");
  add(rotation_rate, "rotation_rate");
  add(tracking, "tracking");
  add(target_speed, "target_speed");
  add(control, "control");
  add(weighting, "weighting");
  add(gravity, "gravity");
  add(record, "record");
  add(task_row, "task_row");
  return given;
}

void ApplyGenerateFlags(const GenerateFlags& flags, bool seed_preset,
                        GenerateSpec* spec) {
  if (flags.potential && !seed_preset) {
    throw InputError("--potential belongs to the seed preset; use --policy");
  }
  if (flags.samples) {
    throw InputError(
        "--samples belongs to the toy preset; use "
        "--trajectories and --steps");
  }
  if (flags.lengths) {
    spec->link_lengths.clear();
    for (const std::string& item : SplitList(*flags.lengths)) {
      spec->link_lengths.push_back(ParseNumber(item, "lengths"));
    }
  }
  if (flags.links) {
    if (*flags.links < 1 || *flags.links > 1000) {
      throw InputError("--links must be between 1 and 1000");
    }
    if (flags.lengths &&
        static_cast<int>(spec->link_lengths.size()) != *flags.links) {
      throw InputError("--links and --lengths disagree");
    }
    if (!flags.lengths) spec->link_lengths.assign(*flags.links, 1.0);
  }
  if (flags.dim) {
    if (!spec->link_lengths.empty()) {
      throw InputError(
          "--dim is for a free point; an arm's dimension is its "
          "number of links");
    }
    spec->dim = *flags.dim;
  }
  const int dim = SpecDimension(*spec);
  auto resize_policy = [&](Eigen::VectorXd* v) {
    if (v->size() != 0 && v->size() != dim) v->resize(0);
  };
  resize_policy(&spec->policy.centre);
  resize_policy(&spec->policy.weights);
  resize_policy(&spec->policy.offset);
  if (spec->policy.matrix.rows() != dim) spec->policy.matrix.resize(0, 0);
  if (spec->rmrc.start_low.size() != dim) {
    spec->rmrc.start_low.resize(0);
    spec->rmrc.start_high.resize(0);
  }
  if (flags.policy) spec->policy.kind = ParsePolicyKind(*flags.policy);
  RmrcOptions& rmrc = spec->rmrc;
  if (flags.show_progress) rmrc.progress_label = "generate: simulating";
  if (flags.seed) rmrc.seed = *flags.seed;
  if (flags.trajectories) rmrc.trajectories = *flags.trajectories;
  if (flags.steps) rmrc.steps = *flags.steps;
  if (flags.noise) rmrc.noise = *flags.noise;
  if (flags.dt) rmrc.dt = *flags.dt;
  if (flags.constraints) {
    rmrc.schedule.constraints = SplitList(*flags.constraints);
  }
  if (flags.constraint) {
    rmrc.schedule.kind = ParseScheduleKind(*flags.constraint);
  }
  if (flags.switch_rate) rmrc.schedule.switch_rate = *flags.switch_rate;
  if (flags.rotation_rate) rmrc.schedule.rotation_rate = *flags.rotation_rate;
  if (flags.tracking) rmrc.tracking = *flags.tracking;
  if (flags.target_speed) rmrc.target_speed = *flags.target_speed;
  if (flags.control) spec->control = ParseControlKind(*flags.control);
  if (flags.weighting) {
    spec->force.weighting = ParseForceWeighting(*flags.weighting);
  }
  if (flags.gravity) spec->force.mass_model.gravity = *flags.gravity;
  if ((flags.weighting || flags.gravity) &&
      spec->control != ControlKind::kForce) {
    throw InputError("--weighting and --gravity need --control force");
  }
}

std::string GenerateSummary(const GenerateSpec& spec, const Dataset& data,
                            const std::string& what) {
  return "(" + std::to_string(spec.rmrc.trajectories) + " trajectories x " +
         std::to_string(spec.rmrc.steps) +
         " steps, D = " + std::to_string(data.dim) + ", " +
         ControlKindName(spec.control) + " control) of " + what;
}

Dataset GenerateFromPreset(const std::string& preset,
                           const GenerateFlags& flags, std::string* summary) {
  if (preset == "toy") return GenerateToyFromFlags(flags, summary);
  if (preset == "revisit") return GenerateRevisitsFromFlags(flags, summary);
  if (IsRawPreset(preset)) return GenerateRawPreset(preset, flags, summary);
  if (flags.task_row) {
    throw InputError("--task_row belongs to the two_link_task preset");
  }
  GenerateSpec spec;
  std::string what = preset;
  if (preset == "seed") {
    SeedExperimentOptions options;
    options.potential =
        ParseSeedPotential(flags.potential.value_or("quadratic"));
    spec = SeedExperimentSpec(options);
    if (flags.policy || flags.links || flags.lengths || flags.dim) {
      throw InputError(
          "the seed preset fixes the arm and the policy "
          "(--potential quadratic|sinusoidal); use the arm "
          "preset for others");
    }
    what = std::string("seed (") + SeedPotentialName(options.potential) + ")";
  } else if (preset == "arm") {
    // GenerateSpec's defaults: three unit links, quadratic centred at 0.
  } else if (preset == "point") {
    spec.link_lengths.clear();
    spec.dim = 2;
    spec.rmrc.schedule.constraints = {"random"};
  } else {
    throw InputError("unknown preset '" + preset +
                     "' (expected seed, toy, arm, point, revisit, "
                     "component_toy, parabola or two_link_task)");
  }
  ApplyGenerateFlags(flags, preset == "seed", &spec);
  Dataset data = GenerateRecording(spec, flags.record);
  if (summary != nullptr) *summary = GenerateSummary(spec, data, what);
  return data;
}

}  // namespace nullspace
