#include "datasets/simulation/policy.h"

#include <glog/logging.h>

#include <cmath>
#include <sstream>

#include <nullspace/base/error.h>

namespace nullspace {
namespace {

std::string VectorText(const Eigen::VectorXd& v) {
  std::ostringstream s;
  s << "(";
  for (int i = 0; i < v.size(); ++i) s << (i ? ", " : "") << v[i];
  s << ")";
  return s.str();
}

}  // namespace

double Policy::Potential(const Eigen::VectorXd&) const {
  LOG(FATAL) << "Potential() of a policy without one: " << Describe();
  return 0;
}

QuadraticPotential::QuadraticPotential(Eigen::VectorXd centre,
                                       Eigen::VectorXd weights)
    : centre_(std::move(centre)), weights_(std::move(weights)) {
  CHECK_EQ(centre_.size(), weights_.size());
}

Eigen::VectorXd QuadraticPotential::Action(const Eigen::VectorXd& x) const {
  return -weights_.cwiseProduct(x - centre_);
}

double QuadraticPotential::Potential(const Eigen::VectorXd& x) const {
  return -0.5 * weights_.dot((x - centre_).cwiseAbs2());
}

std::string QuadraticPotential::Describe() const {
  return "quadratic potential, centre " + VectorText(centre_) + ", weights " +
         VectorText(weights_);
}

SinusoidalPotential::SinusoidalPotential(Eigen::VectorXd centre,
                                         double amplitude, double frequency)
    : centre_(std::move(centre)), amplitude_(amplitude), frequency_(frequency) {
  CHECK_GT(centre_.size(), 0);
}

double SinusoidalPotential::Potential(const Eigen::VectorXd& x) const {
  const int d = dim();
  const Eigen::VectorXd z = frequency_ * (x - centre_);
  if (d == 1) return amplitude_ * std::sin(z[0]);
  double phi = 0;
  for (int i = 0; i + 1 < d; ++i) phi += std::sin(z[i]) * std::cos(z[i + 1]);
  return amplitude_ * phi;
}

Eigen::VectorXd SinusoidalPotential::Action(const Eigen::VectorXd& x) const {
  const int d = dim();
  const Eigen::VectorXd z = frequency_ * (x - centre_);
  const double scale = amplitude_ * frequency_;
  Eigen::VectorXd a = Eigen::VectorXd::Zero(d);
  if (d == 1) {
    a[0] = scale * std::cos(z[0]);
    return a;
  }
  for (int i = 0; i + 1 < d; ++i) {
    a[i] += scale * std::cos(z[i]) * std::cos(z[i + 1]);
    a[i + 1] -= scale * std::sin(z[i]) * std::sin(z[i + 1]);
  }
  return a;
}

std::string SinusoidalPotential::Describe() const {
  std::ostringstream s;
  s << "sinusoidal potential, centre " << VectorText(centre_) << ", amplitude "
    << amplitude_ << ", frequency " << frequency_;
  return s.str();
}

LinearField::LinearField(Eigen::MatrixXd matrix, Eigen::VectorXd offset)
    : matrix_(std::move(matrix)), offset_(std::move(offset)) {
  CHECK_EQ(matrix_.rows(), offset_.size());
  CHECK_EQ(matrix_.cols(), offset_.size());
  symmetric_ = matrix_ == matrix_.transpose();
}

Eigen::VectorXd LinearField::Action(const Eigen::VectorXd& x) const {
  return matrix_ * x + offset_;
}

double LinearField::Potential(const Eigen::VectorXd& x) const {
  CHECK(symmetric_) << "a linear field with an asymmetric matrix has no "
                       "potential";
  return 0.5 * x.dot(matrix_ * x) + offset_.dot(x);
}

std::string LinearField::Describe() const {
  std::ostringstream s;
  s << "linear field a = Bx + b, b " << VectorText(offset_)
    << (symmetric_ ? " (conservative)" : " (not conservative)");
  return s.str();
}

LimitCycle::LimitCycle(Eigen::VectorXd centre, double radius,
                       double angular_rate, double contraction)
    : centre_(std::move(centre)),
      radius_(radius),
      angular_rate_(angular_rate),
      contraction_(contraction) {
  CHECK_GE(centre_.size(), 2);
  CHECK_GT(radius_, 0);
}

Eigen::VectorXd LimitCycle::Action(const Eigen::VectorXd& x) const {
  const Eigen::VectorXd z = x - centre_;
  const double rho = radius_ * radius_ - z[0] * z[0] - z[1] * z[1];
  Eigen::VectorXd a = -contraction_ * z;
  a[0] = rho * z[0] - angular_rate_ * z[1];
  a[1] = rho * z[1] + angular_rate_ * z[0];
  return a;
}

std::string LimitCycle::Describe() const {
  std::ostringstream s;
  s << "limit cycle, centre " << VectorText(centre_) << ", radius " << radius_
    << ", angular rate " << angular_rate_;
  return s.str();
}

RotationalField::RotationalField(Eigen::VectorXd centre, double angular_rate,
                                 double contraction)
    : centre_(std::move(centre)),
      angular_rate_(angular_rate),
      contraction_(contraction) {
  CHECK_GT(centre_.size(), 0);
}

Eigen::VectorXd RotationalField::Action(const Eigen::VectorXd& x) const {
  const Eigen::VectorXd z = x - centre_;
  Eigen::VectorXd a = -contraction_ * z;
  for (int i = 0; i + 1 < z.size(); i += 2) {
    a[i] -= angular_rate_ * z[i + 1];
    a[i + 1] += angular_rate_ * z[i];
  }
  return a;
}

std::string RotationalField::Describe() const {
  std::ostringstream s;
  s << "rotational field, centre " << VectorText(centre_) << ", angular rate "
    << angular_rate_ << ", contraction " << contraction_;
  return s.str();
}

namespace {

class ToySinusoid : public Policy {
 public:
  int dim() const override { return 2; }
  Eigen::VectorXd Action(const Eigen::VectorXd& x) const override {
    return Eigen::Vector2d(std::cos(M_PI * x[0]) * std::cos(M_PI * x[1]),
                           -std::sin(M_PI * x[0]) * std::sin(M_PI * x[1]));
  }
  bool has_potential() const override { return true; }
  double Potential(const Eigen::VectorXd& x) const override {
    return std::sin(M_PI * x[0]) * std::cos(M_PI * x[1]) / M_PI;
  }
  std::string Describe() const override {
    return "toy sinusoid, phi = sin(pi x1) cos(pi x2) / pi";
  }
};

}  // namespace

std::unique_ptr<Policy> MakeToyPolicy(ToyPolicy policy) {
  switch (policy) {
    case ToyPolicy::kLinear: {
      Eigen::Matrix2d b;
      b << 1, 3, 2, 4;
      return std::make_unique<LinearField>(b, Eigen::Vector2d(-1, 0));
    }
    case ToyPolicy::kLimitCycle:
      return std::make_unique<LimitCycle>(Eigen::Vector2d::Zero(),
                                          std::sqrt(0.75), 1.0);
    case ToyPolicy::kSinusoid:
      return std::make_unique<ToySinusoid>();
  }
  LOG(FATAL) << "unknown toy policy";
  return nullptr;
}

const char* ToyPolicyName(ToyPolicy policy) {
  switch (policy) {
    case ToyPolicy::kLinear:
      return "linear";
    case ToyPolicy::kLimitCycle:
      return "limit_cycle";
    case ToyPolicy::kSinusoid:
      return "sinusoid";
  }
  return "?";
}

ToyPolicy ParseToyPolicy(const std::string& name) {
  for (ToyPolicy p :
       {ToyPolicy::kLinear, ToyPolicy::kLimitCycle, ToyPolicy::kSinusoid}) {
    if (name == ToyPolicyName(p)) return p;
  }
  throw InputError("unknown toy policy '" + name +
                   "' (expected linear, limit_cycle or sinusoid)");
}

}  // namespace nullspace
