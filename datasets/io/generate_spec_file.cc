#include "datasets/io/generate_spec_file.h"

#include <yaml-cpp/yaml.h>

#include <cmath>
#include <functional>
#include <map>
#include <memory>
#include <set>
#include <vector>

#include "base/yaml_reader.h"
#include <nullspace/base/atomic_file.h>
#include <nullspace/base/error.h>
#include <nullspace/datasets/robot/robot_constraint.h>
#include <nullspace/datasets/robot/robot_model.h>
#include <nullspace/datasets/robot/robot_simulation.h>
#include <nullspace/datasets/simulation/planar_arm.h>
#include <nullspace/datasets/simulation/presets.h>
#include <nullspace/datasets/simulation/task_constraint.h>

namespace nullspace {

using internal::LoadYamlDocument;
using internal::ResolveRelativeTo;
using internal::YamlReader;

namespace {

// Rethrows an InputError from a check as "file:line:column: 'key' message".
template <typename F>
void AtNode(const YamlReader& in, const YAML::Node& node,
            const std::string& key, F check) {
  try {
    check();
  } catch (const InputError& e) {
    in.Fail(node, key, std::string("is invalid: ") + e.what());
  }
}

}  // namespace

GenerateSpec ReadGenerateSpecFile(const std::string& path,
                                  std::string* output) {
  // Bounded, NUL-checked reading (as for problem files).
  const YAML::Node root =
      LoadYamlDocument(ReadWholeTextFile(path, size_t{16} << 20), path);
  const std::string not_a_mapping =
      "a generate spec must be a mapping of keys (policy:, constraints:, …)";
  const YamlReader in(path, not_a_mapping);
  if (!root.IsMap()) ThrowInputError(path, not_a_mapping);
  // The preset is the starting point that the other keys modify.
  GenerateSpec spec;
  std::string preset = "arm";
  if (root["preset"]) {
    preset = in.Scalar(root["preset"], "preset");
  }
  if (root["potential"] && preset != "seed") {
    in.Fail(root["potential"], "potential", "needs 'preset: seed'");
  }
  if (preset == "seed") {
    SeedExperimentOptions options;
    if (root["potential"]) {
      AtNode(in, root["potential"], "potential", [&] {
        options.potential =
            ParseSeedPotential(in.Scalar(root["potential"], "potential"));
      });
    }
    spec = SeedExperimentSpec(options);
  } else if (preset == "point") {
    spec.link_lengths.clear();
    spec.rmrc.schedule.constraints = {"random"};
  } else if (preset != "arm") {
    in.Fail(root["preset"], "preset",
            "must be seed, arm or point (the toy takes no spec), not '" +
                preset + "'");
  }
  output->clear();
  YAML::Node policy_node, constraints_node, start_node, arm_node, robot_node;
  bool has_start = false;
  // Which keys were given (a default YAML::Node tests true).
  bool has_arm = false, has_policy = false, has_pool = false;
  bool has_robot = false;
  in.ForEachKey(
      root, "",
      {{"preset", [](const YAML::Node&) {}},
       {"potential", [](const YAML::Node&) {}},
       {"seed",
        [&](const YAML::Node& n) { spec.rmrc.seed = in.Unsigned(n, "seed"); }},
       {"output",
        [&](const YAML::Node& n) {
          *output = ResolveRelativeTo(path, in.Scalar(n, "output"));
          if (output->empty()) in.Fail(n, "output", "must name a file");
        }},
       {"trajectories",
        [&](const YAML::Node& n) {
          spec.rmrc.trajectories = in.Integer(n, "trajectories", 1, 100000000);
        }},
       {"steps",
        [&](const YAML::Node& n) {
          spec.rmrc.steps = in.Integer(n, "steps", 1, 100000000);
        }},
       {"dt",
        [&](const YAML::Node& n) { spec.rmrc.dt = in.Positive(n, "dt"); }},
       {"noise",
        [&](const YAML::Node& n) {
          spec.rmrc.noise = in.NonNegative(n, "noise");
        }},
       {"dim",
        [&](const YAML::Node& n) {
          if (preset != "point") in.Fail(n, "dim", "needs 'preset: point'");
          spec.dim = in.Integer(n, "dim", 1, 1000);
        }},
       {"arm",
        [&](const YAML::Node& n) {
          if (preset == "point")
            in.Fail(n, "arm", "conflicts with 'preset: point'");
          arm_node = n;
          has_arm = true;
          bool has_links = false, has_lengths = false;
          int links = 0;
          in.ForEachKey(
              n, "arm",
              {{"links",
                [&](const YAML::Node& v) {
                  links = in.Integer(v, "arm.links", 1, 1000);
                  has_links = true;
                }},
               {"lengths", [&](const YAML::Node& v) {
                  const Eigen::VectorXd l = in.Vector(v, "arm.lengths");
                  spec.link_lengths.assign(l.data(), l.data() + l.size());
                  AtNode(in, v, "arm.lengths",
                         [&] { PlanarArm check(spec.link_lengths); });
                  has_lengths = true;
                }}});
          if (has_links && has_lengths &&
              links != static_cast<int>(spec.link_lengths.size())) {
            in.Fail(n, "arm", "has links and lengths that disagree");
          }
          if (has_links && !has_lengths) spec.link_lengths.assign(links, 1.0);
        }},
       {"robot",
        [&](const YAML::Node& n) {
          robot_node = n;
          has_robot = true;
          in.ForEachKey(n, "robot",
                        {{"urdf",
                          [&](const YAML::Node& v) {
                            spec.robot.urdf = ResolveRelativeTo(
                                path, in.Scalar(v, "robot.urdf"));
                          }},
                         {"base",
                          [&](const YAML::Node& v) {
                            spec.robot.base = in.Scalar(v, "robot.base");
                          }},
                         {"tip", [&](const YAML::Node& v) {
                            spec.robot.tip = in.Scalar(v, "robot.tip");
                          }}});
          if (spec.robot.urdf.empty())
            in.Fail(n, "robot", "needs 'urdf: FILE'");
        }},
       {"policy",
        [&](const YAML::Node& n) {
          policy_node = n;
          has_policy = true;
          PolicySpec& p = spec.policy;
          in.ForEachKey(
              n, "policy",
              {{"type",
                [&](const YAML::Node& v) {
                  AtNode(in, v, "policy.type", [&] {
                    p.kind = ParsePolicyKind(in.Scalar(v, "policy.type"));
                  });
                }},
               {"centre",
                [&](const YAML::Node& v) {
                  p.centre = in.Vector(v, "policy.centre");
                }},
               {"weights",
                [&](const YAML::Node& v) {
                  p.weights = in.Vector(v, "policy.weights");
                }},
               {"amplitude",
                [&](const YAML::Node& v) {
                  p.amplitude = in.Number(v, "policy.amplitude");
                }},
               {"frequency",
                [&](const YAML::Node& v) {
                  p.frequency = in.Number(v, "policy.frequency");
                }},
               {"radius",
                [&](const YAML::Node& v) {
                  p.radius = in.Positive(v, "policy.radius");
                }},
               {"angular_rate",
                [&](const YAML::Node& v) {
                  p.angular_rate = in.Number(v, "policy.angular_rate");
                }},
               {"contraction",
                [&](const YAML::Node& v) {
                  p.contraction = in.Number(v, "policy.contraction");
                }},
               {"matrix",
                [&](const YAML::Node& v) {
                  p.matrix = in.Matrix(v, "policy.matrix");
                }},
               {"offset", [&](const YAML::Node& v) {
                  p.offset = in.Vector(v, "policy.offset");
                }}});
        }},
       {"start",
        [&](const YAML::Node& n) {
          start_node = n;
          has_start = true;
        }},
       {"constraints",
        [&](const YAML::Node& n) {
          constraints_node = n;
          ConstraintScheduleOptions& s = spec.rmrc.schedule;
          in.ForEachKey(
              n, "constraints",
              {{"pool",
                [&](const YAML::Node& v) {
                  s.constraints = in.Names(v, "constraints.pool");
                  has_pool = true;
                }},
               {"schedule",
                [&](const YAML::Node& v) {
                  AtNode(in, v, "constraints.schedule", [&] {
                    s.kind =
                        ParseScheduleKind(in.Scalar(v, "constraints.schedule"));
                  });
                }},
               {"switch_rate",
                [&](const YAML::Node& v) {
                  s.switch_rate = in.NonNegative(v, "constraints.switch_rate");
                }},
               {"rotation_rate", [&](const YAML::Node& v) {
                  s.rotation_rate = in.Number(v, "constraints.rotation_rate");
                }}});
        }},
       {"control", [&](const YAML::Node& n) {
          if (n.IsScalar()) {
            AtNode(in, n, "control", [&] {
              spec.control = ParseControlKind(in.Scalar(n, "control"));
            });
            return;
          }
          RmrcOptions& r = spec.rmrc;
          ForceControlOptions& f = spec.force;
          in.ForEachKey(
              n, "control",
              {{"type",
                [&](const YAML::Node& v) {
                  AtNode(in, v, "control.type", [&] {
                    spec.control =
                        ParseControlKind(in.Scalar(v, "control.type"));
                  });
                }},
               {"tracking",
                [&](const YAML::Node& v) {
                  r.tracking = in.Bool(v, "control.tracking");
                }},
               {"target_speed",
                [&](const YAML::Node& v) {
                  r.target_speed = in.Number(v, "control.target_speed");
                }},
               {"tracking_gain",
                [&](const YAML::Node& v) {
                  r.tracking_gain = in.NonNegative(v, "control.tracking_gain");
                }},
               {"weight",
                [&](const YAML::Node& v) {
                  if (v.IsSequence() && v.size() > 0 && v[0].IsScalar()) {
                    r.weight = in.Vector(v, "control.weight").asDiagonal();
                  } else {
                    r.weight = in.Matrix(v, "control.weight");
                  }
                }},
               {"max_speed",
                [&](const YAML::Node& v) {
                  r.max_speed = in.NonNegative(v, "control.max_speed");
                }},
               {"singularity_damping",
                [&](const YAML::Node& v) {
                  r.singularity_damping =
                      in.NonNegative(v, "control.singularity_damping");
                }},
               {"rank_tolerance",
                [&](const YAML::Node& v) {
                  r.rank_tolerance = in.Positive(v, "control.rank_tolerance");
                }},
               {"weighting",
                [&](const YAML::Node& v) {
                  AtNode(in, v, "control.weighting", [&] {
                    f.weighting =
                        ParseForceWeighting(in.Scalar(v, "control.weighting"));
                  });
                }},
               {"masses",
                [&](const YAML::Node& v) {
                  const Eigen::VectorXd m = in.Vector(v, "control.masses");
                  f.mass_model.masses.assign(m.data(), m.data() + m.size());
                }},
               {"gravity",
                [&](const YAML::Node& v) {
                  f.mass_model.gravity = in.Number(v, "control.gravity");
                }},
               {"damping",
                [&](const YAML::Node& v) {
                  f.mass_model.damping = in.NonNegative(v, "control.damping");
                }},
               {"stiffness",
                [&](const YAML::Node& v) {
                  f.stiffness = in.NonNegative(v, "control.stiffness");
                }},
               {"task_damping",
                [&](const YAML::Node& v) {
                  f.task_damping = in.NonNegative(v, "control.task_damping");
                }},
               {"substeps", [&](const YAML::Node& v) {
                  f.substeps = in.Integer(v, "control.substeps", 1, 10000);
                }}});
        }}});

  // A robot replaces the planar arm; its defaults replace the preset's.
  std::unique_ptr<RobotModel> robot;
  if (has_robot) {
    if (has_arm) in.Fail(robot_node, "robot", "conflicts with 'arm'");
    if (preset == "point") {
      in.Fail(robot_node, "robot", "conflicts with 'preset: point'");
    }
    robot = std::make_unique<RobotModel>(RobotModel::FromSource(spec.robot));
    spec.link_lengths.clear();
    if (!has_pool) {
      spec.rmrc.schedule.constraints = DefaultRobotConstraints();
    }
    if (!has_policy && spec.policy.centre.size() != robot->dof()) {
      spec.policy.centre.resize(0);
      spec.policy.weights.resize(0);
    }
  }
  // Checks that need the whole spec, reported at the node they concern.
  const int dim = robot ? robot->dof() : SpecDimension(spec);
  std::unique_ptr<PlanarArm> arm;
  if (!spec.link_lengths.empty())
    arm = std::make_unique<PlanarArm>(spec.link_lengths);
  if (policy_node) {
    AtNode(in, policy_node, "policy", [&] { MakePolicy(spec.policy, dim); });
  } else if (spec.policy.centre.size() != 0 &&
             spec.policy.centre.size() != dim) {
    in.Fail(arm_node ? arm_node : root, arm_node ? "arm" : "dim",
            "changes the dimension; give a policy: with a matching centre");
  }
  if (constraints_node && robot) {
    AtNode(in, constraints_node, "constraints", [&] {
      ParseRobotConstraints(spec.rmrc.schedule.constraints, *robot);
      if (spec.rmrc.schedule.kind == ScheduleKind::kContinuous) {
        throw InputError("a robot's schedule must be fixed or switching");
      }
    });
  } else if (constraints_node) {
    AtNode(in, constraints_node, "constraints", [&] {
      CheckConstraintNames(spec.rmrc.schedule.constraints, arm.get(), dim);
    });
  }
  if (has_start) {
    in.ForEachKey(
        start_node, "start",
        {{"low",
          [&](const YAML::Node& v) {
            spec.rmrc.start_low =
                v.IsScalar()
                    ? Eigen::VectorXd::Constant(dim, in.Number(v, "start.low"))
                    : in.Vector(v, "start.low");
          }},
         {"high", [&](const YAML::Node& v) {
            spec.rmrc.start_high =
                v.IsScalar()
                    ? Eigen::VectorXd::Constant(dim, in.Number(v, "start.high"))
                    : in.Vector(v, "start.high");
          }}});
    if (spec.rmrc.start_low.size() != dim ||
        spec.rmrc.start_high.size() != dim) {
      in.Fail(start_node, "start",
              "needs low and high with " + std::to_string(dim) + " entries");
    }
    if ((spec.rmrc.start_high.array() < spec.rmrc.start_low.array()).any()) {
      in.Fail(start_node, "start", "needs low ≤ high");
    }
  } else if (spec.rmrc.start_low.size() != 0 &&
             spec.rmrc.start_low.size() != dim) {
    spec.rmrc.start_low.resize(0);  // the preset's box no longer fits
    spec.rmrc.start_high.resize(0);
  }
  if (spec.control == ControlKind::kForce && !arm && !robot) {
    ThrowInputError(path, "'control: force' needs an arm");
  }
  if (spec.rmrc.weight.size() > 0 &&
      (spec.rmrc.weight.rows() != dim || spec.rmrc.weight.cols() != dim)) {
    ThrowInputError(path, "'control.weight' must be " + std::to_string(dim) +
                              "×" + std::to_string(dim));
  }
  return spec;
}

}  // namespace nullspace
