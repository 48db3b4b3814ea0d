// nullspace generate PRESET|--spec FILE.yaml --output DATA.csv [flags]
//
// Thin wiring: presets and flags fill a GenerateSpec (datasets/), which the
// simulators run; the data set is written with WriteDataset.
#include <gflags/gflags.h>

#include <cstdio>
#include <sstream>
#include <string>
#include <vector>

#include "app/commands.h"
#include "base/error.h"
#include "datasets/dataset.h"
#include "datasets/generate_spec.h"
#include "datasets/generate_spec_file.h"
#include "datasets/presets.h"

DECLARE_string(output);

DEFINE_string(spec, "", "generate: YAML file describing the data set.");
DEFINE_string(potential, "quadratic",
              "generate seed: quadratic or sinusoidal.");
DEFINE_string(policy, "",
              "generate toy: linear, limit_cycle or sinusoid; arm/point: "
              "quadratic, sinusoidal, linear, limit_cycle or rotational.");
DEFINE_uint64(seed, 1, "generate: seed of the random numbers.");
DEFINE_int32(trajectories, 0, "generate: number of trajectories.");
DEFINE_int32(steps, 0, "generate: samples per trajectory.");
DEFINE_int32(samples, 0, "generate toy: number of points (default 500).");
DEFINE_double(noise, -1, "generate: std of Gaussian noise on u.");
DEFINE_double(dt, 0, "generate: time step.");
DEFINE_int32(links, 0, "generate arm: number of unit-length links.");
DEFINE_string(lengths, "", "generate arm: comma-separated link lengths.");
DEFINE_int32(dim, 0, "generate point: dimension of the free point.");
DEFINE_string(constraints, "",
              "generate: comma-separated pool of constraints.");
DEFINE_string(constraint, "",
              "generate: constraint schedule fixed, switching or continuous.");
DEFINE_double(switch_rate, -1, "generate: switches per unit time.");
DEFINE_double(rotation_rate, 0,
              "generate: turning rate of continuous constraints (rad/time).");
DEFINE_bool(tracking, false, "generate: track a moving task-space target.");
DEFINE_double(target_speed, -1, "generate: speed of the task target.");
DEFINE_string(control, "", "generate: rmrc or force.");
DEFINE_string(weighting, "", "generate force: rac or osf.");
DEFINE_double(gravity, 0, "generate force: gravity along -y.");

