// What the RMRC and force-control loops need of a robot (the planar arm or
// a URDF robot) and its constraint schedule: the active task constraint's
// position p(q), Jacobian J, bias J̇q̇ and, for force control, M(q) and the
// passive forces, at one state. One loop of each controller runs on it
// (RunRmrc in rmrc_simulation.cc, RunForceControl in force_control.cc), so
// the planar and the URDF simulators share every line of control.
//
// Task-space quantities have rows() entries; the constrained rows are
// SelectRows(J) and SelectTask(v) (the planar arm's schedule S(t), which may
// turn a single task row; the robot: all rows), and the tracking feedback
// acts on FeedbackPart(p* − p) (the robot: its position rows; the planar
// arm: all).
#ifndef NULLSPACE_DATASETS_SIMULATION_TASK_KINEMATICS_H_
#define NULLSPACE_DATASETS_SIMULATION_TASK_KINEMATICS_H_

#include <Eigen/Core>

#include <nullspace/base/random.h>
#include <nullspace/datasets/dataset.h>
#include <nullspace/datasets/simulation/force_control.h>
#include <nullspace/datasets/simulation/policy.h>
#include <nullspace/datasets/simulation/rmrc_simulation.h>

namespace nullspace::internal {

class TaskKinematics {
 public:
  virtual ~TaskKinematics() = default;

  // The schedule: a new trajectory at time 0 (draws its constraint); after
  // a step of length dt, true when the constraint switched.
  virtual void Start(Random* rng) = 0;
  virtual bool Advance(double dt, Random* rng) = 0;
  // The active constraint's index into the pool, and its task rows.
  virtual int index() const = 0;
  virtual int rows() const = 0;

  // The state the calls below describe: q at trajectory time t.
  virtual void SetState(double t, const Eigen::VectorXd& q) = 0;
  virtual void Position(Eigen::VectorXd* position) const = 0;
  virtual void Jacobian(Eigen::MatrixXd* jacobian) const = 0;
  virtual void Bias(const Eigen::VectorXd& qdot,
                    Eigen::VectorXd* bias) const = 0;
  virtual Eigen::MatrixXd SelectRows(const Eigen::MatrixXd& jacobian) const = 0;
  virtual Eigen::VectorXd SelectTask(const Eigen::VectorXd& task) const = 0;
  virtual Eigen::VectorXd FeedbackPart(const Eigen::VectorXd& error) const = 0;
  // A target velocity of the active task at `speed`, in a random direction.
  virtual Eigen::VectorXd TargetVelocity(double speed, Random* rng) const = 0;
  // M(q) and the passive forces h + g + D q̇ (force control only).
  virtual void MassAndPassiveForces(const Eigen::VectorXd& qdot,
                                    Eigen::MatrixXd* mass,
                                    Eigen::VectorXd* passive) const = 0;
  // How errors name the state ("the state", "the joint positions").
  virtual const char* state_name() const = 0;
};

// The RMRC loop (rmrc_simulation.h) into `data` (AllocateDataset; with
// data.constraint allocated, the pool index of every sample is recorded
// there). The caller has checked `options`.
Dataset RunRmrc(TaskKinematics* kinematics, const Policy& policy,
                const RmrcOptions& options, Dataset data, RmrcTrace* trace);

// The force-control loop (force_control.h), `substeps` RK4 steps per
// sample, into `data` as RunRmrc. The caller has checked the options.
Dataset RunForceControl(TaskKinematics* kinematics, const Policy& policy,
                        const RmrcOptions& shared,
                        const ForceControlOptions& options, int substeps,
                        Dataset data, ForceTrace* trace);

}  // namespace nullspace::internal

#endif  // NULLSPACE_DATASETS_SIMULATION_TASK_KINEMATICS_H_
