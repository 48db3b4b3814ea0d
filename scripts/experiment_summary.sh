#!/usr/bin/env bash
# One table of the figures that matter for an experiment's two potentials,
# from each run's `evaluate` and `simulate` output (OUT/POTENTIAL/*.txt),
# written to OUT/summary.md and printed. Sourced by seed_experiment.sh and
# robot_experiment.sh:  write_summary OUT "hand"   (or "tip" for a robot)
write_summary() {
  local out=$1 point=$2
  metric() { awk -v k="$2" '$1 == k { printf "%.2e", $2 }' "$1"; }
  {
    echo "| potential | nUPE | nCPE | potential error | RMRC max/RMS \|Δq\| (rad) | force max/RMS \|Δq\| (rad) | policy effect RMRC/force (rad) | max $point error RMRC/force (m) |"
    echo "|---|---|---|---|---|---|---|---|"
    local potential e s
    for potential in quadratic sinusoidal; do
      e=$out/$potential/evaluate.txt
      s=$out/$potential/simulate.txt
      echo "| $potential | $(metric "$e" nUPE) | $(metric "$e" nCPE) |" \
           "$(metric "$e" potential_error) |" \
           "$(metric "$s" rmrc_max_joint_difference) / $(metric "$s" rmrc_rms_joint_difference) |" \
           "$(metric "$s" force_max_joint_difference) / $(metric "$s" force_rms_joint_difference) |" \
           "$(metric "$s" rmrc_policy_effect_max) / $(metric "$s" force_policy_effect_max) |" \
           "$(metric "$s" rmrc_max_task_error_learnt) / $(metric "$s" force_max_task_error_learnt) |"
    done
  } > "$out/summary.md"
  echo "== summary ($out/summary.md)"
  cat "$out/summary.md"
}
