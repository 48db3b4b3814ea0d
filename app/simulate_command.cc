// nullspace simulate --model MODEL.json --output DIR [flags]
//
// Drives the seed experiment's three-link arm under new tasks with the true
// null-space policy and with the learnt one
// (datasets/simulation/policy_replay.h), prints how far the joint trajectories
// differ and whether the task was met, and writes the trajectories and a grid
// of φ and a for the plots (scripts/plot.py).
#include <gflags/gflags.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <memory>
#include <sstream>
#include <string>
#include <vector>

#include "app/commands.h"
#include "app/simulate_outputs.h"
#include "base/output_checks.h"
#include "base/progress.h"
#include <nullspace/base/error.h>
#include <nullspace/datasets/io/csv.h>
#include <nullspace/datasets/simulation/generate_spec.h>
#include <nullspace/datasets/simulation/null_space_projection.h>
#include <nullspace/datasets/simulation/planar_arm.h>
#include <nullspace/datasets/simulation/policy_replay.h>
#include <nullspace/datasets/simulation/presets.h>
#include <nullspace/models/model_file.h>

DECLARE_string(model);
DECLARE_string(output);

DEFINE_string(true_policy, "quadratic",
              "simulate: the seed experiment's true potential the model was "
              "learnt from (quadratic | sinusoidal).");
DEFINE_string(tasks, "rmrc,force",
              "simulate: the tasks to run, comma separated: rmrc (velocity "
              "control, seed eq. 3) and force (force control, seed eq. 4).");
DEFINE_string(start, "0.2,0.9,0.2",
              "simulate: the start joint angles q1,q2,q3 (rad).");
DEFINE_string(hand_move, "-0.6,-0.5",
              "simulate: the hand's straight-line displacement dx,dy.");
DEFINE_double(duration, 2.0, "simulate: duration of the motion (s).");
DEFINE_double(time_step, 0.01, "simulate: RK4 step and sample interval (s).");
DEFINE_string(force_weighting, "rac",
              "simulate: force-control paradigm: rac (W = M^-2) or osf "
              "(W = M^-1).");
DEFINE_int32(grid_points, 41,
             "simulate: points per axis of the q1-q2 grid of phi and a "
             "written to grid.csv (0: no grid).");
DEFINE_double(task_tolerance, 1e-6,
              "simulate: largest hand error (m) that counts as the task met.");

