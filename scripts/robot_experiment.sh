#!/usr/bin/env bash
# The seed paper's experiment (Howard & Vijayakumar 2007, Fig. 3) on a
# 7-joint robot, the Franka Emika Panda (datasets/robots/panda.urdf), for the
# quadratic and the sinusoidal potential:
#
#   bash scripts/robot_experiment.sh [OUT_DIR]      # default out/robot
#
# For each potential it simulates training (seed 1) and test (seed 2)
# trajectories of the Panda in velocity control (RMRC), each under one task
# drawn from [hand, hand_z+hand_orientation, link:panda_link4, none]
# (generate --spec with a robot: key), learns the potential from the joints,
# the actions and the constraint index only — N from the URDF (solve,
# projection: robot) —, measures it on the test set (evaluate), replays it
# next to the true policy while the tip tracks a straight line in velocity
# and in force control (simulate), and draws the figures (scripts/
# plot_robot.py) into OUT_DIR/POTENTIAL/figures/:
#   robot_potential.png  robot_policy.png  robot_motion.png  (and _force)
# OUT_DIR/summary.md holds the table of docs/robots.md. Set PYTHON to choose
# the interpreter for the plots (numpy and matplotlib; skipped without).
set -euo pipefail
cd "$(dirname "$0")/.."
out=${1:-${OUT_DIR:-out/robot}}
app=${NULLSPACE:-build/nullspace}
[ -x "$app" ] || bash scripts/build.sh >/dev/null
urdf=$PWD/datasets/robots/panda.urdf
pool="[hand, hand_z+hand_orientation, 'link:panda_link4', none]"
# Away from the middle of the ranges, where both potentials' gradients are
# small: the policy visibly moves the joints during the replay.
start=0.4,0.3,-0.3,-1.2,0.3,2.2,0.4

source scripts/plotting_python.sh

for potential in quadratic sinusoidal; do
  dir=$out/$potential
  mkdir -p "$dir"
  echo "== $potential: generate, solve, evaluate, simulate ($dir)"
  cat > "$dir/generate.yaml" <<EOF
robot: {urdf: $urdf}
trajectories: 40
steps: 40
policy: {type: $potential}
constraints:
  pool: $pool
  schedule: fixed
control: rmrc
EOF
  $app generate --spec "$dir/generate.yaml" --seed 1 --output "$dir/train.csv"
  $app generate --spec "$dir/generate.yaml" --seed 2 --output "$dir/test.csv"
  cat > "$dir/problem.yaml" <<EOF
# The $potential potential on the Panda from x, u and the constraint index:
# N at every sample from the URDF (the N columns of train.csv are not read).
data: train.csv
method: potential
projection: robot
robot: {urdf: $urdf}
constraints: $pool
output: model.json
EOF
  $app solve "$dir/problem.yaml" > "$dir/solve.txt"
  $app evaluate --model "$dir/model.json" --data "$dir/test.csv" \
    | tee "$dir/evaluate.txt"
  $app simulate --true_policy "$potential" --model "$dir/model.json" \
    --start "$start" --grid_points 31 --output "$dir/sim" \
    | tee "$dir/simulate.txt"
  if [ -n "$python" ]; then
    "$python" scripts/plot_robot.py "$dir/sim" --train "$dir/train.csv" \
      --out "$dir/figures"
  fi
done

source scripts/experiment_summary.sh  # cwd: the top of the tree (above)
write_summary "$out" tip
