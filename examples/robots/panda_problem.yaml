# Learn the Panda's potential from joints, actions and the constraint column
# only: N at each sample comes from the URDF (projection: robot).
data: panda_train.csv
method: potential
projection: robot
robot: {urdf: ../../datasets/robots/panda.urdf}
constraints: [hand, hand_z+hand_orientation, 'link:panda_link4', none]
output: panda_model.json
