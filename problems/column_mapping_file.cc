#include "problems/column_mapping_file.h"

#include <cmath>
#include <set>

#include <nullspace/base/error.h>

namespace nullspace::internal {
namespace {

MappingOrigin OriginOf(const YAML::Node& node, const YamlReader& in,
                       const std::string& key) {
  const YAML::Mark mark = node.Mark();
  return {in.path(), mark.line >= 0 ? mark.line + 1 : 0,
          mark.column >= 0 ? mark.column + 1 : 0, key};
}

std::string NonEmpty(const YAML::Node& node, const YamlReader& in,
                     const std::string& key) {
  const std::string text = in.Scalar(node, key);
  if (text.empty()) in.Fail(node, key, "must name a column");
  return text;
}

// x, u, a, N: a list of names, a prefix, or (u only) `derivative`.
VectorColumns ParseVector(const YAML::Node& node, const YamlReader& in,
                          const std::string& key, bool derivative_allowed) {
  VectorColumns v;
  v.origin = OriginOf(node, in, key);
  if (node.IsSequence()) {
    if (node.size() == 0) in.Fail(node, key, "must list at least one column");
    std::set<std::string> seen;
    for (const YAML::Node& item : node) {
      const std::string name = NonEmpty(item, in, key);
      if (!seen.insert(name).second) {
        in.Fail(item, key, "lists '" + name + "' twice");
      }
      v.names.push_back(name);
    }
    v.kind = VectorColumns::Kind::kNames;
    return v;
  }
  const std::string text = NonEmpty(node, in, key);
  if (derivative_allowed && text == "derivative") {
    v.kind = VectorColumns::Kind::kDerivative;
  } else {
    v.kind = VectorColumns::Kind::kPrefix;
    v.prefix = text;
  }
  return v;
}

}  // namespace

ColumnMapping ParseColumnMapping(const YAML::Node& node, const YamlReader& in,
                                 const std::string& section) {
  ColumnMapping m;
  const std::string dot = section + ".";
  auto vector = [&](VectorColumns* v, const char* key, bool derivative) {
    return [&in, v, key, derivative, dot](const YAML::Node& n) {
      *v = ParseVector(n, in, dot + key, derivative);
    };
  };
  auto scalar = [&](ScalarColumn* s, const char* key) {
    return [&in, s, key, dot](const YAML::Node& n) {
      s->name = NonEmpty(n, in, dot + key);
      s->origin = OriginOf(n, in, dot + key);
    };
  };
  bool has_smooth = false;
  YAML::Node smooth_node;
  in.ForEachKey(
      node, section,
      {{"x", vector(&m.x, "x", false)},
       {"u", vector(&m.u, "u", true)},
       {"a", vector(&m.a, "a", false)},
       {"N", vector(&m.projection, "N", false)},
       {"t", scalar(&m.t, "t")},
       {"traj", scalar(&m.traj, "traj")},
       {"phi", scalar(&m.phi, "phi")},
       {"smooth",
        [&](const YAML::Node& n) {
          const std::string key = dot + "smooth";
          const std::string what =
              "an odd number of samples >= 1 (a window centred on each "
              "sample)";
          const int value = in.Integer(n, key, 1, 100001, what);
          if (value % 2 == 0) {
            in.Fail(n, key, "must be " + what + ", not '" + n.Scalar() + "'");
          }
          m.smooth = value;
          m.smooth_origin = OriginOf(n, in, key);
          has_smooth = true;
          smooth_node = n;
        }},
       {"dt",
        [&](const YAML::Node& n) {
          const std::string key = dot + "dt";
          const double value = in.Number(n, key, 0.0, true, "a time step > 0");
          m.dt = value;
          m.dt_origin = OriginOf(n, in, key);
        }},
       {"demos", [&](const YAML::Node& n) {
          std::string group = NonEmpty(n, in, dot + "demos");
          while (!group.empty() && group.front() == '/') group.erase(0, 1);
          if (group.empty()) in.Fail(n, dot + "demos", "must name a group");
          m.demos = group;
        }}});
  if (has_smooth && !m.derivative()) {
    in.Fail(smooth_node, dot + "smooth",
            "applies only with 'u: derivative' (it averages the estimated "
            "velocities)");
  }
  return m;
}

ColumnMapping ParseColumnMappingText(const std::string& text,
                                     const std::string& origin) {
  YAML::Node node;
  try {
    node = YAML::Load(text);
  } catch (const YAML::Exception& e) {
    ThrowInputError(origin, "not valid YAML: " + e.msg);
  }
  const YamlReader in(origin, "must be a mapping such as '{x: q, u: dq}'");
  if (!node.IsMap())
    ThrowInputError(origin, "must be a mapping such as '{x: q, u: dq}'");
  try {
    return ParseColumnMapping(node, in, "columns");
  } catch (const YAML::Exception& e) {
    ThrowInputError(origin, "not a valid column mapping: " + e.msg);
  }
}

}  // namespace nullspace::internal
