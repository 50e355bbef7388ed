#!/usr/bin/env bash
# Whole-view cost of two `aag` binaries side by side, in one run (issue
# #16): each round runs the same reduced `aag tables` with every view
# re-shaded (`--shading-variants 0`: shading + sensor model + extraction
# per view, as `synth::render_view` + `features::detect`), one thread,
# 320×240, first with OLD then with NEW, and prints the ms per view that
# `aag tables` reports for Model Base I (aircraft, ⟨h v c⟩) and II
# (polyhedra, ⟨h v r⟩). Alternating the binaries keeps a loaded machine's
# drift out of the ratio.
#
#   scripts/bench-view-pair.sh OLD_AAG NEW_AAG [ROUNDS] [STEPS] [SIZE]
#
# Defaults: 3 rounds, 40 steps (280 aircraft and 320 polyhedra views per
# run), 320x240.
set -euo pipefail
old=${1:?usage: scripts/bench-view-pair.sh OLD_AAG NEW_AAG [ROUNDS] [STEPS] [SIZE]}
new=${2:?usage: scripts/bench-view-pair.sh OLD_AAG NEW_AAG [ROUNDS] [STEPS] [SIZE]}
rounds=${3:-3}
steps=${4:-40}
size=${5:-320x240}
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
printf '| round | binary | MB I ms/view | MB II ms/view |\n|---|---|---:|---:|\n'
for r in $(seq 1 "$rounds"); do
  for side in old new; do
    bin=$old
    [[ $side == new ]] && bin=$new
    out=$("$bin" tables -q --threads 1 --size "$size" --datasets-i 1 --datasets-ii 1 \
      --tuning-datasets 1 --steps "$steps" --shading-variants 0 --skip iii --no-report \
      --out "$tmp/$side-$r")
    mb1=$(sed -n 's/^Model Base I: .*(\([0-9.]*\) ms\/view wall).*/\1/p' <<<"$out")
    mb2=$(sed -n 's/^Model Base II: .*(\([0-9.]*\) ms\/view wall).*/\1/p' <<<"$out")
    printf '| %s | %s | %s | %s |\n' "$r" "$side" "$mb1" "$mb2"
  done
done
