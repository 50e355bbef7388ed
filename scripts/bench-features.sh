#!/usr/bin/env bash
# Side-by-side benchmark of the two feature backends on the same images:
# criterion medians per image for each backend (and the pure-Rust stages),
# then the wall time of `aag extract` on the same 200 rendered views with
# each backend. Needs libopencv-dev clang libclang-dev for the OpenCV side.
#
# Usage: scripts/bench-features.sh
set -euo pipefail
cargo bench --bench features --features opencv -- --noplot
cargo build --release --features opencv
AAG=target/release/aag
WORK=$(mktemp -d)
trap 'rm -rf "$WORK"' EXIT
"$AAG" -q synth plane_2 --steps 200 --noise medium --seed 1 --out "$WORK/mb"
for be in rust opencv; do
  start=$(date +%s.%N)
  "$AAG" -q --threads 1 extract "$WORK/mb/plane_2" --features hvc --backend "$be" --out "$WORK/$be.json"
  end=$(date +%s.%N)
  echo "$be: $(echo "($end - $start) * 1000 / 200" | bc -l | cut -c1-6) ms per image (1 thread, 200 images incl. decoding)"
done
