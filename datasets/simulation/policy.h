// Ground-truth null-space policies a(x) for the simulators.
//
// A `Policy` maps a state x ∈ R^D to an action a(x) ∈ R^D. Conservative ones
// also give their potential φ with a = ∇φ (the policy climbs φ):
//
//   QuadraticPotential    φ = −½ Σ_i w_i (x_i − c_i)²,  a = −w ∘ (x − c)
//   SinusoidalPotential   φ = A Σ_{i<D} sin(ω(x_i − c_i)) cos(ω(x_{i+1} −
//                         c_{i+1})) (D = 1: A sin(ω(x_1 − c_1)))
//   LinearField           a = B x + b (conservative, φ = ½xᵀBx + bᵀx, only
//                         when B is symmetric)
//   LimitCycle            in the plane of x_1, x_2 about c: a = ρ (x − c) +
//                         ω R⁺(x − c), ρ = r² − ‖x − c‖², attracting the
//                         circle of radius r; other coordinates −γ(x_i − c_i)
//   RotationalField       a = ω S (x − c) − γ (x − c), S rotating the pairs
//                         (x_1, x_2), (x_3, x_4), … (not conservative)
//
// `ToyPolicy` gives the three policies of the CCL library's 2-D toy (design
// notes §4). Policies are immutable and thread-compatible.
#ifndef NULLSPACE_DATASETS_SIMULATION_POLICY_H_
#define NULLSPACE_DATASETS_SIMULATION_POLICY_H_

#include <Eigen/Core>
#include <memory>
#include <string>

namespace nullspace {

class Policy {
 public:
  virtual ~Policy() = default;
  virtual int dim() const = 0;
  // a(x); x has dim() entries.
  virtual Eigen::VectorXd Action(const Eigen::VectorXd& x) const = 0;
  virtual bool has_potential() const { return false; }
  // φ(x); CHECK-fails unless has_potential().
  virtual double Potential(const Eigen::VectorXd& x) const;
  // One line for reports, e.g. "quadratic potential, centre (0, 0.5)".
  virtual std::string Describe() const = 0;
};

class QuadraticPotential : public Policy {
 public:
  QuadraticPotential(Eigen::VectorXd centre, Eigen::VectorXd weights);
  int dim() const override { return static_cast<int>(centre_.size()); }
  Eigen::VectorXd Action(const Eigen::VectorXd& x) const override;
  bool has_potential() const override { return true; }
  double Potential(const Eigen::VectorXd& x) const override;
  std::string Describe() const override;

 private:
  Eigen::VectorXd centre_, weights_;
};

class SinusoidalPotential : public Policy {
 public:
  SinusoidalPotential(Eigen::VectorXd centre, double amplitude,
                      double frequency);
  int dim() const override { return static_cast<int>(centre_.size()); }
  Eigen::VectorXd Action(const Eigen::VectorXd& x) const override;
  bool has_potential() const override { return true; }
  double Potential(const Eigen::VectorXd& x) const override;
  std::string Describe() const override;

 private:
  Eigen::VectorXd centre_;
  double amplitude_, frequency_;
};

class LinearField : public Policy {
 public:
  LinearField(Eigen::MatrixXd matrix, Eigen::VectorXd offset);
  int dim() const override { return static_cast<int>(offset_.size()); }
  Eigen::VectorXd Action(const Eigen::VectorXd& x) const override;
  bool has_potential() const override { return symmetric_; }
  double Potential(const Eigen::VectorXd& x) const override;
  std::string Describe() const override;

 private:
  Eigen::MatrixXd matrix_;
  Eigen::VectorXd offset_;
  bool symmetric_;
};

class LimitCycle : public Policy {
 public:
  // D ≥ 2; radius r > 0; angular rate ω; contraction γ of x_3…x_D.
  LimitCycle(Eigen::VectorXd centre, double radius, double angular_rate,
             double contraction = 1.0);
  int dim() const override { return static_cast<int>(centre_.size()); }
  Eigen::VectorXd Action(const Eigen::VectorXd& x) const override;
  std::string Describe() const override;

 private:
  Eigen::VectorXd centre_;
  double radius_, angular_rate_, contraction_;
};

class RotationalField : public Policy {
 public:
  RotationalField(Eigen::VectorXd centre, double angular_rate,
                  double contraction);
  int dim() const override { return static_cast<int>(centre_.size()); }
  Eigen::VectorXd Action(const Eigen::VectorXd& x) const override;
  std::string Describe() const override;

 private:
  Eigen::VectorXd centre_;
  double angular_rate_, contraction_;
};

// The CCL toy's policies on x ∈ [−1, 1]²:
//   kLinear      a = (x_1 + 3x_2 − 1, 2x_1 + 4x_2), CCL's w = [1 2; 3 4; −1 0]
//                (not conservative)
//   kLimitCycle  LimitCycle with r² = 0.75, ω = 1 (ρ = 0.75 − ‖x‖²)
//   kSinusoid    a = ∇φ, φ = sin(πx_1) cos(πx_2)/π
enum class ToyPolicy { kLinear, kLimitCycle, kSinusoid };
std::unique_ptr<Policy> MakeToyPolicy(ToyPolicy policy);
const char* ToyPolicyName(ToyPolicy policy);  // "linear", "limit_cycle", …
// Throws InputError naming the accepted values.
ToyPolicy ParseToyPolicy(const std::string& name);

}  // namespace nullspace

#endif  // NULLSPACE_DATASETS_SIMULATION_POLICY_H_