namespace nullspace {

using internal::Progress;

const char kSimulateUsage[] =
    "usage: nullspace simulate --model MODEL.json --output DIR [flags]\n"
    "\n"
    "Replays a learnt policy on the seed experiment's three-link arm under\n"
    "a new task and compares it with the true policy (docs/behaviour.md):\n"
    "the hand tracks a straight line (minimum-jerk profile) in velocity\n"
    "control (rmrc) and in force control (force) while the null-space\n"
    "policy moves the redundant joint, once with the true potential\n"
    "(--true_policy) and once with MODEL.json. Prints, as `name value`:\n"
    "  TASK_rms_joint_difference    RMS over time of |q_true(t) - "
    "q_learnt(t)|\n"
    "  TASK_max_joint_difference    its maximum (rad)\n"
    "  TASK_final_joint_difference  at the end of the motion\n"
    "  TASK_max_task_error_true     largest hand error, true policy (m)\n"
    "  TASK_max_task_error_learnt   largest hand error, learnt policy (m)\n"
    "  TASK_policy_effect_rms/_max  the same for q_true vs no null-space\n"
    "                               policy (a = 0): what the policy changes\n"
    "  TASK_task_met                1 when both are below --task_tolerance\n"
    "and writes into DIR (created when missing):\n"
    "  rmrc.csv, force.csv  the replays (column policy: 0 true, 1 learnt,\n"
    "                       2 no null-space policy):\n"
    "                       t, q, qdot, joint points px0,py0..px3,py3,\n"
    "                       target_x, target_y, task_error, na1..na3 (N a)\n"
    "  grid.csv             a q1-q2 grid (q3 fixed at the middle of the\n"
    "                       training box): phi_true, phi_learnt, a_true*,\n"
    "                       a_learnt*, and na_true*, na_learnt* = N a under\n"
    "                       the hand constraint (W = I)\n"
    "\n"
    "flags:\n"
    "  --model MODEL.json     learnt model (dimension 3)\n"
    "  --output DIR           output folder\n"
    "  --true_policy NAME     quadratic | sinusoidal (default quadratic)\n"
    "  --tasks LIST           rmrc,force (default both)\n"
    "  --start Q              start joint angles (default 0.2,0.9,0.2)\n"
    "  --hand_move DX,DY      hand displacement (default -0.6,-0.5)\n"
    "  --duration S           motion duration (default 2)\n"
    "  --time_step S          RK4 step (default 0.01)\n"
    "  --force_weighting rac|osf  force-control paradigm (default rac)\n"
    "  --grid_points N        grid resolution (default 41; 0: no grid)\n"
    "  --task_tolerance M     hand error that counts as met (default 1e-6)\n"
    "\n"
    "On a URDF robot (--robot FILE, or the robot a `projection: robot` model\n"
    "was trained with; docs/robots.md): the tip tracks a straight line\n"
    "(--robot_hand_move DX,DY,DZ) in velocity control from --start (default\n"
    "the middle of the joint ranges); the true policy is the --true_policy\n"
    "potential centred there, as `generate` with a robot simulates it.\n"
    "Writes rmrc.csv (t, q, every link's origin px,py,pz, target, task_error)\n"
    "and grid.csv (phi and a over --robot_grid_joints, default 1,2).\n"
    "  --robot FILE.urdf      the robot (--robot_base, --robot_tip: the "
    "chain)\n";

std::vector<double> FlagNumbers(const std::string& flag,
                                const std::string& text) {
  std::vector<double> values;
  std::stringstream stream(text);
  std::string field;
  while (std::getline(stream, field, ',')) {
    double value = 0;
    std::string why;
    if (!ParseCsvNumber(field, &value, &why)) {
      throw InputError("--" + flag + ": '" + field + "' " + why);
    }
    values.push_back(value);
  }
  return values;
}

namespace {

std::vector<double> ParseList(const std::string& flag, const std::string& text,
                              size_t count) {
  const std::vector<double> values = FlagNumbers(flag, text);
  if (values.size() != count) {
    throw InputError("--" + flag + " needs " + std::to_string(count) +
                     " comma-separated numbers, got '" + text + "'");
  }
  return values;
}

std::vector<std::string> ParseTasks(const std::string& text) {
  std::vector<std::string> tasks;
  std::stringstream stream(text);
  std::string task;
  while (std::getline(stream, task, ',')) {
    if (task != "rmrc" && task != "force") {
      throw InputError("--tasks: unknown task '" + task +
                       "' (expected rmrc and/or force)");
    }
    tasks.push_back(task);
  }
  if (tasks.empty()) throw InputError("--tasks names no task");
  return tasks;
}

struct Table {
  std::vector<std::string> columns;
  RowMatrix values;
};

// φ and a of the true and learnt policies on a q1-q2 grid, q3 fixed, with
// the projections under the hand constraint.
Table ComputeGrid(const PlanarArm& arm, const Policy& truth,
                  const PolicyModel& learnt, const Eigen::VectorXd& low,
                  const Eigen::VectorXd& high, int points) {
  const int n = arm.links();
  std::vector<std::string> columns;
  for (int j = 1; j <= n; ++j) columns.push_back("q" + std::to_string(j));
  columns.push_back("phi_true");
  columns.push_back("phi_learnt");
  for (const char* name : {"a_true", "a_learnt", "na_true", "na_learnt"}) {
    for (int j = 1; j <= n; ++j) columns.push_back(name + std::to_string(j));
  }
  RowMatrix values(static_cast<Eigen::Index>(points) * points,
                   static_cast<Eigen::Index>(columns.size()));
  Eigen::VectorXd q = 0.5 * (low + high);
  Eigen::VectorXd a_learnt(n);
  Eigen::MatrixXd jacobian(2, n);
  NullSpaceProjection projector;
  Eigen::Index row = 0;
  for (int i = 0; i < points; ++i) {
    for (int j = 0; j < points; ++j, ++row) {
      q(0) = low(0) + (high(0) - low(0)) * i / (points - 1);
      q(1) = low(1) + (high(1) - low(1)) * j / (points - 1);
      const Eigen::VectorXd a_true = truth.Action(q);
      learnt.Evaluate(q.data(), a_learnt.data());
      arm.PositionJacobian(arm.Compute(q), arm.Hand(), &jacobian);
      projector.Compute(jacobian);
      Eigen::Index c = 0;
      values.block(row, c, 1, n) = q.transpose();
      c += n;
      values(row, c++) = truth.has_potential() ? truth.Potential(q) : 0.0;
      values(row, c++) =
          learnt.has_potential() ? learnt.Potential(q.data()) : 0.0;
      values.block(row, c, 1, n) = a_true.transpose();
      c += n;
      values.block(row, c, 1, n) = a_learnt.transpose();
      c += n;
      values.block(row, c, 1, n) =
          (projector.projection() * a_true).transpose();
      c += n;
      values.block(row, c, 1, n) =
          (projector.projection() * a_learnt).transpose();
    }
  }
  if (!values.allFinite()) {
    ThrowInputError(FLAGS_model,
                    "the model's predictions on the grid are "
                    "not finite");
  }
  return {std::move(columns), std::move(values)};
}

}  // namespace

int RunSimulate(const std::vector<std::string>& positional) {
  if (!positional.empty()) {
    throw InputError("simulate takes no positional arguments, got '" +
                     positional[0] + "'");
  }
  if (FLAGS_model.empty() || FLAGS_output.empty()) {
    throw InputError("simulate needs --model and --output (a folder)");
  }
  const SeedPotential potential = ParseSeedPotential(FLAGS_true_policy);
  const std::vector<std::string> tasks = ParseTasks(FLAGS_tasks);
  if (FLAGS_grid_points != 0 &&
      (FLAGS_grid_points < 2 || FLAGS_grid_points > 1000)) {
    throw InputError("--grid_points must be 0 or in [2, 1000]");
  }
  if (!(FLAGS_task_tolerance > 0.0)) {
    throw InputError("--task_tolerance must be > 0");
  }
  // A URDF robot (--robot, or the one the model was trained with).
  const RobotSource robot = RobotOfSimulation();
  if (!robot.empty()) return RunSimulateRobot(robot, tasks);

  // The seed experiment's arm, true policy and training box, exactly as
  // `nullspace generate seed --potential NAME` simulates them.
  SeedExperimentOptions seed;
  seed.potential = potential;
  const GenerateSpec spec = SeedExperimentSpec(seed);
  const PlanarArm arm(spec.link_lengths);
  const std::unique_ptr<Policy> truth = MakePolicy(spec.policy, arm.links());
  Eigen::VectorXd box_low = spec.rmrc.start_low;
  Eigen::VectorXd box_high = spec.rmrc.start_high;
  if (box_low.size() != arm.links() || box_high.size() != arm.links()) {
    const Eigen::VectorXd centre =
        spec.policy.centre.size() == arm.links()
            ? spec.policy.centre
            : Eigen::VectorXd(Eigen::VectorXd::Zero(arm.links()));
    box_low = centre.array() - 1.0;
    box_high = centre.array() + 1.0;
  }
  // The folder and every file in it are checked (temporary files made)
  // before the work; all files are replaced together at the end.
  SimulateOutputs outputs(FLAGS_output, tasks, FLAGS_grid_points > 0,
                          {FLAGS_model});
  const ModelFile model = ReadModelFile(FLAGS_model);
  if (model.dim() != arm.links()) {
    ThrowInputError(FLAGS_model, "has dimension " +
                                     std::to_string(model.dim()) +
                                     " but the seed experiment's arm has " +
                                     std::to_string(arm.links()) + " joints");
  }
  RequirePolicyModel(model);
  const FunctionPolicy learnt = PolicyFromModel(model.model);

  // The reference: the same task with no null-space motion (a = 0), which
  // shows how much the policy changes the motion at all.
  const int dim = arm.links();
  const FunctionPolicy no_policy(
      dim, [dim](const double*, double* a) { std::fill(a, a + dim, 0.0); }, {},
      "no null-space policy");

  ReplayOptions options;
  const std::vector<double> start = ParseList("start", FLAGS_start, 3);
  options.start = Eigen::Map<const Eigen::VectorXd>(start.data(), 3);
  const std::vector<double> move = ParseList("hand_move", FLAGS_hand_move, 2);
  options.hand_displacement = Eigen::Vector2d(move[0], move[1]);
  options.duration = FLAGS_duration;
  options.time_step = FLAGS_time_step;
  options.force.weighting = ParseForceWeighting(FLAGS_force_weighting);

  // Everything is computed before any file is written (no partial output).
  Progress progress(
      "simulate",
      static_cast<int64_t>(tasks.size()) * 3 *
          (FLAGS_time_step > 0 && FLAGS_duration > 0 ? ReplaySteps(options)
                                                     : 0),
      "steps");
  options.on_step = [&progress] { progress.Advance(); };
  struct Run {
    std::string task;
    ReplayTrajectory truth, learnt, none;
    ReplayComparison comparison, effect;
  };
  std::vector<Run> runs;
  for (const std::string& task : tasks) {
    Run run;
    run.task = task;
    auto replay = task == "rmrc" ? ReplayRmrcTracking : ReplayForceTracking;
    run.truth = replay(arm, *truth, options);
    try {
      run.learnt = replay(arm, learnt, options);
    } catch (const InputError& e) {
      ThrowInputError(FLAGS_model,
                      std::string("the learnt policy: ") + e.what());
    }
    run.none = replay(arm, no_policy, options);
    run.comparison = CompareReplays(run.truth, run.learnt);
    run.effect = CompareReplays(run.truth, run.none);
    runs.push_back(std::move(run));
  }
  progress.Finish();

  Table grid;
  if (FLAGS_grid_points > 0) {
    // The grid spans the training start box of the chosen potential.
    grid = ComputeGrid(arm, *truth, *model.model, box_low, box_high,
                       FLAGS_grid_points);
  }

  const std::vector<std::string> columns = ReplayColumns(arm.links());
  for (size_t i = 0; i < runs.size(); ++i) {
    const Run& run = runs[i];
    const Eigen::Index length = run.truth.t.size();
    RowMatrix rows(3 * length, static_cast<Eigen::Index>(columns.size()));
    rows.middleRows(0, length) = ReplayRows(run.truth, 0);
    rows.middleRows(length, length) = ReplayRows(run.learnt, 1);
    rows.middleRows(2 * length, length) = ReplayRows(run.none, 2);
    WriteCsv(outputs.task_file(i), columns, rows);
  }
  if (outputs.grid_file() != nullptr) {
    WriteCsv(outputs.grid_file(), grid.columns, grid.values);
  }
  outputs.Commit();

  std::printf("# %s vs %s; hand moves (%g, %g) in %g s from q = (%s)\n",
              truth->Describe().c_str(), learnt.Describe().c_str(), move[0],
              move[1], FLAGS_duration, FLAGS_start.c_str());
  for (const Run& run : runs) {
    const ReplayComparison& c = run.comparison;
    const char* t = run.task.c_str();
    std::printf("%s_rms_joint_difference %.6e\n", t, c.rms_joint_difference);
    std::printf("%s_max_joint_difference %.6e\n", t, c.max_joint_difference);
    std::printf("%s_final_joint_difference %.6e\n", t,
                c.final_joint_difference);
    std::printf("%s_max_task_error_true %.6e\n", t, c.max_task_error_truth);
    std::printf("%s_max_task_error_learnt %.6e\n", t, c.max_task_error_learnt);
    std::printf("%s_policy_effect_rms %.6e\n", t,
                run.effect.rms_joint_difference);
    std::printf("%s_policy_effect_max %.6e\n", t,
                run.effect.max_joint_difference);
    std::printf("%s_task_met %d\n", t,
                c.max_task_error_truth <= FLAGS_task_tolerance &&
                    c.max_task_error_learnt <= FLAGS_task_tolerance);
  }
  return 0;
}

}  // namespace nullspace
