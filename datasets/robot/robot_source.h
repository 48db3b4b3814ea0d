// Where a robot model comes from: a URDF file and the two ends of the chain
// (the problem file's and the generate spec's `robot:` key). Kept apart from
// robot_model.h so that problem files need no kinematics headers.
#ifndef NULLSPACE_DATASETS_ROBOT_ROBOT_SOURCE_H_
#define NULLSPACE_DATASETS_ROBOT_ROBOT_SOURCE_H_

#include <string>
#include <vector>

namespace nullspace {

struct RobotSource {
  std::string urdf;  // resolved path of the URDF file
  std::string base;  // empty: the URDF's root link
  std::string tip;   // empty: the chain's only leaf below the base
  bool empty() const { return urdf.empty(); }
};

// The joint-space weight W of J⁺ = W⁻¹Jᵀ(JW⁻¹Jᵀ)⁻¹ with which N = I − J⁺J
// is computed from a robot (`projection: robot`'s `robot: {weight: …}`):
// identity (W = I, the orthogonal projection), a constant diagonal W, or
// the force-control weightings of seed eq. 4 that `generate` with
// `control: force` uses, from the URDF's inertias M(q): rac (W = M⁻², with
// the task rows J M⁻¹) and osf (W = M⁻¹). Only identity gives a symmetric N.
struct RobotWeighting {
  enum Kind { kIdentity, kDiagonal, kRac, kOperationalSpace };
  Kind kind = kIdentity;
  std::vector<double> diagonal;  // kDiagonal: W's diagonal, all > 0
  bool orthogonal() const { return kind == kIdentity; }
};

}  // namespace nullspace

#endif  // NULLSPACE_DATASETS_ROBOT_ROBOT_SOURCE_H_
