#!/usr/bin/env bash
# Recomputes the accuracy figures the docs quote, so that they can be checked
# against the program (issue 15, item 19):
#
#   bash scripts/doc_figures.sh [OUT_DIR]     # default out/doc_figures
#
# Each line printed is `WHERE | WHAT | nUPE …` with the doc and the figure;
# compare with the text and update the text when the program changed.
#   README.md          seed experiment, 40 trajectories (quadratic, sinusoid,
#                      known) and the sinusoid with 80 trajectories (known,
#                      unknown projection)
#   docs/policy.md     the CCL toy table's "ours, rbf" column (linear, limit
#                      cycle, sinusoid; training seed 11, test seed 12)
# The YAML blocks of the docs are checked by tests/docs_yaml_test.cc.
# Uses build/nullspace (bash scripts/build.sh first); about a minute.
set -euo pipefail
cd "$(dirname "$0")/.."
out=${1:-out/doc_figures}
app=${NULLSPACE:-build/nullspace}
mkdir -p "$out"

# solve_and_evaluate NAME TRAIN_ARGS TEST_ARGS METHOD PROJECTION
solve_and_evaluate() {
  local name=$1 train=$2 test=$3 method=$4 projection=$5
  local dir=$out/$name
  mkdir -p "$dir"
  # shellcheck disable=SC2086
  $app generate $train --output "$dir/train.csv" >/dev/null
  # shellcheck disable=SC2086
  $app generate $test --output "$dir/test.csv" >/dev/null
  printf 'data: train.csv\nmethod: %s\nprojection: %s\noutput: model.json\n' \
    "$method" "$projection" >"$dir/problem.yaml"
  $app solve "$dir/problem.yaml" 2>"$dir/solve.log" >/dev/null
  $app evaluate --model "$dir/model.json" --data "$dir/test.csv" |
    awk '$1 != "samples" {printf "%s %.1e  ", $1, $2} END {print ""}'
}

row() {  # WHERE WHAT then solve_and_evaluate's arguments
  local where=$1 what=$2
  shift 2
  printf '%-16s | %-44s | %s\n' "$where" "$what" "$(solve_and_evaluate "$@")"
}

for potential in quadratic sinusoidal; do
  row README.md "seed $potential, 40 traj., known" "seed_$potential" \
    "seed --potential $potential --seed 1" \
    "seed --potential $potential --seed 2" potential known
done
for projection in known unknown; do
  row README.md "seed sinusoidal, 80 traj., $projection" \
    "seed80_$projection" \
    "seed --potential sinusoidal --seed 1 --trajectories 80" \
    "seed --potential sinusoidal --seed 2" potential "$projection"
done
for policy in linear limit_cycle sinusoid; do
  row docs/policy.md "CCL toy $policy, ours rbf (unknown)" "toy_$policy" \
    "toy --policy $policy --seed 11" "toy --policy $policy --seed 12" \
    policy unknown
done
