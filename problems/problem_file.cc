#include "problems/problem_file.h"

#include <yaml-cpp/yaml.h>

#include <algorithm>
#include <cmath>
#include <functional>
#include <map>
#include <set>
#include <string_view>
#include <vector>

#include "base/enum_names.h"
#include "base/yaml_reader.h"
#include "models/method_names.h"
#include "problems/column_mapping_file.h"
#include "problems/robot_weighting_file.h"
#include <nullspace/base/atomic_file.h>
#include <nullspace/base/error.h>
#include <nullspace/datasets/io/shards.h>

namespace nullspace {

using internal::EnumName;
using internal::kMethodNames;
using internal::kProjectionNames;
using internal::LoadYamlDocument;
using internal::NameOf;
using internal::ParseColumnMapping;
using internal::ParseRobotWeighting;
using internal::ResolveRelativeTo;
using internal::RobotWeightingName;
using internal::ValueOf;
using internal::YamlReader;

namespace {

const EnumName<ConstraintForm> kConstraintForms[] = {
    {ConstraintForm::kConstant, "constant"},
    {ConstraintForm::kState, "state"},
    {ConstraintForm::kTask, "task"}};
const EnumName<Observations> kObservations[] = {
    {Observations::kNullSpace, "null_space"}, {Observations::kRaw, "raw"}};
const EnumName<IntegrationRule> kRules[] = {
    {IntegrationRule::kEuler, "euler"},
    {IntegrationRule::kTrapezoid, "trapezoid"}};
const EnumName<LossKind> kLosses[] = {{LossKind::kNone, "none"},
                                      {LossKind::kHuber, "huber"},
                                      {LossKind::kCauchy, "cauchy"}};
const EnumName<ModelType> kModelTypes[] = {
    {ModelType::kRbf, "rbf"}, {ModelType::kLocalLinear, "local_linear"}};
const EnumName<PenaltyKind> kPenalties[] = {{PenaltyKind::kAuto, "auto"},
                                            {PenaltyKind::kRkhs, "rkhs"},
                                            {PenaltyKind::kRidge, "ridge"}};
const EnumName<LinearSolverKind> kLinearSolvers[] = {
    {LinearSolverKind::kAuto, "auto"},
    {LinearSolverKind::kDenseQr, "dense_qr"},
    {LinearSolverKind::kDenseNormalCholesky, "dense_normal_cholesky"},
    {LinearSolverKind::kSparseNormalCholesky, "sparse_normal_cholesky"},
    {LinearSolverKind::kNormalEquations, "normal_equations"}};

// Deepest nesting accepted; a valid problem file needs 2 (model.width).
constexpr int kMaxYamlDepth = 100;

// Rejects absurdly nested text before yaml-cpp, which parses recursively,
// sees it. The estimate counts flow brackets (quotes ignored, so it can only
// over-count an already invalid file), indentation levels and compact "- "
// / "? " indicators; yaml-cpp's own recursion limit backs it up.
void CheckYamlNesting(const std::string& text, const std::string& path) {
  std::vector<size_t> indents;  // block indentation levels open
  int flow = 0;
  int64_t line_number = 0;
  size_t start = 0;
  while (start <= text.size()) {
    size_t stop = text.find('\n', start);
    if (stop == std::string::npos) stop = text.size();
    const std::string_view line(text.data() + start, stop - start);
    ++line_number;
    size_t indent = 0;
    while (indent < line.size() && line[indent] == ' ') ++indent;
    int depth = flow;
    if (indent < line.size() && line[indent] != '#' && line[indent] != '\r') {
      while (!indents.empty() && indents.back() > indent) indents.pop_back();
      if (indents.empty() || indents.back() < indent) indents.push_back(indent);
      size_t at = indent;
      int compact = 0;
      while (at < line.size() && (line[at] == '-' || line[at] == '?') &&
             (at + 1 == line.size() || line[at + 1] == ' ' ||
              line[at + 1] == '\t')) {
        ++compact;
        ++at;
        while (at < line.size() && (line[at] == ' ' || line[at] == '\t')) ++at;
      }
      depth += static_cast<int>(indents.size()) + 2 * compact;
    }
    for (const char c : line) {
      if (c == '[' || c == '{') {
        depth = std::max(depth, ++flow + static_cast<int>(indents.size()));
      } else if ((c == ']' || c == '}') && flow > 0) {
        --flow;
      }
      if (depth > kMaxYamlDepth) break;
    }
    if (depth > kMaxYamlDepth) {
      ThrowInputError(path, line_number, 0,
                      "nested more than " + std::to_string(kMaxYamlDepth) +
                          " levels deep (a problem file needs 2)");
    }
    start = stop + 1;
  }
}

}  // namespace

const char* ToString(IntegrationRule v) { return NameOf(kRules, v); }
const char* ToString(LossKind v) { return NameOf(kLosses, v); }
const char* ToString(ModelType v) { return NameOf(kModelTypes, v); }
const char* ToString(PenaltyKind v) { return NameOf(kPenalties, v); }
const char* ToString(LinearSolverKind v) { return NameOf(kLinearSolvers, v); }
const char* ToString(ConstraintForm v) { return NameOf(kConstraintForms, v); }
const char* ToString(Observations v) { return NameOf(kObservations, v); }
bool FromString(const std::string& s, ConstraintForm* v) {
  return ValueOf(kConstraintForms, s, v);
}
bool FromString(const std::string& s, Observations* v) {
  return ValueOf(kObservations, s, v);
}
bool FromString(const std::string& s, IntegrationRule* v) {
  return ValueOf(kRules, s, v);
}
bool FromString(const std::string& s, LossKind* v) {
  return ValueOf(kLosses, s, v);
}
bool FromString(const std::string& s, PenaltyKind* v) {
  return ValueOf(kPenalties, s, v);
}
bool FromString(const std::string& s, ModelType* v) {
  return ValueOf(kModelTypes, s, v);
}
bool FromString(const std::string& s, LinearSolverKind* v) {
  return ValueOf(kLinearSolvers, s, v);
}

ProblemSpec ParseProblem(const std::string& text, const std::string& path) {
  CheckYamlNesting(text, path);
  const YAML::Node root = LoadYamlDocument(text, path);
  const YamlReader in(path,
                      "a problem file must be a mapping of keys "
                      "(data:, method:, …)");
  ProblemSpec spec;
  spec.path = path;
  bool has_data = false, has_method = false;
  std::string output = "model.json";

  try {
    in.ForEachKey(
        root, "",
        {{"data",
          [&](const YAML::Node& n) {
            // One file, or a list of shard files (datasets/io/shards.h).
            if (n.IsSequence()) {
              if (n.size() == 0) in.Fail(n, "data", "must name a file");
              for (const YAML::Node& shard : n)
                spec.data_shards.push_back(in.Scalar(shard, "data"));
            } else {
              spec.data_shards = {in.Scalar(n, "data")};
            }
            for (const std::string& shard : spec.data_shards)
              if (shard.empty()) in.Fail(n, "data", "must name a file");
            has_data = true;
          }},
         {"columns",
          [&](const YAML::Node& n) {
            spec.columns = ParseColumnMapping(n, in, "columns");
          }},
         {"method",
          [&](const YAML::Node& n) {
            spec.method = in.Choice(n, "method", kMethodNames);
            has_method = true;
          }},
         {"projection",
          [&](const YAML::Node& n) {
            // A model file name: a learnt constraint's N(x) (method:
            // constraint), used as a known projection.
            const std::string text = in.Scalar(n, "projection");
            if (text.size() > 5 && text.substr(text.size() - 5) == ".json") {
              spec.projection = ProjectionMode::kKnown;
              spec.projection_model = text;
            } else {
              spec.projection = in.Choice(n, "projection", kProjectionNames);
            }
          }},
         {"observations",
          [&](const YAML::Node& n) {
            spec.observations = in.Choice(n, "observations", kObservations);
          }},
         {"constraint",
          [&](const YAML::Node& c) {
            in.ForEachKey(c, "constraint",
                          {{"form",
                            [&](const YAML::Node& n) {
                              spec.constraint.form = in.Choice(
                                  n, "constraint.form", kConstraintForms);
                            }},
                           {"rows",
                            [&](const YAML::Node& n) {
                              if (!in.IsAuto(n)) {
                                spec.constraint.rows =
                                    in.Integer(n, "constraint.rows", 1,
                                               "a count >= 1 or auto");
                              }
                            }},
                           {"starts", [&](const YAML::Node& n) {
                              spec.constraint.starts = in.Integer(
                                  n, "constraint.starts", 1, "an integer >= 1");
                            }}});
          }},
         {"integration",
          [&](const YAML::Node& n) {
            spec.integration = in.Choice(n, "integration", kRules);
          }},
         {"tolerance",
          [&](const YAML::Node& n) {
            spec.tolerance =
                in.Number(n, "tolerance", 0.0, false, "a number >= 0");
          }},
         {"reconstructed",
          [&](const YAML::Node& n) {
            spec.reconstructed = in.Scalar(n, "reconstructed");
            if (spec.reconstructed.empty()) {
              in.Fail(n, "reconstructed", "must name a file");
            }
          }},
         {"output",
          [&](const YAML::Node& n) {
            output = in.Scalar(n, "output");
            if (output.empty()) in.Fail(n, "output", "must name a file");
          }},
         {"seed",
          [&](const YAML::Node& n) {
            spec.seed = static_cast<unsigned>(
                in.Integer(n, "seed", 0, "an integer >= 0"));
          }},
         {"robot",
          [&](const YAML::Node& robot) {
            in.ForEachKey(robot, "robot",
                          {{"urdf",
                            [&](const YAML::Node& n) {
                              spec.robot.urdf = in.Scalar(n, "robot.urdf");
                              if (spec.robot.urdf.empty()) {
                                in.Fail(n, "robot.urdf",
                                        "must name a URDF file");
                              }
                            }},
                           {"base",
                            [&](const YAML::Node& n) {
                              spec.robot.base = in.Scalar(n, "robot.base");
                            }},
                           {"tip",
                            [&](const YAML::Node& n) {
                              spec.robot.tip = in.Scalar(n, "robot.tip");
                            }},
                           {"weight", [&](const YAML::Node& n) {
                              spec.robot_weight = ParseRobotWeighting(n, in);
                            }}});
            if (spec.robot.urdf.empty()) {
              in.Fail(robot, "robot", "needs 'urdf: FILE'");
            }
          }},
         {"constraints",
          [&](const YAML::Node& n) {
            if (!n.IsSequence() || n.size() == 0) {
              in.Fail(n, "constraints",
                      "must be a list of constraint names, e.g. [hand, none]");
            }
            for (const auto& item : n) {
              spec.constraints.push_back(in.Scalar(item, "constraints"));
            }
          }},
         {"model",
          [&](const YAML::Node& model) {
            in.ForEachKey(
                model, "model",
                {{"type",
                  [&](const YAML::Node& n) {
                    spec.model.type = in.Choice(n, "model.type", kModelTypes);
                  }},
                 {"centres",
                  [&](const YAML::Node& n) {
                    if (!in.IsAuto(n)) {
                      spec.model.centres = in.Integer(n, "model.centres", 1,
                                                      "a count >= 1 or auto");
                    }
                  }},
                 {"width",
                  [&](const YAML::Node& n) {
                    if (!in.IsAuto(n)) {
                      // 1/σ² and σ² must both be finite and non-zero.
                      const double width = in.Number(
                          n, "model.width", 0.0, true, "a length > 0 or auto");
                      if (width < 1e-150 || width > 1e150) {
                        in.Fail(n, "model.width",
                                "must be between 1e-150 and 1e150 (or auto), "
                                "not '" +
                                    n.Scalar() + "'");
                      }
                      spec.model.width = width;
                    }
                  }},
                 {"regularization",
                  [&](const YAML::Node& n) {
                    if (!in.IsAuto(n)) {
                      spec.model.regularization =
                          in.Number(n, "model.regularization", 0.0, false,
                                    "a weight >= 0 or auto");
                    }
                  }},
                 {"penalty", [&](const YAML::Node& n) {
                    spec.model.penalty =
                        in.Choice(n, "model.penalty", kPenalties);
                  }}});
          }},
         {"solver", [&](const YAML::Node& solver) {
            in.ForEachKey(
                solver, "solver",
                {{"loss",
                  [&](const YAML::Node& n) {
                    spec.solver.loss = in.Choice(n, "solver.loss", kLosses);
                  }},
                 {"loss_scale",
                  [&](const YAML::Node& n) {
                    spec.solver.loss_scale = in.Number(
                        n, "solver.loss_scale", 0.0, true, "a number > 0");
                  }},
                 {"max_iterations",
                  [&](const YAML::Node& n) {
                    spec.solver.max_iterations = in.Integer(
                        n, "solver.max_iterations", 1, "an integer >= 1");
                  }},
                 {"threads",
                  [&](const YAML::Node& n) {
                    spec.solver.threads =
                        in.Integer(n, "solver.threads", 0, "an integer >= 0");
                    // More threads than any machine has would fail to start.
                    if (spec.solver.threads > 1024) {
                      in.Fail(n, "solver.threads",
                              "must be at most 1024, not '" + n.Scalar() + "'");
                    }
                  }},
                 {"linear_solver", [&](const YAML::Node& n) {
                    spec.solver.linear_solver =
                        in.Choice(n, "solver.linear_solver", kLinearSolvers);
                  }}});
          }}});
  } catch (const YAML::Exception& e) {
    ThrowInputError(path, e.mark.line >= 0 ? e.mark.line + 1 : 0,
                    e.mark.column >= 0 ? e.mark.column + 1 : 0,
                    "not a valid problem file: " + e.msg);
  }
  if (!has_data) ThrowInputError(path, "the required key 'data' is missing");
  if (!has_method)
    ThrowInputError(path, "the required key 'method' is missing");
  if (spec.projection == ProjectionMode::kRobot) {
    if (spec.robot.empty()) {
      ThrowInputError(path, "'projection: robot' needs 'robot: {urdf: FILE}'");
    }
    if (spec.constraints.empty()) {
      ThrowInputError(path,
                      "'projection: robot' needs 'constraints: [...]' (what "
                      "the data's constraint column indexes)");
    }
    if (spec.method == Method::kEuclid && !spec.robot_weight.orthogonal()) {
      ThrowInputError(path,
                      "'method: euclid' needs an orthogonal projection "
                      "(robot.weight: identity), not robot.weight: " +
                          std::string(RobotWeightingName(spec.robot_weight)));
    }
  }
  spec.robot.urdf = ResolveRelativeTo(path, spec.robot.urdf);
  for (std::string& shard : spec.data_shards)
    shard = ResolveRelativeTo(path, shard);
  spec.data_shards = ExpandShardPatterns(path, spec.data_shards);
  spec.data = spec.data_shards.front();
  spec.reconstructed = ResolveRelativeTo(path, spec.reconstructed);
  spec.projection_model = ResolveRelativeTo(path, spec.projection_model);
  spec.output = ResolveRelativeTo(path, output);
  return spec;
}

std::vector<std::string> DataFiles(const ProblemSpec& spec) {
  if (spec.data_shards.empty()) return {spec.data};
  return spec.data_shards;
}

ProblemSpec ReadProblemFile(const std::string& path) {
  return ParseProblem(ReadWholeTextFile(path, size_t{16} << 20), path);
}

}  // namespace nullspace
