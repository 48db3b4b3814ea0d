#!/usr/bin/env bash
# The seed paper's experiment end to end (Howard & Vijayakumar 2007, Fig. 3),
# for the quadratic and the sinusoidal potential:
#
#   bash scripts/seed_experiment.sh [OUT_DIR]      # default out/seed
#
# For each potential it simulates training and test trajectories of the
# three-link arm under hand, wrist, elbow or no constraints (generate seed),
# learns the potential (solve, method: potential), measures it on the test
# set (evaluate), replays it on the arm under a new task — the hand tracking
# a straight line in velocity and in force control — next to the true policy
# (simulate), runs it in a 1 kHz controller loop (examples/controller_loop),
# and draws the figures (scripts/plot.py) into OUT_DIR/figures/:
#   figure3.png                  the paper's Fig. 3 (rows: potentials)
#   potential_*.png policy_*.png timelapse_*.png   its panels, larger
#   errors.png                   evaluate metrics, joint differences, hand error
# Every intermediate file stays in OUT_DIR/quadratic/ and OUT_DIR/sinusoidal/
# (see docs/behaviour.md). Set PYTHON to choose the interpreter (needs
# numpy and matplotlib; default: python3, else /usr/bin/python3).
set -euo pipefail
cd "$(dirname "$0")/.."
out=${1:-${OUT_DIR:-out/seed}}
bash scripts/build.sh >/dev/null
app=build/nullspace

source scripts/plotting_python.sh
if [ -z "$python" ]; then
  echo "error: no python3 with numpy and matplotlib (apt-get install" \
       "python3-numpy python3-matplotlib, or set PYTHON)" >&2
  exit 1
fi

for potential in quadratic sinusoidal; do
  dir=$out/$potential
  mkdir -p "$dir"
  echo "== $potential: generate, solve, evaluate, simulate ($dir)"
  $app generate seed --potential "$potential" --seed 1 --output "$dir/train.csv"
  $app generate seed --potential "$potential" --seed 2 --output "$dir/test.csv"
  cat > "$dir/problem.yaml" <<EOF
# Learn the $potential potential of the seed experiment from the constrained
# trajectories in train.csv (projection known from the N columns).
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
EOF
  $app solve "$dir/problem.yaml" > "$dir/solve.txt"
  $app predict --model "$dir/model.json" --input "$dir/train.csv" \
    --output "$dir/train_predicted.csv"
  $app evaluate --model "$dir/model.json" --data "$dir/test.csv" \
    | tee "$dir/evaluate.txt"
  $app simulate --true_policy "$potential" --model "$dir/model.json" \
    --output "$dir/sim" | tee "$dir/simulate.txt"
  if [ -x build/controller_loop ]; then
    build/controller_loop "$dir/model.json" 1000 0.5 0.2,0.9,0.2 \
      > "$dir/controller.txt"
    sed -n 2p "$dir/controller.txt"
  fi
done

# One table of the figures that matter (also in OUT_DIR/summary.md).
source scripts/experiment_summary.sh  # cwd: the top of the tree (above)
write_summary "$out" hand

echo "== plots"
"$python" scripts/plot.py "$out"
echo "== done: figures in $out/figures/"
