# Demonstrations on the Franka Panda (docs/robots.md): RMRC, a quadratic
# potential centred at the middle of the joint ranges, one task per
# trajectory drawn from the pool. Paths are relative to this file.
robot: {urdf: ../../datasets/robots/panda.urdf}
seed: 1
trajectories: 40
steps: 40
policy: {type: quadratic}
constraints:
  pool: [hand, hand_z+hand_orientation, 'link:panda_link4', none]
  schedule: fixed
control: rmrc
