#include "datasets/simulation/constraint_schedule.h"

#include <glog/logging.h>

#include <cmath>

#include <nullspace/base/error.h>

namespace nullspace {

const char* ScheduleKindName(ScheduleKind kind) {
  switch (kind) {
    case ScheduleKind::kFixed:
      return "fixed";
    case ScheduleKind::kSwitching:
      return "switching";
    case ScheduleKind::kContinuous:
      return "continuous";
  }
  return "?";
}

ScheduleKind ParseScheduleKind(const std::string& name) {
  for (ScheduleKind k : {ScheduleKind::kFixed, ScheduleKind::kSwitching,
                         ScheduleKind::kContinuous}) {
    if (name == ScheduleKindName(k)) return k;
  }
  throw InputError("unknown constraint schedule '" + name +
                   "' (expected fixed, switching or continuous)");
}

ConstraintSchedule::ConstraintSchedule(const ConstraintScheduleOptions& options,
                                       const PlanarArm* arm, int dim)
    : options_(options), arm_(arm), dim_(dim) {
  CheckConstraintNames(options_.constraints, arm_, dim_);
  if (!(options_.switch_rate >= 0) || !std::isfinite(options_.switch_rate)) {
    throw InputError("the switch rate must be finite and ≥ 0");
  }
  if (!std::isfinite(options_.rotation_rate)) {
    throw InputError("the rotation rate must be finite");
  }
}

void ConstraintSchedule::Draw(Random* rng) {
  index_ = static_cast<int>(
      rng->UniformInt(static_cast<int64_t>(options_.constraints.size())));
  constraint_ = MakeConstraint(options_.constraints[index_], arm_, dim_, rng);
  const int k = constraint_.rows();
  turning_ = options_.kind == ScheduleKind::kContinuous && k >= 2;
  if (turning_) {
    // Two random orthonormal directions of the task space (Gram-Schmidt).
    e1_ = rng->UnitVector(k);
    while (true) {
      Eigen::VectorXd v = rng->NormalVector(k);
      v -= v.dot(e1_) * e1_;
      if (v.norm() > 1e-6) {
        e2_ = v / v.norm();
        break;
      }
    }
    phase_ = rng->Uniform(0.0, 2.0 * M_PI);
  }
}

void ConstraintSchedule::Start(Random* rng) { Draw(rng); }

bool ConstraintSchedule::Advance(double dt, Random* rng) {
  if (options_.kind != ScheduleKind::kSwitching) return false;
  const double p = 1.0 - std::exp(-options_.switch_rate * dt);
  if (rng->Uniform() >= p) return false;
  Draw(rng);
  return true;
}

int ConstraintSchedule::rows() const {
  return turning_ ? 1 : constraint_.rows();
}

void ConstraintSchedule::Selection(double t, Eigen::MatrixXd* selection) const {
  const int k = constraint_.rows();
  if (!turning_) {
    selection->setIdentity(k, k);
    return;
  }
  const double angle = phase_ + options_.rotation_rate * t;
  *selection = (std::cos(angle) * e1_ + std::sin(angle) * e2_).transpose();
}

}  // namespace nullspace
