// nullspace simulate --robot URDF --model MODEL.json --output DIR [flags]
//
// The robot branch of `simulate` (simulate_command.cc): replays the true and
// the learnt null-space policy on a URDF robot while its tip tracks a
// straight line (datasets/robot/robot_replay.h) in velocity control (rmrc)
// and, when the URDF has inertias, force control (force, --force_weighting),
// prints how far the joint trajectories part, and writes the replays
// (rmrc.csv, force.csv: every link's origin, for 3-D plots) and a grid of φ
// and a over two joints (scripts/plot_robot.py).
#include <gflags/gflags.h>

#include <cmath>
#include <cstdio>
#include <memory>
#include <sstream>
#include <string>
#include <vector>

#include "app/commands.h"
#include "app/simulate_outputs.h"
#include <nullspace/base/error.h>
#include <nullspace/datasets/io/csv.h>
#include <nullspace/datasets/robot/robot_model.h>
#include <nullspace/datasets/robot/robot_replay.h>
#include <nullspace/datasets/simulation/force_control.h>
#include <nullspace/datasets/simulation/generate_spec.h>
#include <nullspace/datasets/simulation/policy_replay.h>
#include <nullspace/models/model_file.h>

DECLARE_string(model);
DECLARE_string(output);
DECLARE_string(true_policy);
DECLARE_string(start);
DECLARE_double(duration);
DECLARE_double(time_step);
DECLARE_int32(grid_points);
DECLARE_double(task_tolerance);
DECLARE_string(tasks);
DECLARE_string(force_weighting);

DEFINE_string(robot, "",
              "simulate: a URDF robot to replay on instead of the planar arm "
              "(default: the robot the model was trained with, if any).");
DEFINE_string(robot_base, "", "simulate: the robot chain's base link.");
DEFINE_string(robot_tip, "", "simulate: the robot chain's tip link.");
DEFINE_string(robot_hand_move, "-0.1,0.1,-0.1",
              "simulate: the robot tip's straight-line displacement dx,dy,dz "
              "(m, base frame).");
DEFINE_string(robot_grid_joints, "1,2",
              "simulate: the two joints (1-based) of the robot's phi/a grid.");

