#include "models/json_fields.h"

#include <cmath>
#include <cstdint>
#include <limits>

#include <nullspace/base/error.h>

namespace nullspace::internal {
namespace {

[[noreturn]] void Fail(const std::string& path, const std::string& key,
                       const std::string& message) {
  ThrowInputError(path, "field '" + key + "' " + message);
}

double FiniteNumber(const nlohmann::json& value, const std::string& key,
                    const std::string& path) {
  if (!value.is_number()) Fail(path, key, "must hold numbers");
  const double number = value.get<double>();
  if (!std::isfinite(number)) Fail(path, key, "must hold finite numbers");
  return number;
}

}  // namespace

const nlohmann::json& JsonField(const nlohmann::json& object,
                                const std::string& key,
                                const std::string& path) {
  if (!object.is_object()) Fail(path, key, "is not inside a JSON object");
  const auto it = object.find(key);
  if (it == object.end()) Fail(path, key, "is missing");
  return *it;
}

double JsonNumber(const nlohmann::json& object, const std::string& key,
                  const std::string& path) {
  return FiniteNumber(JsonField(object, key, path), key, path);
}

int64_t JsonInteger(const nlohmann::json& object, const std::string& key,
                    const std::string& path) {
  const nlohmann::json& value = JsonField(object, key, path);
  if (!value.is_number_integer()) Fail(path, key, "must be an integer");
  if (value.is_number_unsigned() &&
      value.get<uint64_t>() >
          static_cast<uint64_t>(std::numeric_limits<int64_t>::max())) {
    Fail(path, key, "is out of range");
  }
  return value.get<int64_t>();
}

std::string JsonString(const nlohmann::json& object, const std::string& key,
                       const std::string& path) {
  const nlohmann::json& value = JsonField(object, key, path);
  if (!value.is_string()) Fail(path, key, "must be a string");
  return value.get<std::string>();
}

RowMatrix JsonMatrix(const nlohmann::json& object, const std::string& key,
                     int64_t rows, int64_t cols, const std::string& path) {
  const nlohmann::json& value = JsonField(object, key, path);
  if (!value.is_array()) Fail(path, key, "must be an array of rows");
  const int64_t n = static_cast<int64_t>(value.size());
  if (rows >= 0 && n != rows) {
    Fail(path, key,
         "must have " + std::to_string(rows) + " rows, not " +
             std::to_string(n));
  }
  if (n == 0) Fail(path, key, "must not be empty");
  if (!value[0].is_array()) Fail(path, key, "must be an array of rows");
  const int64_t m = static_cast<int64_t>(value[0].size());
  if (cols >= 0 && m != cols) {
    Fail(path, key,
         "must have " + std::to_string(cols) + " columns, not " +
             std::to_string(m));
  }
  if (m == 0) Fail(path, key, "must not have empty rows");
  RowMatrix out(n, m);
  for (int64_t r = 0; r < n; ++r) {
    const nlohmann::json& row = value[static_cast<size_t>(r)];
    if (!row.is_array() || static_cast<int64_t>(row.size()) != m) {
      Fail(path, key,
           "row " + std::to_string(r + 1) + " must have " + std::to_string(m) +
               " numbers");
    }
    for (int64_t c = 0; c < m; ++c) {
      out(r, c) = FiniteNumber(row[static_cast<size_t>(c)], key, path);
    }
  }
  return out;
}

VectorXd JsonVector(const nlohmann::json& object, const std::string& key,
                    int64_t size, const std::string& path) {
  const nlohmann::json& value = JsonField(object, key, path);
  if (!value.is_array()) Fail(path, key, "must be an array of numbers");
  const int64_t n = static_cast<int64_t>(value.size());
  if (size >= 0 && n != size) {
    Fail(path, key,
         "must have " + std::to_string(size) + " numbers, not " +
             std::to_string(n));
  }
  VectorXd out(n);
  for (int64_t i = 0; i < n; ++i) {
    out(i) = FiniteNumber(value[static_cast<size_t>(i)], key, path);
  }
  return out;
}

nlohmann::json FiniteOrNull(double value) {
  return std::isfinite(value) ? nlohmann::json(value) : nlohmann::json();
}

nlohmann::json MatrixToJson(const RowMatrix& m) {
  nlohmann::json rows = nlohmann::json::array();
  for (int64_t r = 0; r < m.rows(); ++r) {
    nlohmann::json row = nlohmann::json::array();
    for (int64_t c = 0; c < m.cols(); ++c) row.push_back(m(r, c));
    rows.push_back(std::move(row));
  }
  return rows;
}

nlohmann::json VectorToJson(const VectorXd& v) {
  nlohmann::json out = nlohmann::json::array();
  for (int64_t i = 0; i < v.size(); ++i) out.push_back(v(i));
  return out;
}

}  // namespace nullspace::internal
