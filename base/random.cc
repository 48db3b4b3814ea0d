#include "base/random.h"

#include <glog/logging.h>

#include <cmath>

namespace nullspace {

int64_t Random::UniformInt(int64_t n) {
  CHECK_GT(n, 0);
  const uint64_t range = static_cast<uint64_t>(n);
  const uint64_t limit = UINT64_MAX - UINT64_MAX % range;
  uint64_t value;
  do {
    value = engine_();
  } while (value >= limit);
  return static_cast<int64_t>(value % range);
}

double Random::Normal() {
  if (has_spare_) {
    has_spare_ = false;
    return spare_;
  }
  // u1 in (0, 1] so that log(u1) is finite.
  const double u1 = 1.0 - Uniform();
  const double u2 = Uniform();
  const double radius = std::sqrt(-2.0 * std::log(u1));
  const double angle = 2.0 * M_PI * u2;
  spare_ = radius * std::sin(angle);
  has_spare_ = true;
  return radius * std::cos(angle);
}

Eigen::VectorXd Random::NormalVector(int size) {
  Eigen::VectorXd v(size);
  for (int i = 0; i < size; ++i) v[i] = Normal();
  return v;
}

Eigen::VectorXd Random::UniformVector(const Eigen::VectorXd& low,
                                      const Eigen::VectorXd& high) {
  CHECK_EQ(low.size(), high.size());
  Eigen::VectorXd v(low.size());
  for (int i = 0; i < low.size(); ++i) v[i] = Uniform(low[i], high[i]);
  return v;
}

Eigen::VectorXd Random::UnitVector(int size) {
  CHECK_GT(size, 0);
  while (true) {
    Eigen::VectorXd v = NormalVector(size);
    const double norm = v.norm();
    if (norm > 1e-12) return v / norm;
  }
}

}  // namespace nullspace