namespace nullspace {

namespace {

bool FlagIsDefault(const char* name) {
  return gflags::GetCommandLineFlagInfoOrDie(name).is_default;
}

}  // namespace

// The robot the model names, or "" (models trained with projection: robot
// record it).
RobotSource RobotOfSimulation() {
  RobotSource source{FLAGS_robot, FLAGS_robot_base, FLAGS_robot_tip};
  if (!source.empty()) return source;
  const ModelFile model = ReadModelFile(FLAGS_model);
  if (model.training.contains("robot")) {
    const auto& r = model.training["robot"];
    source.urdf = r.value("urdf", "");
    source.base = r.value("base", "");
    source.tip = r.value("tip", "");
  }
  return source;
}

void RequirePolicyModel(const ModelFile& model) {
  if (model.method == Method::kComponent ||
      model.method == Method::kConstraint) {
    ThrowInputError(FLAGS_model, std::string("is a ") + ToString(model.method) +
                                     " model, not a policy: simulate needs a "
                                     "policy or potential model");
  }
}

int RunSimulateRobot(const RobotSource& source,
                     const std::vector<std::string>& tasks) {
  // As on the planar arm: the folder and every file in it are checked
  // (temporary files made) before the work, and replaced together at the end.
  SimulateOutputs outputs(FLAGS_output, tasks, FLAGS_grid_points > 0,
                          {FLAGS_model, source.urdf});
  const RobotModel robot = RobotModel::FromSource(source);
  const int dof = robot.dof();
  const ModelFile model = ReadModelFile(FLAGS_model);
  RequirePolicyModel(model);
  if (model.dim() != dof) {
    ThrowInputError(FLAGS_model, "has dimension " +
                                     std::to_string(model.dim()) +
                                     " but the robot's chain " + robot.base() +
                                     " → " + robot.tip() + " has " +
                                     std::to_string(dof) + " joints");
  }
  // The true policy as `generate` with a robot simulates it by default.
  PolicySpec truth_spec;
  truth_spec.kind = ParsePolicyKind(FLAGS_true_policy);
  truth_spec.centre = robot.MidConfiguration();
  const std::unique_ptr<Policy> truth = MakePolicy(truth_spec, dof);
  const std::shared_ptr<const PolicyModel> learnt = model.model;

  RobotReplayOptions options;
  if (!FlagIsDefault("start")) {
    const std::vector<double> start = FlagNumbers("start", FLAGS_start);
    options.start = Eigen::Map<const Eigen::VectorXd>(
        start.data(), static_cast<Eigen::Index>(start.size()));
  }
  const std::vector<double> move =
      FlagNumbers("robot_hand_move", FLAGS_robot_hand_move);
  if (move.size() != 3) {
    throw InputError("--robot_hand_move needs 3 comma-separated numbers");
  }
  options.hand_move = Eigen::Vector3d(move[0], move[1], move[2]);
  options.duration = FLAGS_duration;
  options.time_step = FLAGS_time_step;
  const std::vector<double> joints =
      FlagNumbers("robot_grid_joints", FLAGS_robot_grid_joints);
  if (joints.size() != 2 || joints[0] < 1 || joints[1] < 1 || joints[0] > dof ||
      joints[1] > dof || joints[0] == joints[1] ||
      joints[0] != std::floor(joints[0]) ||
      joints[1] != std::floor(joints[1])) {
    throw InputError("--robot_grid_joints needs two different joints in 1…" +
                     std::to_string(dof));
  }
  const int gi = static_cast<int>(joints[0]) - 1;
  const int gj = static_cast<int>(joints[1]) - 1;

  const JointPolicy true_policy = [&](const Eigen::VectorXd& q) {
    return truth->Action(q);
  };
  const FunctionPolicy learnt_as_policy = PolicyFromModel(learnt);
  const JointPolicy learnt_policy = [&](const Eigen::VectorXd& q) {
    return learnt_as_policy.Action(q);
  };
  const JointPolicy no_policy = [&](const Eigen::VectorXd&) {
    return Eigen::VectorXd(Eigen::VectorXd::Zero(dof));
  };
  options.weighting = ParseForceWeighting(FLAGS_force_weighting);
  // Force control needs inertias: without them the default task list
  // replays RMRC only (naming force explicitly is an error).
  std::vector<std::string> replayed;
  for (const std::string& task : tasks) {
    if (task == "force" && !robot.has_inertia() && FlagIsDefault("tasks")) {
      std::fprintf(stderr,
                   "note: %s has no inertias: force control not replayed\n",
                   robot.source().c_str());
      continue;
    }
    replayed.push_back(task);
  }
  struct Run {
    std::string task;
    RobotReplay truth, learnt, none;
  };
  std::vector<Run> runs;
  for (const std::string& task : replayed) {
    const auto replay = task == "force" ? ReplayForceOnRobot : ReplayOnRobot;
    runs.push_back({task, replay(robot, true_policy, options),
                    replay(robot, learnt_policy, options),
                    replay(robot, no_policy, options)});
  }

  // The grid: joints gi, gj over their range (±π when unlimited; the
  // middle ± 1 clipped), the others at the start.
  const Eigen::VectorXd centre =
      options.start.size() == dof ? options.start : robot.MidConfiguration();
  RowMatrix grid;
  std::vector<std::string> grid_columns = {
      "qa",       "qb",       "phi_true",   "phi_learnt",
      "a_true_a", "a_true_b", "a_learnt_a", "a_learnt_b"};
  const int points = FLAGS_grid_points;
  if (points > 0) {
    const auto range = [&](int i, double* lo, double* hi) {
      const RobotJoint& j = robot.joints()[i];
      *lo = std::max(centre[i] - 1.0, std::isfinite(j.lower) ? j.lower : -M_PI);
      *hi = std::min(centre[i] + 1.0, std::isfinite(j.upper) ? j.upper : M_PI);
    };
    double alo, ahi, blo, bhi;
    range(gi, &alo, &ahi);
    range(gj, &blo, &bhi);
    grid.resize(static_cast<Eigen::Index>(points) * points, 8);
    Eigen::VectorXd a_learnt(dof);
    for (int r = 0; r < points; ++r) {
      for (int c = 0; c < points; ++c) {
        Eigen::VectorXd q = centre;
        q[gi] = alo + (ahi - alo) * c / (points - 1);
        q[gj] = blo + (bhi - blo) * r / (points - 1);
        const Eigen::VectorXd a_true = truth->Action(q);
        learnt->Evaluate(q.data(), a_learnt.data());
        const Eigen::Index row = static_cast<Eigen::Index>(r) * points + c;
        grid.row(row) << q[gi], q[gj], truth->Potential(q),
            learnt->has_potential() ? learnt->Potential(q.data()) : 0.0,
            a_true[gi], a_true[gj], a_learnt[gi], a_learnt[gj];
      }
    }
  }

  const std::vector<std::string> columns = RobotReplayColumns(robot);
  const Eigen::Index length = runs.front().truth.t.size();
  for (size_t k = 0; k < runs.size(); ++k) {
    const Run& run = runs[k];
    RowMatrix rows(3 * length, static_cast<Eigen::Index>(columns.size()));
    rows.middleRows(0, length) = RobotReplayRows(run.truth, 0);
    rows.middleRows(length, length) = RobotReplayRows(run.learnt, 1);
    rows.middleRows(2 * length, length) = RobotReplayRows(run.none, 2);
    WriteCsv(outputs.task_file(k), columns, rows);
  }
  if (outputs.grid_file() != nullptr) {
    WriteCsv(outputs.grid_file(), grid_columns, grid);
  }
  outputs.Commit();

  const auto differences = [&](const RobotReplay& a, const RobotReplay& b,
                               double* rms, double* max, double* final) {
    double sum = 0;
    *max = 0;
    for (Eigen::Index k = 0; k < length; ++k) {
      const double d = (a.q.row(k) - b.q.row(k)).norm();
      sum += d * d;
      *max = std::max(*max, d);
    }
    *rms = std::sqrt(sum / length);
    *final = (a.q.row(length - 1) - b.q.row(length - 1)).norm();
  };
  std::printf(
      "# robot %s (%s → %s, %d joints): %s vs the learnt model; tip "
      "moves (%g, %g, %g) in %g s\n",
      robot.name().c_str(), robot.base().c_str(), robot.tip().c_str(), dof,
      truth->Describe().c_str(), move[0], move[1], move[2], FLAGS_duration);
  for (const Run& run : runs) {
    double rms, max, final_difference, effect_rms, effect_max, effect_final;
    differences(run.truth, run.learnt, &rms, &max, &final_difference);
    differences(run.truth, run.none, &effect_rms, &effect_max, &effect_final);
    const double error_true = run.truth.task_error.maxCoeff();
    const double error_learnt = run.learnt.task_error.maxCoeff();
    const char* task = run.task.c_str();
    std::printf("%s_rms_joint_difference %.6e\n", task, rms);
    std::printf("%s_max_joint_difference %.6e\n", task, max);
    std::printf("%s_final_joint_difference %.6e\n", task, final_difference);
    std::printf("%s_max_task_error_true %.6e\n", task, error_true);
    std::printf("%s_max_task_error_learnt %.6e\n", task, error_learnt);
    std::printf("%s_policy_effect_rms %.6e\n", task, effect_rms);
    std::printf("%s_policy_effect_max %.6e\n", task, effect_max);
    std::printf("%s_task_met %d\n", task,
                error_true <= FLAGS_task_tolerance &&
                    error_learnt <= FLAGS_task_tolerance);
  }
  return 0;
}

}  // namespace nullspace
