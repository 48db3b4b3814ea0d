#include "base/yaml_reader.h"

#include <yaml-cpp/eventhandler.h>
#include <yaml-cpp/parser.h>

#include <cmath>
#include <set>
#include <sstream>
#include <vector>

#include <nullspace/base/error.h>

namespace nullspace::internal {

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

namespace {

// The whole of `text` as a finite double; false for anything else.
bool ParseFinite(const std::string& text, double* value) {
  if (text.empty()) return false;
  size_t used = 0;
  try {
    *value = std::stod(text, &used);
  } catch (...) {
    return false;
  }
  return used == text.size() && std::isfinite(*value);
}

// The whole of `text` as a long long; false for anything else.
bool ParseInteger(const std::string& text, long long* value) {
  if (text.empty()) return false;
  size_t used = 0;
  try {
    *value = std::stoll(text, &used);
  } catch (...) {
    return false;
  }
  return used == text.size();
}

}  // namespace

double YamlReader::Number(const YAML::Node& node,
                          const std::string& key) const {
  const std::string text = Scalar(node, key);
  double value = 0.0;
  if (!ParseFinite(text, &value)) {
    Fail(node, key, "must be a finite number, not '" + text + "'");
  }
  return value;
}

double YamlReader::Number(const YAML::Node& node, const std::string& key,
                          double minimum, bool exclusive,
                          const std::string& what) const {
  const std::string text = Scalar(node, key);
  double value = 0.0;
  if (!ParseFinite(text, &value) ||
      (exclusive ? value <= minimum : value < minimum)) {
    Fail(node, key, "must be " + what + ", not '" + text + "'");
  }
  return value;
}

double YamlReader::NonNegative(const YAML::Node& node,
                               const std::string& key) const {
  const double value = Number(node, key);
  if (value < 0) Fail(node, key, "must be ≥ 0");
  return value;
}

double YamlReader::Positive(const YAML::Node& node,
                            const std::string& key) const {
  const double value = Number(node, key);
  if (value <= 0) Fail(node, key, "must be > 0");
  return value;
}

int YamlReader::Integer(const YAML::Node& node, const std::string& key,
                        int minimum, int maximum,
                        const std::string& what) const {
  const std::string text = Scalar(node, key);
  long long value = 0;
  if (!ParseInteger(text, &value) || value < minimum || value > maximum) {
    Fail(node, key, "must be " + what + ", not '" + text + "'");
  }
  return static_cast<int>(value);
}

int YamlReader::Integer(const YAML::Node& node, const std::string& key,
                        int minimum, int maximum) const {
  return Integer(node, key, minimum, maximum,
                 "an integer from " + std::to_string(minimum) + " to " +
                     std::to_string(maximum));
}

int YamlReader::Integer(const YAML::Node& node, const std::string& key,
                        int minimum, const std::string& what) const {
  return Integer(node, key, minimum, 1000000000, what);
}

uint64_t YamlReader::Unsigned(const YAML::Node& node,
                              const std::string& key) const {
  const std::string text = Scalar(node, key);
  size_t used = 0;
  unsigned long long value = 0;
  bool ok = !text.empty() && text[0] != '-';
  try {
    if (ok) value = std::stoull(text, &used);
  } catch (...) {
    ok = false;
  }
  if (!ok || used != text.size()) {
    Fail(node, key, "must be an integer ≥ 0, not '" + text + "'");
  }
  return value;
}

bool YamlReader::Bool(const YAML::Node& node, const std::string& key) const {
  const std::string text = Scalar(node, key);
  if (text == "true" || text == "yes" || text == "on") return true;
  if (text == "false" || text == "no" || text == "off") return false;
  Fail(node, key, "must be true or false, not '" + text + "'");
}

Eigen::VectorXd YamlReader::Vector(const YAML::Node& node,
                                   const std::string& key) const {
  if (!node.IsSequence() || node.size() == 0) {
    Fail(node, key, "must be a list of numbers, e.g. [0.5, 0.5, 0.5]");
  }
  Eigen::VectorXd v(static_cast<int>(node.size()));
  for (size_t i = 0; i < node.size(); ++i) {
    v[static_cast<int>(i)] = Number(node[i], key);
  }
  return v;
}

Eigen::MatrixXd YamlReader::Matrix(const YAML::Node& node,
                                   const std::string& key) const {
  if (!node.IsSequence() || node.size() == 0 || !node[0].IsSequence()) {
    Fail(node, key, "must be a list of rows, e.g. [[1, 0], [0, 1]]");
  }
  const int rows = static_cast<int>(node.size());
  const int cols = static_cast<int>(node[0].size());
  Eigen::MatrixXd m(rows, cols);
  for (int r = 0; r < rows; ++r) {
    const Eigen::VectorXd row = Vector(node[r], key);
    if (row.size() != cols) Fail(node[r], key, "has rows of unequal length");
    m.row(r) = row.transpose();
  }
  return m;
}

std::vector<std::string> YamlReader::Names(const YAML::Node& node,
                                           const std::string& key) const {
  if (!node.IsSequence() || node.size() == 0) {
    Fail(node, key, "must be a list of names, e.g. [hand, wrist, none]");
  }
  std::vector<std::string> names;
  for (const auto& item : node) names.push_back(Scalar(item, key));
  return names;
}

namespace {

// Records, for each document the parser reads, where it starts and whether it
// holds anything but a null.
class DocumentOutline : public YAML::EventHandler {
 public:
  struct Document {
    YAML::Mark start;  // of the document, then of its first content
    bool has_content = false;
  };
  std::vector<Document> documents;