namespace nullspace {

const char kGenerateUsage[] =
    "usage: nullspace generate PRESET --output DATA.csv [flags]\n"
    "       nullspace generate --spec FILE.yaml [--output DATA.csv] [flags]\n"
    "\n"
    "Simulates constrained demonstrations with known ground truth and writes\n"
    "them as a data file with columns traj, t, x1..xD, u1..uD (the null-space\n"
    "part u = N a, plus noise), N1_1..ND_D, a1..aD and phi (potentials only).\n"
    "A fixed --seed gives a byte-identical file; use another seed for a test\n"
    "set. See docs/datasets.md.\n"
    "\n"
    "presets:\n"
    "  seed    the seed paper's experiment: three-link arm, x = q in R^3, one\n"
    "          constraint per trajectory from {hand, wrist, elbow, none},\n"
    "          q_{t+1} = q_t + dt N grad phi(q_t); 40 trajectories x 40 "
    "steps,\n"
    "          dt 0.05. --potential quadratic (phi = -|q - c|^2/2,\n"
    "          c = (.5,.5,.5), starts c + U[-1,1]^3) or sinusoidal\n"
    "          (phi = .5 sum sin(2q_i) cos(2q_{i+1}), starts U[-1,1]^3)\n"
    "  toy     the CCL library's 2-D toy: --samples points (500) x ~ "
    "U[-1,1]^2,\n"
    "          one constraint A ~ U[0,1]^{1x2} per point, N = I - A+A, noise\n"
    "          0.01; --policy linear, limit_cycle or sinusoid\n"
    "  arm     a planar arm of --links unit links (3) or --lengths L1,L2,..;\n"
    "          --policy (quadratic) centred at 0, starts U[-1,1]^n\n"
    "  point   a free point x in R^--dim (2) under random:K constraints\n"
    "\n"
    "flags (default: the preset's or spec's value):\n"
    "  --output FILE          the CSV file to write (required)\n"
    "  --spec FILE.yaml       everything below as YAML (docs/datasets.md)\n"
    "  --seed N               random seed (1)\n"
    "  --trajectories N       number of trajectories (40)\n"
    "  --steps N              samples per trajectory (40)\n"
    "  --samples N            toy: number of points (500)\n"
    "  --noise S              std of Gaussian noise on u (0; toy 0.01)\n"
    "  --dt T                 time step (0.05)\n"
    "  --potential NAME       seed: quadratic | sinusoidal\n"
    "  --policy NAME          toy: linear | limit_cycle | sinusoid;\n"
    "                         arm, point: quadratic | sinusoidal | linear |\n"
    "                         limit_cycle | rotational\n"
    "  --links N, --lengths L arm geometry\n"
    "  --dim D                point: dimension\n"
    "  --constraints A,B,..   pool: hand, hand_x, hand_y, hand_orientation,\n"
    "                         hand_pose, wrist, elbow, point:K, point_x:K,\n"
    "                         point_y:K, random, random:K, none, and\n"
    "                         unions of arm rows such as hand_x+elbow\n"
    "  --constraint KIND      fixed (one per trajectory) | switching (at\n"
    "                         random times, --switch_rate per unit time, 1) |\n"
    "                         continuous (the task row turns, --rotation_rate\n"
    "                         rad per unit time, 1)\n"
    "  --tracking             the task follows a straight-line target at\n"
    "                         --target_speed (0.2) instead of being held\n"
    "  --control KIND         rmrc (velocity control, seed eq. 3) | force\n"
    "                         (seed eq. 4; --weighting rac | osf, --gravity "
    "G)\n";

namespace {

bool IsSet(const char* flag) {
  return !gflags::GetCommandLineFlagInfoOrDie(flag).is_default;
}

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

int RunToy() {
  for (const char* flag :
       {"spec", "potential", "trajectories", "steps", "dt", "links", "lengths",
        "dim", "constraints", "constraint", "switch_rate", "rotation_rate",
        "tracking", "target_speed", "control", "weighting", "gravity"}) {
    if (IsSet(flag)) {
      throw InputError(std::string("--") + flag +
                       " does not apply to the toy preset (its flags are "
                       "--policy, --samples, --noise, --seed)");
    }
  }
  ToyOptions options;
  if (IsSet("policy")) options.policy = ParseToyPolicy(FLAGS_policy);
  if (IsSet("samples")) options.samples = FLAGS_samples;
  if (IsSet("noise")) options.noise = FLAGS_noise;
  options.seed = FLAGS_seed;
  if (FLAGS_output.empty()) throw InputError("generate needs --output FILE");
  const Dataset data = GenerateToy(options);
  WriteDataset(FLAGS_output, data);
  std::printf("wrote %lld samples of the %s toy (D = 2) to %s\n",
              static_cast<long long>(data.size()),
              ToyPolicyName(options.policy), FLAGS_output.c_str());
  return 0;
}

// Applies the flags that were given on top of `spec`.
void ApplyFlags(bool seed_preset, GenerateSpec* spec) {
  if (IsSet("potential") && !seed_preset) {
    throw InputError("--potential belongs to the seed preset; use --policy");
  }
  if (IsSet("samples")) {
    throw InputError(
        "--samples belongs to the toy preset; use "
        "--trajectories and --steps");
  }
  if (IsSet("lengths")) {
    spec->link_lengths.clear();
    for (const std::string& item : SplitList(FLAGS_lengths)) {
      spec->link_lengths.push_back(ParseNumber(item, "lengths"));
    }
  }
  if (IsSet("links")) {
    if (FLAGS_links < 1 || FLAGS_links > 1000) {
      throw InputError("--links must be between 1 and 1000");
    }
    if (IsSet("lengths") &&
        static_cast<int>(spec->link_lengths.size()) != FLAGS_links) {
      throw InputError("--links and --lengths disagree");
    }
    if (!IsSet("lengths")) spec->link_lengths.assign(FLAGS_links, 1.0);
  }
  if (IsSet("dim")) {
    if (!spec->link_lengths.empty()) {
      throw InputError(
          "--dim is for a free point; an arm's dimension is its "
          "number of links");
    }
    spec->dim = FLAGS_dim;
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
  if (IsSet("policy")) spec->policy.kind = ParsePolicyKind(FLAGS_policy);
  RmrcOptions& rmrc = spec->rmrc;
  if (IsSet("seed")) rmrc.seed = FLAGS_seed;
  if (IsSet("trajectories")) rmrc.trajectories = FLAGS_trajectories;
  if (IsSet("steps")) rmrc.steps = FLAGS_steps;
  if (IsSet("noise")) rmrc.noise = FLAGS_noise;
  if (IsSet("dt")) rmrc.dt = FLAGS_dt;
  if (IsSet("constraints")) {
    rmrc.schedule.constraints = SplitList(FLAGS_constraints);
  }
  if (IsSet("constraint")) {
    rmrc.schedule.kind = ParseScheduleKind(FLAGS_constraint);
  }
  if (IsSet("switch_rate")) rmrc.schedule.switch_rate = FLAGS_switch_rate;
  if (IsSet("rotation_rate")) rmrc.schedule.rotation_rate = FLAGS_rotation_rate;
  if (IsSet("tracking")) rmrc.tracking = FLAGS_tracking;
  if (IsSet("target_speed")) rmrc.target_speed = FLAGS_target_speed;
  if (IsSet("control")) spec->control = ParseControlKind(FLAGS_control);
  if (IsSet("weighting")) {
    spec->force.weighting = ParseForceWeighting(FLAGS_weighting);
  }
  if (IsSet("gravity")) spec->force.mass_model.gravity = FLAGS_gravity;
  if ((IsSet("weighting") || IsSet("gravity")) &&
      spec->control != ControlKind::kForce) {
    throw InputError("--weighting and --gravity need --control force");
  }
}

}  // namespace

int RunGenerate(const std::vector<std::string>& positional) {
  if (positional.size() > 1) {
    throw InputError(
        "generate takes one preset (see nullspace generate "
        "--help)");
  }
  GenerateSpec spec;
  std::string output = FLAGS_output;
  std::string what;
  if (IsSet("spec")) {
    if (!positional.empty()) {
      throw InputError("give either a preset or --spec, not both");
    }
    std::string spec_output;
    spec = ReadGenerateSpecFile(FLAGS_spec, &spec_output);
    if (output.empty()) output = spec_output;
    what = FLAGS_spec;
  } else {
    if (positional.empty()) {
      throw InputError(
          "generate needs a preset (seed, toy, arm, point) or "
          "--spec FILE.yaml");
    }
    const std::string& preset = positional[0];
    what = preset;
    if (preset == "toy") return RunToy();
    if (preset == "seed") {
      SeedExperimentOptions options;
      options.potential = ParseSeedPotential(FLAGS_potential);
      spec = SeedExperimentSpec(options);
      if (IsSet("policy") || IsSet("links") || IsSet("lengths") ||
          IsSet("dim")) {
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
                       "' (expected seed, toy, arm or point)");
    }
  }
  ApplyFlags(!positional.empty() && positional[0] == "seed", &spec);
  if (output.empty()) throw InputError("generate needs --output FILE");
  const Dataset data = GenerateFromSpec(spec);
  WriteDataset(output, data);
  std::printf(
      "wrote %lld samples (%d trajectories x %d steps, D = %d, %s "
      "control) of %s to %s\n",
      static_cast<long long>(data.size()), spec.rmrc.trajectories,
      spec.rmrc.steps, data.dim, ControlKindName(spec.control), what.c_str(),
      output.c_str());
  return 0;
}

}  // namespace nullspace
