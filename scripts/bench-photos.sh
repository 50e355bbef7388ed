#!/usr/bin/env bash
# Full-size photos through `aag run` (issue #16, item 3): N JPEGs of
# 4000×3000 (default 200, one turntable turn) made from rendered views of
# Model Base I's plane_2 (`aag synth` at 640×480, medium noise, then
# upscaled to 4000×3000 and saved as JPEG quality 90 by examples/large_jpegs.rs — not kept in git),
# then `aag run` on the folder at the default --work-size (640: DCT-domain
# downscaled decoding, detection at 640×480), timed by `/usr/bin/time -v`:
# wall time and peak resident memory. Targets: ≤ 15 s wall and ≤ 1 GiB on
# two cores. docs/features.md ("Speed") has the figures.
#
# Usage: scripts/bench-photos.sh [N] [WORK]
#   N      images (default 200)
#   WORK   scratch folder (default /tmp/aag-photos; the photos are kept
#          there between runs and remade only when missing)
#   AAG=path/to/aag (default: target/release/aag, built if missing)
#   THREADS=2 worker threads of the timed run
# The JPEGs are written by examples/large_jpegs.rs (triangle upscale,
# the image crate's JPEG encoder).
set -euo pipefail
N=${1:-200}
WORK=${2:-/tmp/aag-photos}
AAG=${AAG:-target/release/aag}
THREADS=${THREADS:-2}
if [ ! -x "$AAG" ]; then
  cargo build --release --quiet --bin aag
fi
PHOTOS="$WORK/photos-$N/plane_2"
if [ "$(find "$PHOTOS" -name '*.jpg' 2>/dev/null | wc -l)" -ne "$N" ]; then
  rm -rf "$WORK/synth-$N" "$PHOTOS"
  mkdir -p "$PHOTOS"
  "$AAG" -q synth plane_2 --size 640x480 --steps "$N" --noise medium --seed 1 --out "$WORK/synth-$N"
  cargo run --release --quiet --example large_jpegs -- "$WORK/synth-$N/plane_2" "$PHOTOS" 4000x3000 90
fi
echo "$(find "$PHOTOS" -name '*.jpg' | wc -l) JPEGs of 4000x3000, $(du -sh "$PHOTOS" | cut -f1) in $PHOTOS"
rm -rf "$WORK/out"
/usr/bin/time -v "$AAG" --threads "$THREADS" -q run "$PHOTOS" --features hvc --no-report --out "$WORK/out" 2> "$WORK/time.txt"
grep -E "Elapsed \(wall clock\)|Maximum resident set size|User time|System time|Percent of CPU" "$WORK/time.txt"
