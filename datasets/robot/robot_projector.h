// N at every sample of a data set from a robot model and the data's
// `constraint` column (projection: robot): sample n's N is that of
// constraints[constraint[n]] at its state x_n, W = I
// (robot_constraint.h). The learning methods then run as with known N.
//
//   RobotProjector projector(spec.robot, spec.constraints, spec.path);
//   projector.Fill(&data);   // data.projection = N of every sample
#ifndef NULLSPACE_DATASETS_ROBOT_ROBOT_PROJECTOR_H_
#define NULLSPACE_DATASETS_ROBOT_ROBOT_PROJECTOR_H_

#include <string>
#include <vector>

#include "datasets/dataset.h"
#include "datasets/robot/robot_constraint.h"
#include "datasets/robot/robot_model.h"

namespace nullspace {

class RobotProjector {
 public:
  // Reads the URDF and the constraint names; a name the robot lacks is an
  // InputError naming `problem` (the file that lists them).
  RobotProjector(const RobotSource& source,
                 const std::vector<std::string>& constraints,
                 const std::string& problem);

  const RobotModel& robot() const { return robot_; }
  const std::vector<RobotConstraint>& constraints() const {
    return constraints_;
  }

  // Checks that D is the chain's joint count and every constraint index is
  // in range (InputErrors naming the data file and line), then computes
  // every sample's N on `threads` threads (0: all cores).
  void Fill(Dataset* data, int threads = 0) const;

 private:
  RobotModel robot_;
  std::vector<RobotConstraint> constraints_;
};

}  // namespace nullspace

#endif  // NULLSPACE_DATASETS_ROBOT_ROBOT_PROJECTOR_H_
