# The default problem: learn the potential of the seed paper's three-link arm
# experiment from constrained trajectories (projection known, auto settings).
data: train.csv
method: potential
projection: auto
model:
  type: rbf
  centres: auto
  width: auto
  regularization: auto
solver:
  loss: none
output: model.json
