#!/usr/bin/env bash
# Chooses the baselines' parameters on the tuning seeds (1..50 of the demo
# simulator, level 1): the mode filter's window w and the Potts model's λ.
# The chosen values are the defaults in src/baseline/mod.rs; results are
# reported on other seeds (scripts/results-1dof.sh uses 1001..1050).
set -euo pipefail
cd "$(dirname "$0")/.."
cargo build --release --quiet
aag=target/release/aag
echo "| w | Site acc. mode filter % | Boundary F1 mode filter |"
echo "|---:|---:|---:|"
for w in 3 5 7 9 11 13 15; do
  $aag demo --quiet --datasets 50 --seed 1 --mode-window $w | awk -F'|' -v w=$w '/mode filter/ {gsub(/ /,"",$3); v[++n]=$3} END {printf "| %s | %s | %s |\n", w, v[1], v[2]}'
done
echo
echo "| λ | Site acc. Potts % | Boundary F1 Potts |"
echo "|---:|---:|---:|"
for l in 1 1.5 2 2.5 3 3.5 4 5; do
  $aag demo --quiet --datasets 50 --seed 1 --potts-lambda $l | awk -F'|' -v l=$l '/Potts/ {gsub(/ /,"",$3); v[++n]=$3} END {printf "| %s | %s | %s |\n", l, v[1], v[2]}'
done
