#!/usr/bin/env bash
# Regenerates the simulator tables of docs/results.md: the 1-DOF builder on
# the label-level simulator at several error levels (50 data sets each,
# seeds 1001..1050: not the seeds 1..50 the readings were chosen on), and
# the decision-rule readings compared against ground truth (seeds 1..50).
#
# Usage: scripts/results-1dof.sh [DATASETS]
set -euo pipefail
cd "$(dirname "$0")/.."
n=${1:-50}
cargo build --release --quiet
aag=target/release/aag

echo "## Error levels (aag demo --datasets $n --seed 1001 --level L)"
echo
printf '| Level | S(I) | S(O) | η(I) | η(O) | Site acc. raw %% | Site acc. AAG %% | Site acc. mode filter %% | Site acc. Potts %% | Boundary F1 raw | Boundary F1 AAG | Boundary F1 mode | Boundary F1 Potts | Aspect-count error raw | Aspect-count error AAG |\n'
printf '|---:|---:|---:|---:|---:|---:|---:|---:|---:|---:|---:|---:|---:|---:|---:|\n'
for level in 0.5 1 2 3; do
  out=$($aag demo --quiet --datasets "$n" --seed 1001 --level "$level")
  get() { echo "$out" | grep -F "| $1 " | head -1 | awk -F'|' '{gsub(/ /,"",$3); print $3}'; }
  printf '| %s | %s | %s | %s | %s | %s | %s | %s | %s | %s | %s | %s | %s | %s | %s |\n' "$level" \
    "$(get 'S(I)')" "$(get 'S(O)')" "$(get 'η (input data)')" "$(get 'η (output data)')" \
    "$(get 'Site accuracy, raw (%)')" "$(get 'Site accuracy, AAG (%)')" \
    "$(get 'Site accuracy, mode filter (%)')" "$(get 'Site accuracy, Potts (%)')" \
    "$(get 'Boundary F1 ±2, raw')" "$(get 'Boundary F1 ±2, AAG')" \
    "$(get 'Boundary F1 ±2, mode filter')" "$(get 'Boundary F1 ±2, Potts')" \
    "$(get 'Aspect-count error, raw')" "$(get 'Aspect-count error, AAG')"
done
echo
echo "## Decision-rule readings (aag demo --datasets $n --seed 1 --level L --decision-rule R)"
echo
printf '| Rule | Level | Site acc. AAG %% | Boundary F1 AAG | E(A) | Err. redn. %% |\n'
printf '|:---|---:|---:|---:|---:|---:|\n'
for rule in square-error assoc-weighted assoc-threshold mismatch assoc-mismatch; do
  for level in 1 2 3; do
    out=$($aag demo --quiet --datasets "$n" --seed 1 --level "$level" --decision-rule "$rule")
    get() { echo "$out" | grep -F "| $1 " | head -1 | awk -F'|' '{gsub(/ /,"",$3); print $3}'; }
    printf '| %s | %s | %s | %s | %s | %s |\n' "$rule" "$level" \
      "$(get 'Site accuracy, AAG (%)')" "$(get 'Boundary F1 ±2, AAG')" "$(get 'E(A)')" "$(get 'Err. redn. (%)')"
  done
done
echo
echo "## ASSOC row support (aag demo --datasets $n --seed 1 --level L --decision-rule assoc-mismatch --assoc-min-support K)"
echo
printf '| Support | Level | Site acc. AAG %% | Boundary F1 AAG | Err. redn. %% |\n'
printf '|---:|---:|---:|---:|---:|\n'
for k in 1 4 8 16; do
  for level in 1 2; do
    out=$($aag demo --quiet --datasets "$n" --seed 1 --level "$level" --decision-rule assoc-mismatch --assoc-min-support "$k")
    get() { echo "$out" | grep -F "| $1 " | head -1 | awk -F'|' '{gsub(/ /,"",$3); print $3}'; }
    printf '| %s | %s | %s | %s | %s |\n' "$k" "$level" "$(get 'Site accuracy, AAG (%)')" "$(get 'Boundary F1 ±2, AAG')" "$(get 'Err. redn. (%)')"
  done
done
