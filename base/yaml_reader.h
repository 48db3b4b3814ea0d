// Checked, typed reading of YAML files whose keys are all known in advance
// (problem files, generate specs, column mappings): every error names
// "file:line:column" and the full key ("model.width"), unknown and repeated
// keys are errors, and every typed getter fails the same way:
//
//   file:LINE:COLUMN: 'key' must be WHAT, not 'TEXT'
//
//   YamlReader in(path, "a problem file must be a mapping of keys (data:, …)");
//   in.ForEachKey(root, "", {{"tolerance", [&](const YAML::Node& n) {
//     spec.tolerance = in.Number(n, "tolerance", 0.0, false, "a number >= 0");
//   }}});
#ifndef NULLSPACE_BASE_YAML_READER_H_
#define NULLSPACE_BASE_YAML_READER_H_

#include <yaml-cpp/yaml.h>

#include <Eigen/Core>
#include <cstdint>
#include <functional>
#include <map>
#include <string>
#include <vector>

#include "base/enum_names.h"

namespace nullspace::internal {

class YamlReader {
 public:
  using Handlers =
      std::map<std::string, std::function<void(const YAML::Node&)>>;

  // `root_message` is the error when the document is not a mapping.
  YamlReader(std::string path, std::string root_message)
      : path_(std::move(path)), root_message_(std::move(root_message)) {}

  // Throws InputError "path:line:column: 'key' message".
  [[noreturn]] void Fail(const YAML::Node& node, const std::string& key,
                         const std::string& message) const;

  // The node's scalar text; a list or mapping is an error.
  std::string Scalar(const YAML::Node& node, const std::string& key) const;

  // Calls handlers[key] for every key of the mapping `node` (section "" for
  // the document itself); unknown, repeated and empty keys are errors.
  void ForEachKey(const YAML::Node& node, const std::string& section,
                  const Handlers& handlers) const;

  // Typed scalars; each fails with "must be WHAT, not 'TEXT'" unless noted.
  // "auto" (the keyword of keys with a searched default).
  bool IsAuto(const YAML::Node& node) const {
    return node.IsScalar() && node.Scalar() == "auto";
  }
  // A finite number (WHAT = "a finite number").
  double Number(const YAML::Node& node, const std::string& key) const;
  // A finite number > minimum (`exclusive`) or >= minimum.
  double Number(const YAML::Node& node, const std::string& key, double minimum,
                bool exclusive, const std::string& what) const;
  // A finite number, then "must be ≥ 0" / "must be > 0".
  double NonNegative(const YAML::Node& node, const std::string& key) const;
  double Positive(const YAML::Node& node, const std::string& key) const;
  // An integer from minimum to maximum (WHAT defaults to "an integer from
  // MINIMUM to MAXIMUM"; without a maximum, up to 10⁹).
  int Integer(const YAML::Node& node, const std::string& key, int minimum,
              int maximum, const std::string& what) const;
  int Integer(const YAML::Node& node, const std::string& key, int minimum,
              int maximum) const;
  int Integer(const YAML::Node& node, const std::string& key, int minimum,
              const std::string& what) const;
  // An integer ≥ 0 of up to 64 bits (WHAT = "an integer ≥ 0").
  uint64_t Unsigned(const YAML::Node& node, const std::string& key) const;
  // true/yes/on or false/no/off (WHAT = "true or false").
  bool Bool(const YAML::Node& node, const std::string& key) const;
  // One of the table's names (WHAT = "'a', 'b' or 'c'").
  template <typename Enum, size_t N>
  Enum Choice(const YAML::Node& node, const std::string& key,
              const EnumName<Enum> (&table)[N]) const {
    const std::string text = Scalar(node, key);
    Enum value;
    if (!ValueOf(table, text, &value)) {
      Fail(node, key, "must be " + Choices(table) + ", not '" + text + "'");
    }
    return value;
  }

  // Lists: a non-empty list of finite numbers, of equal-length rows of
  // them, and of names.
  Eigen::VectorXd Vector(const YAML::Node& node, const std::string& key) const;
  Eigen::MatrixXd Matrix(const YAML::Node& node, const std::string& key) const;
  std::vector<std::string> Names(const YAML::Node& node,
                                 const std::string& key) const;

  const std::string& path() const { return path_; }

 private:
  std::string path_;
  std::string root_message_;
};

// Parses `text`, the whole of file `path`, as one YAML document: a syntax
// error or a second document (after "---") is an InputError
// "path:line:column: not valid YAML: …" (an empty document after a trailing
// "---" is allowed). An empty text is a null node.
YAML::Node LoadYamlDocument(const std::string& text, const std::string& path);

// `path` relative to the folder of `file` (absolute paths and "-", standard
// input or output, unchanged).
std::string ResolveRelativeTo(const std::string& file, const std::string& path);

}  // namespace nullspace::internal

#endif  // NULLSPACE_BASE_YAML_READER_H_
