// N at every sample of a data set from a robot model and the data's
// `constraint` column (projection: robot): sample n's N is that of
// constraints[constraint[n]] at its state x_n (robot_constraint.h), with
// W = I or the problem's robot.weight (robot_source.h): a constant
// diagonal W, or force control's RAC / operational-space weighting, where
// N = I − W^{-1/2}(JM⁻¹W^{-1/2})⁺JM⁻¹ as force control (force_control.h)
// computes it from the URDF's M(q). The learning methods then run as with
// known N.
//
//   RobotProjector projector(spec.robot, spec.constraints, spec.path,
//                            spec.robot_weight);
//   projector.Fill(&data);   // data.projection = N of every sample
#ifndef NULLSPACE_DATASETS_ROBOT_ROBOT_PROJECTOR_H_
#define NULLSPACE_DATASETS_ROBOT_ROBOT_PROJECTOR_H_

#include <string>
#include <vector>

#include <nullspace/datasets/dataset.h>
#include <nullspace/datasets/robot/robot_constraint.h>
#include <nullspace/datasets/robot/robot_model.h>
#include <nullspace/datasets/simulation/null_space_projection.h>

namespace nullspace {

class RobotProjector {
 public:
  // Reads the URDF and the constraint names; a name the robot lacks, or a
  // diagonal weight of the wrong size, is an InputError naming `problem`
  // (the file that lists them); rac and osf on a URDF without inertias are
  // one naming the URDF.
  RobotProjector(const RobotSource& source,
                 const std::vector<std::string>& constraints,
                 const std::string& problem,
                 const RobotWeighting& weighting = {});

  const RobotModel& robot() const { return robot_; }
  const std::vector<RobotConstraint>& constraints() const {
    return constraints_;
  }

  // Checks that D is the chain's joint count and every constraint index is
  // in range (InputErrors naming the data file and line), then computes
  // every sample's N on `threads` threads (0: all cores). With rac or osf,
  // a mass matrix that is not positive definite at a sample is an
  // InputError naming the data file and line.
  void Fill(Dataset* data, int threads = 0) const;

  // Cholesky with an SVD fallback (the default), or always the SVD
  // (datasets/simulation/null_space_projection.h).
  void set_factorization(NullSpaceProjection::Factorization f) {
    factorization_ = f;
  }

 private:
  RobotModel robot_;
  std::vector<RobotConstraint> constraints_;
  RobotWeighting weighting_;
  NullSpaceProjection::Factorization factorization_ =
      NullSpaceProjection::Factorization::kAuto;
};

}  // namespace nullspace

#endif  // NULLSPACE_DATASETS_ROBOT_ROBOT_PROJECTOR_H_
