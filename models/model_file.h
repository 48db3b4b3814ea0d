// Model files: a self-describing JSON object written by `solve` and read by
// `predict`, `evaluate` and the C++ library:
//
//   { "format": "nullspace-model", "version": 1, "method": "potential",
//     "dim": 3, "projection": "known",
//     "hyperparameters": { "centres": 120, "width": 0.4, ... },
//     "training": { ... what solve reported ... },
//     "model": { "type": "rbf_potential", ... } }
//
// `ReadModelFile` checks every field and throws InputError naming the file.
#ifndef NULLSPACE_MODELS_MODEL_FILE_H_
#define NULLSPACE_MODELS_MODEL_FILE_H_

#include <memory>
#include <nlohmann/json.hpp>
#include <string>

#include <nullspace/models/constraint_model.h>
#include <nullspace/models/method.h>
#include <nullspace/models/policy_model.h>

namespace nullspace {

class AtomicFile;

inline constexpr const char* kModelFormat = "nullspace-model";
inline constexpr int kModelVersion = 1;

struct ModelFile {
  Method method = Method::kPotential;
  // As used in training: kKnown, kUnknown or kRobot (a file without the
  // key reads as kUnknown).
  ProjectionMode projection = ProjectionMode::kUnknown;
  // A learnt N used as known (projection kKnown): where it came from,
  // "learnt from raw commands" or the constraint model file, written in
  // place of "known"; empty otherwise.
  std::string projection_source;
  // The learnt policy; for method component, v(x) = N(x)a(x) (an
  // rbf_policy predicting v); null for method constraint.
  std::shared_ptr<const PolicyModel> model;
  // method constraint only: the learnt constraint rows A(x).
  std::shared_ptr<const ConstraintModel> constraint;
  nlohmann::json hyperparameters = nlohmann::json::object();
  nlohmann::json training = nlohmann::json::object();

  int dim() const {
    return model ? model->dim() : (constraint ? constraint->dim() : 0);
  }
};

// The file's "projection" text: projection_source when set, else the mode.
std::string ProjectionText(const ModelFile& file);

// A model's "model" object (including "type") and back. FromJson throws
// InputError naming `path` on any missing, mistyped or inconsistent field.
nlohmann::json PolicyModelToJson(const PolicyModel& model);
std::unique_ptr<PolicyModel> PolicyModelFromJson(const nlohmann::json& json,
                                                 const std::string& path);

nlohmann::json ModelFileToJson(const ModelFile& file);
ModelFile ModelFileFromJson(const nlohmann::json& json,
                            const std::string& path);

// Writes atomically (temporary file, fsync, rename).
void WriteModelFile(const std::string& path, const ModelFile& file);
// The same into `out` (of an OutputSet), which the caller commits.
void WriteModelFile(AtomicFile* out, const ModelFile& file);
ModelFile ReadModelFile(const std::string& path);
// Parses model-file text; `path` names it in errors. A key that appears twice
// in one object is an error (as in YAML files), not "the last one wins".
ModelFile ParseModelFile(const std::string& text, const std::string& path);

}  // namespace nullspace

#endif  // NULLSPACE_MODELS_MODEL_FILE_H_
