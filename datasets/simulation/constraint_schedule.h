// How the task constraint of a simulated trajectory changes in time.
//
//   kFixed       one constraint per trajectory, drawn uniformly from the pool
//   kSwitching   a new constraint drawn from the pool at random times
//                (a Poisson process of rate `switch_rate` per unit time)
//   kContinuous  the task row turns continuously: with the trajectory's
//                constraint c of k ≥ 2 rows, the task is the single row
//                d(t)ᵀ J_c, d(t) = cos(θ₀ + ωt) e₁ + sin(θ₀ + ωt) e₂ for
//                random orthonormal e₁, e₂ ∈ R^k and θ₀ (ω = `rotation_rate`);
//                constraints of fewer rows stay fixed
//
// The active task is always S(t) J_c(x) with a selection S (k×k identity,
// or the 1×k row d(t)ᵀ), and a controller constrains S(t)(ṗ_c − ṗ*) = 0
// (velocity control) or S(t)(p̈_c − p̈*) = 0 (force control), where p_c is
// the constraint's task position and p* its commanded motion.
#ifndef NULLSPACE_DATASETS_SIMULATION_CONSTRAINT_SCHEDULE_H_
#define NULLSPACE_DATASETS_SIMULATION_CONSTRAINT_SCHEDULE_H_

#include <Eigen/Core>
#include <string>
#include <vector>

#include <nullspace/base/random.h>
#include <nullspace/datasets/simulation/planar_arm.h>
#include <nullspace/datasets/simulation/task_constraint.h>

namespace nullspace {

enum class ScheduleKind { kFixed, kSwitching, kContinuous };
const char* ScheduleKindName(ScheduleKind kind);          // "fixed", …
ScheduleKind ParseScheduleKind(const std::string& name);  // throws InputError

struct ConstraintScheduleOptions {
  // How constraints change (see above).
  ScheduleKind kind = ScheduleKind::kFixed;
  // The pool of named constraints (task_constraint.h) drawn from uniformly.
  std::vector<std::string> constraints = {"hand", "wrist", "elbow", "none"};
  // kSwitching: expected switches per unit time.
  double switch_rate = 1.0;
  // kContinuous: angular rate ω of the task direction (rad per unit time).
  double rotation_rate = 1.0;
};

class ConstraintSchedule {
 public:
  // Checks the names (throws InputError); `arm` may be null.
  ConstraintSchedule(const ConstraintScheduleOptions& options,
                     const PlanarArm* arm, int dim);

  // A new trajectory at time 0: draws its constraint.
  void Start(Random* rng);
  // After a step of length dt: returns true when the constraint switched.
  bool Advance(double dt, Random* rng);

  const TaskConstraint& constraint() const { return constraint_; }
  int pool_index() const { return index_; }
  // Rows of the active task: 1 when turning, else constraint().rows().
  int rows() const;
  // S(t) (rows() × constraint().rows()) at trajectory time t.
  void Selection(double t, Eigen::MatrixXd* selection) const;

 private:
  void Draw(Random* rng);

  ConstraintScheduleOptions options_;
  const PlanarArm* arm_;
  int dim_;
  TaskConstraint constraint_;
  int index_ = 0;
  bool turning_ = false;
  Eigen::VectorXd e1_, e2_;
  double phase_ = 0;
};

}  // namespace nullspace

#endif  // NULLSPACE_DATASETS_SIMULATION_CONSTRAINT_SCHEDULE_H_
