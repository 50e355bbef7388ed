#!/usr/bin/env bash
# Table IV (paper Section V): recognition with raw aspect data against AAGs,
# Model Base II and I, beside the paper's numbers. Renders both built-in
# model bases (200 steps, 320x240, medium noise, build seed 0), builds the
# AAGs, then runs the same TRIALS trials (seed SEED) with each knowledge
# base. Writes OUT/table-iv.md, OUT/table-iv.json and the per-trial records
# OUT/trials-<base>-<raw|aag>.jsonl.
#
# Usage: scripts/table-iv.sh [TRIALS] [SEED] [OUT]
#   AAG=path/to/aag (default: target/release/aag, built if missing)
set -euo pipefail
TRIALS=${1:-100}
SEED=${2:-1}
OUT=${3:-table-iv}
AAG=${AAG:-target/release/aag}
if [ ! -x "$AAG" ]; then
  cargo build --release --quiet
fi
"$AAG" recognize --table-iv --trials "$TRIALS" --seed "$SEED" --out "$OUT" --quiet
