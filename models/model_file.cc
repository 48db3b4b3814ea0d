#include "models/model_file.h"

#include <cmath>
#include <set>
#include <stdexcept>
#include <vector>

#include "models/json_fields.h"
#include <nullspace/base/atomic_file.h>
#include <nullspace/base/error.h>
#include <nullspace/models/local_linear_policy.h>
#include <nullspace/models/rbf_policy.h>
#include <nullspace/models/rbf_potential.h>

namespace nullspace {

using internal::JsonField;
using internal::JsonInteger;
using internal::JsonNumber;
using internal::JsonString;

namespace {

// Deepest nesting of arrays and objects accepted. A model file needs 4
// (file, model, centres, row); nlohmann::json copies and prints recursively,
// so a deeper file could overflow the stack.
constexpr int kMaxJsonDepth = 128;
// Most values (numbers, strings, containers…) accepted: about 16 bytes of
// memory each once parsed, so at most ~1 GB however the file is written.
constexpr int64_t kMaxJsonValues = 50000000;
// Largest model file read.
constexpr size_t kMaxModelFileBytes = size_t{1} << 30;
// Largest state dimension (as for data sets).
constexpr int64_t kMaxDim = 100000;

// Checks nesting depth and size before parsing: the JSON grammar makes this
// exact outside strings.
void CheckJsonShape(const std::string& text, const std::string& path) {
  int depth = 0;
  int64_t values = 1;
  int64_t line = 1;
  bool in_string = false;
  for (size_t i = 0; i < text.size(); ++i) {
    const char c = text[i];
    if (c == '\n') ++line;
    if (in_string) {
      if (c == '\\') {
        ++i;
      } else if (c == '"') {
        in_string = false;
      }
      continue;
    }
    switch (c) {
      case '"':
        in_string = true;
        break;
      case '[':
      case '{':
        if (++depth > kMaxJsonDepth) {
          ThrowInputError(path, line, 0,
                          "JSON nested more than " +
                              std::to_string(kMaxJsonDepth) +
                              " levels deep (a model file needs 4)");
        }
        ++values;
        break;
      case ']':
      case '}':
        if (depth > 0) --depth;
        break;
      case ',':
        if (++values > kMaxJsonValues) {
          ThrowInputError(path, line, 0,
                          "more than " + std::to_string(kMaxJsonValues) +
                              " values: the model is too large to read");
        }
        break;
      default:
        break;
    }
  }
}

// The Gaussian width as GaussianRbf requires it (σ > 0 with 1/σ² finite),
// so that no model file can reach its precondition.
void CheckWidth(const nlohmann::json& json, const std::string& path) {
  const double width = JsonNumber(json, "width", path);
  if (!(width > 0.0) || !std::isfinite(1.0 / (width * width))) {
    ThrowInputError(path,
                    "field 'width' must be > 0 with a finite "
                    "1/width² (about 1e-154 or more), not " +
                        JsonField(json, "width", path).dump());
  }
}

// The first non-finite number in `json` (JSON cannot store NaN or inf:
// nlohmann would write null, and the file would not read back); returns
// false when there is none. `where` gets its location, e.g. "model.weights".
bool FindNonFinite(const nlohmann::json& json, const std::string& at,
                   std::string* where) {
  if (json.is_number_float() && !std::isfinite(json.get<double>())) {
    *where = at;
    return true;
  }
  if (json.is_object()) {
    for (const auto& [key, value] : json.items()) {
      if (FindNonFinite(value, at.empty() ? key : at + "." + key, where)) {
        return true;
      }
    }
  } else if (json.is_array()) {
    for (const auto& value : json) {
      if (FindNonFinite(value, at, where)) return true;
    }
  }
  return false;
}

}  // namespace

std::unique_ptr<PolicyModel> PolicyModelFromJson(const nlohmann::json& json,
                                                 const std::string& path) {
  const std::string type = JsonString(json, "type", path);
  if (type == "rbf_potential" || type == "rbf_policy") CheckWidth(json, path);
  if (type == "rbf_potential") {
    return std::make_unique<RbfPotential>(RbfPotential::FromJson(json, path));
  }
  if (type == "rbf_policy") {
    return std::make_unique<RbfPolicy>(RbfPolicy::FromJson(json, path));
  }
  if (type == "local_linear_policy") {
    return std::make_unique<LocalLinearPolicy>(
        LocalLinearPolicy::FromJson(json, path));
  }
  ThrowInputError(path, "unknown model type '" + type + "'");
}

nlohmann::json PolicyModelToJson(const PolicyModel& model) {
  if (const auto* m = dynamic_cast<const RbfPotential*>(&model)) {
    return m->ToJson();
  }
  if (const auto* m = dynamic_cast<const RbfPolicy*>(&model)) {
    return m->ToJson();
  }
  if (const auto* m = dynamic_cast<const LocalLinearPolicy*>(&model)) {
    return m->ToJson();
  }
  throw std::invalid_argument("PolicyModelToJson: no model-file form for '" +
                              model.type() + "'");
}

std::string ProjectionText(const ModelFile& file) {
  return file.projection_source.empty() ? ToString(file.projection)
                                        : file.projection_source;
}

nlohmann::json ModelFileToJson(const ModelFile& file) {
  return {{"format", kModelFormat},
          {"version", kModelVersion},
          {"method", ToString(file.method)},
          {"dim", file.dim()},
          {"projection", ProjectionText(file)},
          {"hyperparameters", file.hyperparameters},
          {"training", file.training},
          {"model", file.constraint ? file.constraint->ToJson()
                                    : PolicyModelToJson(*file.model)}};
}

ModelFile ModelFileFromJson(const nlohmann::json& json,
                            const std::string& path) {
  if (!json.is_object()) ThrowInputError(path, "a model file is a JSON object");
  const auto format = json.find("format");
  if (format == json.end() || !format->is_string() ||
      format->get<std::string>() != kModelFormat) {
    ThrowInputError(path,
                    std::string("not a model file: \"format\" must be \"") +
                        kModelFormat + "\"");
  }
  const int64_t version = JsonInteger(json, "version", path);
  if (version < 1 || version > kModelVersion) {
    ThrowInputError(path, "model file version " + std::to_string(version) +
                              " is not supported (this build reads 1…" +
                              std::to_string(kModelVersion) + ")");
  }
  ModelFile file;
  const std::string method = JsonString(json, "method", path);
  if (!FromString(method, &file.method)) {
    ThrowInputError(path, "unknown method '" + method + "'");
  }
  const int64_t dim = JsonInteger(json, "dim", path);
  if (dim < 1 || dim > kMaxDim) {
    ThrowInputError(path, "field 'dim' must be between 1 and " +
                              std::to_string(kMaxDim) + ", not " +
                              std::to_string(dim));
  }
  if (json.contains("projection")) {
    const std::string projection = JsonString(json, "projection", path);
    if (!FromString(projection, &file.projection)) {
      file.projection = ProjectionMode::kKnown;  // a learnt N's source
      file.projection_source = projection;
    }
  }
  if (json.contains("hyperparameters"))
    file.hyperparameters = json["hyperparameters"];
  if (json.contains("training")) file.training = json["training"];
  if (file.method == Method::kConstraint) {
    file.constraint = std::make_shared<const ConstraintModel>(
        ConstraintModel::FromJson(JsonField(json, "model", path), path));
  } else {
    file.model = PolicyModelFromJson(JsonField(json, "model", path), path);
  }
  if (file.dim() != dim) {
    ThrowInputError(path, "field 'dim' is " + std::to_string(dim) +
                              " but the model has dimension " +
                              std::to_string(file.dim()));
  }
  return file;
}

void WriteModelFile(const std::string& path, const ModelFile& file) {
  AtomicFile out(path);
  WriteModelFile(&out, file);
  out.Commit();
}

void WriteModelFile(AtomicFile* out, const ModelFile& file) {
  const std::string& path = out->path();
  const nlohmann::json json = ModelFileToJson(file);
  std::string where;
  if (FindNonFinite(json, "", &where)) {
    ThrowInputError(path,
                    "not written: the learnt model has a non-finite "
                    "value (NaN or inf) in '" +
                        where +
                        "'; the data or the hyper-parameters (width, "
                        "regularization) are degenerate");
  }
  out->stream() << json.dump(1) << "\n";
}

ModelFile ParseModelFile(const std::string& text, const std::string& path) {
  CheckJsonShape(text, path);
  nlohmann::json json;
  // The keys seen in each object being parsed, innermost last.
  std::vector<std::set<std::string>> keys;
  const auto reject_duplicate_keys =
      [&](int, nlohmann::json::parse_event_t event, nlohmann::json& parsed) {
        using Event = nlohmann::json::parse_event_t;
        if (event == Event::object_start) {
          keys.emplace_back();
        } else if (event == Event::object_end) {
          if (!keys.empty()) keys.pop_back();
        } else if (event == Event::key && !keys.empty()) {
          const std::string& key = parsed.get_ref<const std::string&>();
          if (!keys.back().insert(key).second) {
            ThrowInputError(path, "not a valid model file: the key '" + key +
                                      "' appears twice in one object");
          }
        }
        return true;
      };
  try {
    json = nlohmann::json::parse(text, reject_duplicate_keys);
  } catch (const nlohmann::json::exception& e) {
    // parse_error, and out_of_range for numbers beyond a double.
    ThrowInputError(path, std::string("not valid JSON: ") + e.what());
  }
  try {
    return ModelFileFromJson(json, path);
  } catch (const nlohmann::json::exception& e) {
    ThrowInputError(path, std::string("not a valid model file: ") + e.what());
  }
}

ModelFile ReadModelFile(const std::string& path) {
  return ParseModelFile(ReadWholeTextFile(path, kMaxModelFileBytes), path);
}

}  // namespace nullspace