  void OnDocumentStart(const YAML::Mark& mark) override {
    documents.push_back({mark, false});
  }
  void OnDocumentEnd() override {}
  void OnNull(const YAML::Mark&, YAML::anchor_t) override {}
  void OnAlias(const YAML::Mark& mark, YAML::anchor_t) override {
    Content(mark);
  }
  void OnScalar(const YAML::Mark& mark, const std::string&, YAML::anchor_t,
                const std::string&) override {
    Content(mark);
  }
  void OnSequenceStart(const YAML::Mark& mark, const std::string&,
                       YAML::anchor_t, YAML::EmitterStyle::value) override {
    Content(mark);
  }
  void OnSequenceEnd() override {}
  void OnMapStart(const YAML::Mark& mark, const std::string&, YAML::anchor_t,
                  YAML::EmitterStyle::value) override {
    Content(mark);
  }
  void OnMapEnd() override {}

 private:
  void Content(const YAML::Mark& mark) {
    if (documents.empty() || documents.back().has_content) return;
    documents.back().start = mark;
    documents.back().has_content = true;
  }
};

// More documents than any real file holds: yaml-cpp 0.7 reads an empty
// document forever, without consuming anything, when a stray flow indicator
// (',' or ']') stands at the top level, so YAML::LoadAll never returns there.
constexpr size_t kMaxDocuments = 64;

void ThrowAt(const std::string& path, const YAML::Mark& mark, int column,
             const std::string& message) {
  ThrowInputError(path, mark.line >= 0 ? mark.line + 1 : 0, column, message);
}

}  // namespace

YAML::Node LoadYamlDocument(const std::string& text, const std::string& path) {
  YAML::Node first;
  DocumentOutline outline;
  try {
    first = YAML::Load(text);
    std::istringstream stream(text);
    YAML::Parser parser(stream);
    while (outline.documents.size() <= kMaxDocuments &&
           parser.HandleNextDocument(outline)) {
    }
  } catch (const YAML::Exception& e) {
    ThrowAt(path, e.mark, e.mark.column >= 0 ? e.mark.column + 1 : 0,
            "not valid YAML: " + e.msg);
  }
  if (outline.documents.size() > kMaxDocuments) {
    ThrowAt(path, outline.documents.front().start, 0,
            "not valid YAML: the parser cannot read past this line "
            "(a stray ',', ']' or '}'?)");
  }
  // An empty document after a trailing "---" holds nothing to ignore.
  for (size_t i = 1; i < outline.documents.size(); ++i) {
    if (!outline.documents[i].has_content) continue;
    ThrowAt(path, outline.documents[i].start, 0,
            "not valid here: a second YAML document (after '---'); "
            "a file holds one");
  }
  return first;
}

std::string ResolveRelativeTo(const std::string& file,
                              const std::string& path) {
  if (path.empty() || path.front() == '/' || path == "-") return path;
  const size_t slash = file.rfind('/');
  if (slash == std::string::npos) return path;
  return file.substr(0, slash + 1) + path;
}

}  // namespace nullspace::internal
