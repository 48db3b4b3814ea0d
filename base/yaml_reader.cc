#include "base/yaml_reader.h"

#include <set>
#include <vector>

#include "base/error.h"

namespace nullspace {

void YamlReader::Fail(const YAML::Node& node, const std::string& key,
                      const std::string& message) const {
  const YAML::Mark mark = node.Mark();
  ThrowInputError(path_, mark.line >= 0 ? mark.line + 1 : 0,
                  mark.column >= 0 ? mark.column + 1 : 0,
                  "'" + key + "' " + message);
}

std::string YamlReader::Scalar(const YAML::Node& node,
                               const std::string& key) const {
  if (!node.IsScalar()) Fail(node, key, "must be a single value");
  return node.Scalar();
}

void YamlReader::ForEachKey(const YAML::Node& node, const std::string& section,
                            const Handlers& handlers) const {
  if (!node.IsMap()) {
    if (section.empty()) ThrowInputError(path_, root_message_);
    Fail(node, section, "must be a mapping of keys");
  }
  std::set<std::string> seen;
  for (const auto& entry : node) {
    if (!entry.first.IsScalar()) {
      Fail(entry.first, section.empty() ? "<key>" : section,
           "has a key that is not a plain name");
    }
    const std::string key = entry.first.Scalar();
    const std::string full = section.empty() ? key : section + "." + key;
    const auto handler = handlers.find(key);
    if (handler == handlers.end()) {
      std::string known;
      for (const auto& h : handlers) {
        known += (known.empty() ? "" : ", ") + h.first;
      }
      Fail(entry.first, full, "is not a known key (known here: " + known + ")");
    }
    if (!seen.insert(key).second) Fail(entry.first, full, "appears twice");
    if (entry.second.IsNull()) Fail(entry.first, full, "has no value");
    handler->second(entry.second);
  }
}

YAML::Node LoadYamlDocument(const std::string& text, const std::string& path) {
  std::vector<YAML::Node> documents;
  try {
    documents = YAML::LoadAll(text);
  } catch (const YAML::Exception& e) {
    ThrowInputError(path, e.mark.line >= 0 ? e.mark.line + 1 : 0,
                    e.mark.column >= 0 ? e.mark.column + 1 : 0,
                    "not valid YAML: " + e.msg);
  }
  // An empty document after a trailing "---" holds nothing to ignore.
  for (size_t i = 1; i < documents.size(); ++i) {
    if (documents[i].IsNull()) continue;
    const YAML::Mark mark = documents[i].Mark();
    ThrowInputError(path, mark.line >= 0 ? mark.line + 1 : 0, 0,
                    "not valid here: a second YAML document (after '---'); "
                    "a file holds one");
  }
  return documents.empty() ? YAML::Node() : documents.front();
}

std::string ResolveRelativeTo(const std::string& file,
                              const std::string& path) {
  if (path.empty() || path.front() == '/' || path == "-") return path;
  const size_t slash = file.rfind('/');
  if (slash == std::string::npos) return path;
  return file.substr(0, slash + 1) + path;
}

}  // namespace nullspace
