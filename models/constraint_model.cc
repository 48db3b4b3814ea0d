#include "models/constraint_model.h"

#include <Eigen/Cholesky>
#include <cmath>

#include "base/argument_check.h"
#include "models/json_fields.h"
#include <nullspace/base/error.h>

namespace nullspace {

using internal::JsonInteger;
using internal::JsonMatrix;
using internal::JsonNumber;
using internal::JsonString;
using internal::MatrixToJson;
using internal::RequireArgument;

bool OrthonormalRows(const RowMatrix& m, RowMatrix* a) {
  const Eigen::MatrixXd gram = m * m.transpose();
  Eigen::LLT<Eigen::MatrixXd> llt(gram);
  if (llt.info() != Eigen::Success) return false;
  // Rank deficiency shows as a tiny pivot relative to the largest diagonal.
  const Eigen::VectorXd pivots = Eigen::MatrixXd(llt.matrixL()).diagonal();
  if (!(pivots.minCoeff() > 1e-10 * std::sqrt(gram.diagonal().maxCoeff()))) {
    return false;
  }
  *a = llt.matrixL().solve(Eigen::MatrixXd(m));
  return a->allFinite();
}

ConstraintModel::ConstraintModel(std::string form, int dim, int rows,
                                 int task_rows,
                                 std::optional<GaussianRbf> basis,
                                 RowMatrix weights)
    : form_(std::move(form)),
      dim_(dim),
      rows_(rows),
      task_rows_(task_rows),
      basis_(std::move(basis)),
      weights_(std::move(weights)) {
  RequireArgument(form_ == "constant" || form_ == "state" || form_ == "task",
                  "ConstraintModel: form must be constant, state or task");
  RequireArgument(dim_ >= 1 && rows_ >= 1 && task_rows_ >= 1,
                  "ConstraintModel: dim, rows and task_rows must be >= 1");
  RequireArgument(form_ == "task" || task_rows_ == dim_,
                  "ConstraintModel: task_rows must equal dim unless form task");
  RequireArgument(weights_.rows() == num_features() &&
                      weights_.cols() == int64_t{rows_} * task_rows_,
                  "ConstraintModel: weights must be K×(rows·task_rows)");
  RequireArgument(!basis_ || basis_->dim() == dim_,
                  "ConstraintModel: the basis must have dimension dim");
}

void ConstraintModel::Features(const double* x, double* features) const {
  if (!basis_) {
    features[0] = 1.0;
    return;
  }
  basis_->Values(x, features);
  const int k = basis_->size();
  double sum = 0.0;
  for (int j = 0; j < k; ++j) sum += features[j];
  if (!(sum > 1e-300)) {  // far from every centre: uniform weights
    for (int j = 0; j < k; ++j) features[j] = 1.0 / k;
    return;
  }
  for (int j = 0; j < k; ++j) features[j] /= sum;
}

RowMatrix ConstraintModel::RowSpace(const double* x,
                                    const double* task_jacobian) const {
  Eigen::VectorXd b(num_features());
  Features(x, b.data());
  const Eigen::RowVectorXd flat = b.transpose() * weights_;
  const RowMatrix lambda =
      Eigen::Map<const RowMatrix>(flat.data(), rows_, task_rows_);
  if (form_ != "task") return lambda;
  return lambda * Eigen::Map<const RowMatrix>(task_jacobian, task_rows_, dim_);
}

bool ConstraintModel::Rows(const double* x, const double* task_jacobian,
                           RowMatrix* a) const {
  return OrthonormalRows(RowSpace(x, task_jacobian), a);
}

bool ConstraintModel::Projection(const double* x, const double* task_jacobian,
                                 RowMatrix* projection) const {
  RowMatrix a;
  if (!Rows(x, task_jacobian, &a)) return false;
  *projection = RowMatrix::Identity(dim_, dim_) - a.transpose() * a;
  return true;
}

nlohmann::json ConstraintModel::ToJson() const {
  nlohmann::json json = {
      {"type", "rbf_constraint"},         {"form", form_}, {"rows", rows_},
      {"task_rows", task_rows_},          {"dim", dim_},   {"normalised", true},
      {"weights", MatrixToJson(weights_)}};
  if (basis_) {
    json["width"] = basis_->width();
    json["centres"] = MatrixToJson(basis_->centres());
  }
  return json;
}

ConstraintModel ConstraintModel::FromJson(const nlohmann::json& json,
                                          const std::string& path) {
  const std::string type = JsonString(json, "type", path);
  if (type != "rbf_constraint") {
    ThrowInputError(path,
                    "a constraint model must have type "
                    "'rbf_constraint', not '" +
                        type + "'");
  }
  const std::string form = JsonString(json, "form", path);
  if (form != "constant" && form != "state" && form != "task") {
    ThrowInputError(path, "unknown constraint form '" + form + "'");
  }
  const int64_t dim = JsonInteger(json, "dim", path);
  const int64_t rows = JsonInteger(json, "rows", path);
  const int64_t task_rows = JsonInteger(json, "task_rows", path);
  if (dim < 1 || dim > 100000 || rows < 1 || rows > 100000 || task_rows < 1 ||
      task_rows > 100000 || (form != "task" && task_rows != dim) ||
      rows >= dim || rows > task_rows) {
    ThrowInputError(path, "inconsistent constraint model sizes (dim " +
                              std::to_string(dim) + ", rows " +
                              std::to_string(rows) + ", task_rows " +
                              std::to_string(task_rows) + ")");
  }
  std::optional<GaussianRbf> basis;
  if (json.contains("centres")) {
    const double width = JsonNumber(json, "width", path);
    if (!(width > 0.0) || !std::isfinite(1.0 / (width * width))) {
      ThrowInputError(path, "field 'width' must be > 0 with a finite 1/width²");
    }
    RowMatrix centres = JsonMatrix(json, "centres", -1, dim, path);
    if (centres.rows() < 1) ThrowInputError(path, "no centres");
    basis = GaussianRbf(std::move(centres), width);
  }
  const int64_t features = basis ? basis->size() : 1;
  RowMatrix weights =
      JsonMatrix(json, "weights", features, rows * task_rows, path);
  return ConstraintModel(form, static_cast<int>(dim), static_cast<int>(rows),
                         static_cast<int>(task_rows), std::move(basis),
                         std::move(weights));
}

}  // namespace nullspace
