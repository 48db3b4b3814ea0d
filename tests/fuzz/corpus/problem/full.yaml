data: train.csv
method: potential
projection: auto
integration: trapezoid
tolerance: 0
reconstructed: recon.csv
seed: 7
model:
  type: rbf
  centres: auto
  width: 0.5
  regularization: 1e-6
  penalty: rkhs
solver:
  loss: huber
  loss_scale: 1.0
  max_iterations: 100
  threads: 0
  linear_solver: dense_qr
output: model.json
