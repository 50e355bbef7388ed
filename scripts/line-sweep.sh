#!/usr/bin/env bash
# The measurement behind the line defaults (`min_line_length_px`,
# `line_end_extension_px`): per-feature exact-count accuracy of h and v on
# rendered views of both model bases, and the number of truth aspects an
# aircraft keeps, over a grid of the two values. Run on the tuning seed
# (1); scripts/features-accuracy.sh reports the chosen defaults on seed 2.
#
# Usage: scripts/line-sweep.sh [SEED] [STEPS] [NOISE] [LENGTHS] [EXTENSIONS]
#   defaults: 1 20 medium "18 25 30 35 40" "0 1 2 3"
# Prints a Markdown table on standard output.
set -euo pipefail
SEED=${1:-1}
STEPS=${2:-20}
NOISE=${3:-medium}
LENGTHS=${4:-18 25 30 35 40}
EXTS=${5:-0 1 2 3}
cargo build --release -q --example line_diagnosis --bin aag
DIAG=${CARGO_TARGET_DIR:-target}/release/examples/line_diagnosis
AAG=${CARGO_TARGET_DIR:-target}/release/aag
WORK=$(mktemp -d)
trap 'rm -rf "$WORK"' EXIT
echo "| min length px | end extension px | aircraft h % | aircraft v % | polyhedra h % | polyhedra v % | aircraft truth aspects (200 steps) |"
echo "|---|---|---|---|---|---|---|"
for L in $LENGTHS; do
  echo "{\"min_line_length_px\": $L}" > "$WORK/det.json"
  "$AAG" -q synth aircraft --steps 200 --no-images --detector "$WORK/det.json" --out "$WORK/truth-$L"
  aspects=$(python3 - "$WORK/truth-$L" <<'PY'
import json, glob, sys
runs = []
for f in sorted(glob.glob(sys.argv[1] + "/*/truth.json")):
    t = json.load(open(f))["truth"]
    runs.append(max(1, sum(t[i] != t[i - 1] for i in range(len(t)))))
print(f"{sum(runs) / len(runs):.1f}")
PY
)
  for E in $EXTS; do
    cfg="{\"detector\":{\"min_line_length_px\":$L},\"tuning\":{\"line_end_extension_px\":$E}}"
    a=$(DIAG_CONFIG="$cfg" "$DIAG" aircraft "$STEPS" "$SEED" "$NOISE" | grep '^sites' | sed -E 's/.*h exact ([0-9.]+)%  v exact ([0-9.]+)%/\1 | \2/')
    p=$(DIAG_CONFIG="$cfg" "$DIAG" polyhedra "$STEPS" "$SEED" "$NOISE" | grep '^sites' | sed -E 's/.*h exact ([0-9.]+)%  v exact ([0-9.]+)%/\1 | \2/')
    echo "| $L | $E | $a | $p | $aspects |"
  done
done
