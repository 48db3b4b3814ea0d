// Reproducible random numbers: the simulators', and every seeded choice of
// the solvers (k-means seeding, cross-validation folds, samples).
//
// `Random` wraps std::mt19937_64, whose output sequence the C++ standard
// fixes, and derives uniform and Gaussian numbers with its own transforms
// (53-bit uniform, Box-Muller, rejection for integers, Fisher-Yates for
// orders), because std::uniform_real_distribution, std::normal_distribution,
// std::uniform_int_distribution and std::shuffle are implementation-defined. A
// fixed seed therefore gives the same numbers with every standard library, and
// the generators in datasets/ write byte-identical files for a fixed seed.
//
//   Random rng(42);
//   double u = rng.Uniform(-1.0, 1.0);
//   double z = rng.Normal();
#ifndef NULLSPACE_BASE_RANDOM_H_
#define NULLSPACE_BASE_RANDOM_H_

#include <Eigen/Core>
#include <cstdint>
#include <random>
#include <utility>
#include <vector>

namespace nullspace {

class Random {
 public:
  explicit Random(uint64_t seed) : engine_(seed) {}

  // The engine's next 64 random bits.
  uint64_t Bits() { return engine_(); }
  // Uniform on [0, 1), 53 random bits.
  double Uniform() { return static_cast<double>(engine_() >> 11) * 0x1.0p-53; }
  // Uniform on [low, high).
  double Uniform(double low, double high) {
    return low + (high - low) * Uniform();
  }
  // Uniform integer in [0, n), n > 0 (rejection sampling, no modulo bias).
  int64_t UniformInt(int64_t n);
  // Standard normal by the Box-Muller transform.
  double Normal();
  // A vector of independent standard normals / uniforms on [low, high).
  Eigen::VectorXd NormalVector(int size);
  Eigen::VectorXd UniformVector(const Eigen::VectorXd& low,
                                const Eigen::VectorXd& high);
  // A unit vector with uniformly distributed direction in R^size.
  Eigen::VectorXd UnitVector(int size);
  // Puts `items` in a uniformly random order: Fisher-Yates from the back,
  // item i swapped with UniformInt(i + 1).
  template <typename T>
  void Shuffle(std::vector<T>* items) {
    for (size_t i = items->size(); i > 1; --i) {
      const size_t j = static_cast<size_t>(UniformInt(static_cast<int64_t>(i)));
      std::swap((*items)[i - 1], (*items)[j]);
    }
  }

 private:
  std::mt19937_64 engine_;
  bool has_spare_ = false;
  double spare_ = 0.0;
};

// The seed of the observation-noise stream that goes with `seed`: the
// simulators draw noise from its own stream so that adding noise changes
// only the recorded actions, never the trajectories.
inline uint64_t NoiseSeed(uint64_t seed) {
  return seed ^ 0x9e3779b97f4a7c15ull;
}

}  // namespace nullspace

#endif  // NULLSPACE_BASE_RANDOM_H_
