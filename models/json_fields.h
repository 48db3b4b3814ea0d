// Checked reading of model-file fields: every accessor throws InputError
// naming the file and the field when it is missing, of the wrong type, of the
// wrong shape or not finite.
#ifndef NULLSPACE_MODELS_JSON_FIELDS_H_
#define NULLSPACE_MODELS_JSON_FIELDS_H_

#include <nlohmann/json.hpp>
#include <string>

#include <nullspace/base/matrix.h>

namespace nullspace::internal {

const nlohmann::json& JsonField(const nlohmann::json& object,
                                const std::string& key,
                                const std::string& path);
double JsonNumber(const nlohmann::json& object, const std::string& key,
                  const std::string& path);
int64_t JsonInteger(const nlohmann::json& object, const std::string& key,
                    const std::string& path);
std::string JsonString(const nlohmann::json& object, const std::string& key,
                       const std::string& path);
// A matrix stored as an array of rows; `rows` / `cols` of -1 accept any.
RowMatrix JsonMatrix(const nlohmann::json& object, const std::string& key,
                     int64_t rows, int64_t cols, const std::string& path);
// A vector stored as an array of numbers; `size` -1 accepts any.
VectorXd JsonVector(const nlohmann::json& object, const std::string& key,
                    int64_t size, const std::string& path);

nlohmann::json MatrixToJson(const RowMatrix& m);
// A diagnostic number for a model file's "training": the value, or null when
// it is not finite (e.g. a cost that overflowed), so that the model file
// stays valid JSON with finite numbers.
nlohmann::json FiniteOrNull(double value);
nlohmann::json VectorToJson(const VectorXd& v);

}  // namespace nullspace::internal

#endif  // NULLSPACE_MODELS_JSON_FIELDS_H_
