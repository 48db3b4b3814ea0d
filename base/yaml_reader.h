// Checked reading of YAML files whose keys are all known in advance
// (problem files, generate specs): every error names "file:line:column" and
// the full key ("model.width"), unknown and repeated keys are errors.
//
//   YamlReader in(path, "a problem file must be a mapping of keys (data:, …)");
//   in.ForEachKey(root, "", {{"data", [&](const YAML::Node& n) { ... }}});
#ifndef NULLSPACE_BASE_YAML_READER_H_
#define NULLSPACE_BASE_YAML_READER_H_

#include <yaml-cpp/yaml.h>

#include <functional>
#include <map>
#include <string>

namespace nullspace {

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

}  // namespace nullspace

#endif  // NULLSPACE_BASE_YAML_READER_H_
