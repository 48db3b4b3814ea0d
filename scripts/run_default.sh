#!/usr/bin/env bash
# The main job on the built-in default problem: the seed paper's experiment.
# Simulates a three-link arm whose secondary policy climbs a quadratic
# potential under constraints on the hand, wrist, elbow or none, learns the
# potential from the constrained motion, and prints what it learnt and how
# well it predicts the unconstrained policy on fresh test trajectories.
set -euo pipefail
cd "$(dirname "$0")/.."
bash scripts/build.sh >/dev/null
out=${OUT_DIR:-out/default}
mkdir -p "$out"
app=build/nullspace
$app generate seed --potential quadratic --seed 1 --output "$out/train.csv"
$app generate seed --potential quadratic --seed 2 --output "$out/test.csv"
cp examples/default_problem.yaml "$out/problem.yaml"
echo "== solve $out/problem.yaml"
$app solve "$out/problem.yaml"
echo "== evaluate on $out/test.csv (fresh trajectories)"
$app evaluate --model "$out/model.json" --data "$out/test.csv"
