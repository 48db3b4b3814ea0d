#include "models/policy_model.h"

#include <stdexcept>

namespace nullspace {
namespace {

void CheckSize(const char* what, Eigen::Index size, int dim) {
  if (size != dim) {
    throw std::invalid_argument(std::string("PolicyModel::Evaluate: ") + what +
                                " has " + std::to_string(size) +
                                " entries, the model's dimension is " +
                                std::to_string(dim));
  }
}

}  // namespace

void PolicyModel::Evaluate(const Eigen::Ref<const Eigen::VectorXd>& x,
                           Eigen::Ref<Eigen::VectorXd> a) const {
  CheckSize("x", x.size(), dim());
  CheckSize("a", a.size(), dim());
  Evaluate(x.data(), a.data());
}

Eigen::VectorXd PolicyModel::Evaluate(
    const Eigen::Ref<const Eigen::VectorXd>& x) const {
  CheckSize("x", x.size(), dim());
  Eigen::VectorXd a(dim());
  Evaluate(x.data(), a.data());
  return a;
}

RowMatrix PolicyModel::EvaluateRows(const ConstRowMatrixRef& x) const {
  CheckSize("x", x.cols(), dim());
  RowMatrix a(x.rows(), x.cols());
  for (Eigen::Index n = 0; n < x.rows(); ++n) {
    Evaluate(x.row(n).data(), a.row(n).data());
  }
  return a;
}

}  // namespace nullspace
