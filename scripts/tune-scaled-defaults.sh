#!/bin/sh
# The evidence for the builder's scaled defaults (docs/algorithm.md,
# "Defaults that scale with the sampling"): Model Bases I and II rendered at
# 36, 50, 100 and 200 steps (tuning seeds 1000001..1000002, report seeds
# 1..4, the tables' noise scales 2 and 1.75, 160×120), the simulator at the
# same site counts, then the `scale` mode of examples/tune_builder.rs.
# Usage: scripts/tune-scaled-defaults.sh [OUT_DIR]   (≈ 10 CPU-minutes)
set -eu
OUT=${1:-/tmp/aag-scaled-defaults}
mkdir -p "$OUT"
cargo build --release --example tune_builder
EX=target/release/examples/tune_builder
PAIRS=""
for st in 36 50 100 200; do
  for b in "aircraft 2" "polyhedra 1.75"; do
    set -- $b
    [ -f "$OUT/$1_${st}_tune.json" ] || STEPS=$st $EX render "$1" "$2" 1000001 2 "$OUT/$1_${st}_tune.json"
    [ -f "$OUT/$1_${st}_rep.json" ] || STEPS=$st $EX render "$1" "$2" 1 4 "$OUT/$1_${st}_rep.json"
    PAIRS="$PAIRS $OUT/$1_${st}_tune.json:$OUT/$1_${st}_rep.json"
  done
done
$EX scale $PAIRS sim36 sim50 sim100 sim200 | tee "$OUT/scale.txt" | grep -v '^tuning'
