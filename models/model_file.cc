#include "models/model_file.h"

#include "base/atomic_file.h"
#include "base/error.h"
#include "models/json_fields.h"
#include "models/local_linear_policy.h"
#include "models/rbf_policy.h"
#include "models/rbf_potential.h"

namespace nullspace {

std::unique_ptr<PolicyModel> PolicyModelFromJson(const nlohmann::json& json,
                                                 const std::string& path) {
  const std::string type = JsonString(json, "type", path);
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

nlohmann::json ModelFileToJson(const ModelFile& file) {
  return {{"format", kModelFormat},
          {"version", kModelVersion},
          {"method", file.method},
          {"dim", file.dim()},
          {"projection", file.projection},
          {"hyperparameters", file.hyperparameters},
          {"training", file.training},
          {"model", file.model->ToJson()}};
}

ModelFile ModelFileFromJson(const nlohmann::json& json,
                            const std::string& path) {
  if (!json.is_object()) ThrowInputError(path, "a model file is a JSON object");
  const auto format = json.find("format");
  if (format == json.end() || !format->is_string() ||
      format->get<std::string>() != kModelFormat) {
    ThrowInputError(path, std::string("not a model file: \"format\" must be \"") +
                              kModelFormat + "\"");
  }
  const int64_t version = JsonInteger(json, "version", path);
  if (version < 1 || version > kModelVersion) {
    ThrowInputError(path, "model file version " + std::to_string(version) +
                              " is not supported (this build reads 1…" +
                              std::to_string(kModelVersion) + ")");
  }
  ModelFile file;
  file.method = JsonString(json, "method", path);
  if (file.method != "potential" && file.method != "integrate" &&
      file.method != "policy" && file.method != "euclid") {
    ThrowInputError(path, "unknown method '" + file.method + "'");
  }
  const int64_t dim = JsonInteger(json, "dim", path);
  if (json.contains("projection")) {
    file.projection = JsonString(json, "projection", path);
  }
  if (json.contains("hyperparameters")) file.hyperparameters = json["hyperparameters"];
  if (json.contains("training")) file.training = json["training"];
  file.model = PolicyModelFromJson(JsonField(json, "model", path), path);
  if (file.model->dim() != dim) {
    ThrowInputError(path, "field 'dim' is " + std::to_string(dim) +
                              " but the model has dimension " +
                              std::to_string(file.model->dim()));
  }
  return file;
}

void WriteModelFile(const std::string& path, const ModelFile& file) {
  WriteFileAtomically(path, ModelFileToJson(file).dump(1) + "\n");
}

ModelFile ParseModelFile(const std::string& text, const std::string& path) {
  nlohmann::json json;
  try {
    json = nlohmann::json::parse(text);
  } catch (const nlohmann::json::parse_error& e) {
    ThrowInputError(path, std::string("not valid JSON: ") + e.what());
  }
  return ModelFileFromJson(json, path);
}

ModelFile ReadModelFile(const std::string& path) {
  return ParseModelFile(ReadWholeFile(path, size_t{2} << 30), path);
}

}  // namespace nullspace
