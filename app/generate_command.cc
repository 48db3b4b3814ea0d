// nullspace generate PRESET|--spec FILE.yaml --output DATA.csv [flags]
//
// Thin wiring: presets and flags fill a GenerateSpec (datasets/), which the
// simulators run; the data set is written with WriteDataset.
#include <gflags/gflags.h>

#include <cstdio>
#include <string>
#include <vector>

#include "app/commands.h"
#include "base/output_set.h"
#include <nullspace/base/error.h>
#include <nullspace/datasets/dataset.h>
#include <nullspace/datasets/io/generate_spec_file.h>
#include <nullspace/datasets/simulation/generate_flags.h>
#include <nullspace/datasets/simulation/generate_spec.h>
#include <nullspace/datasets/simulation/raw_presets.h>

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
DEFINE_string(record, "",
              "generate: 'raw' records raw commands u = u_task + N a (with "
              "the true v = N a in v columns).");
DEFINE_int32(task_row, 0,
             "generate two_link_task: the selected row, 0 (x) or 1 (y).");

namespace nullspace {

using internal::OutputSet;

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
    "  component_toy  CCL's component-learning toy: --samples raw commands\n"
    "          (500), one fixed random constraint with a task part,\n"
    "          --noise 0.01, --policy linear|limit_cycle|sinusoid\n"
    "  parabola  CCL's parabola constraint A ∝ [4x1, -1] along\n"
    "          --trajectories (40) x --steps (25), a = -x\n"
    "  two_link_task  two-link arm, A = Λ J(q) selecting hand row\n"
    "          --task_row (0: x, 1: y), with J columns\n"
    "  revisit --trajectories states x ~ U[-1,1]^--dim (3), each visited\n"
    "          --steps times (D+1) under its own random constraint of rank\n"
    "          1..D-1 (for method: euclid); --policy as for point\n"
    "\n"
    "flags (default: the preset's or spec's value):\n"
    "  --output FILE          the CSV file to write (required; '-' for\n"
    "                         standard output)\n"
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
    "G)\n"
    "  --record raw           rmrc presets and specs: record the raw command\n"
    "                         u = u_task + N a (+ noise), the true v = N a\n"
    "                         in v columns (docs/raw.md)\n";

namespace {

bool IsSet(const char* flag) {
  return !gflags::GetCommandLineFlagInfoOrDie(flag).is_default;
}

// The flags given on the command line (datasets/simulation/generate_flags.h
// decides what they do).
GenerateFlags GivenFlags() {
  GenerateFlags flags;
  flags.show_progress = true;
  if (IsSet("potential")) flags.potential = FLAGS_potential;
  if (IsSet("policy")) flags.policy = FLAGS_policy;
  if (IsSet("seed")) flags.seed = FLAGS_seed;
  if (IsSet("trajectories")) flags.trajectories = FLAGS_trajectories;
  if (IsSet("steps")) flags.steps = FLAGS_steps;
  if (IsSet("samples")) flags.samples = FLAGS_samples;
  if (IsSet("noise")) flags.noise = FLAGS_noise;
  if (IsSet("dt")) flags.dt = FLAGS_dt;
  if (IsSet("links")) flags.links = FLAGS_links;
  if (IsSet("lengths")) flags.lengths = FLAGS_lengths;
  if (IsSet("dim")) flags.dim = FLAGS_dim;
  if (IsSet("constraints")) flags.constraints = FLAGS_constraints;
  if (IsSet("constraint")) flags.constraint = FLAGS_constraint;
  if (IsSet("switch_rate")) flags.switch_rate = FLAGS_switch_rate;
  if (IsSet("rotation_rate")) flags.rotation_rate = FLAGS_rotation_rate;
  if (IsSet("tracking")) flags.tracking = FLAGS_tracking;
  if (IsSet("target_speed")) flags.target_speed = FLAGS_target_speed;
  if (IsSet("control")) flags.control = FLAGS_control;
  if (IsSet("weighting")) flags.weighting = FLAGS_weighting;
  if (IsSet("gravity")) flags.gravity = FLAGS_gravity;
  if (IsSet("record")) flags.record = FLAGS_record;
  if (IsSet("task_row")) flags.task_row = FLAGS_task_row;
  return flags;
}

}  // namespace

int RunGenerate(const std::vector<std::string>& positional) {
  if (positional.size() > 1) {
    throw InputError(
        "generate takes one preset (see nullspace generate "
        "--help)");
  }
  const GenerateFlags flags = GivenFlags();
  std::string output = FLAGS_output;
  // The output is checked, with its temporary file made, before the
  // simulation.
  OutputSet outputs({FLAGS_spec});
  AtomicFile* out = nullptr;
  Dataset data;
  std::string summary;
  if (IsSet("spec")) {
    if (!positional.empty()) {
      throw InputError("give either a preset or --spec, not both");
    }
    std::string spec_output;
    GenerateSpec spec = ReadGenerateSpecFile(FLAGS_spec, &spec_output);
    if (output.empty()) output = spec_output;
    ApplyGenerateFlags(flags, false, &spec);
    if (output.empty()) throw InputError("generate needs --output FILE");
    out = &outputs.Add(output);
    if (flags.task_row) {
      throw InputError("--task_row belongs to the two_link_task preset");
    }
    data = GenerateRecording(spec, flags.record);
    summary = GenerateSummary(spec, data, FLAGS_spec);
  } else {
    if (positional.empty()) {
      throw InputError(
          "generate needs a preset (seed, toy, arm, point) or "
          "--spec FILE.yaml");
    }
    if (output.empty()) throw InputError("generate needs --output FILE");
    out = &outputs.Add(output);
    data = GenerateFromPreset(positional[0], flags, &summary);
  }
  WriteDataset(out, data);
  outputs.Commit();
  // With the data on standard output, the summary goes to standard error.
  std::fprintf(out->is_standard_output() ? stderr : stdout,
               "wrote %lld samples %s to %s\n",
               static_cast<long long>(data.size()), summary.c_str(),
               out->is_standard_output() ? "standard output" : output.c_str());
  return 0;
}

}  // namespace nullspace
