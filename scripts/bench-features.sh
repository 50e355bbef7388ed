#!/usr/bin/env bash
# Side-by-side benchmark of the two feature backends on the same images,
# in one run:
#  1. both backends on the same 200 rendered views of plane_2 (hvc) and O6
#     (hvr), medium noise, seed 1, at 320x240 and at 640x480 (detector
#     lengths x2): median time per image (best of 3 runs per image, one
#     thread for both backends, decoded colour images), the rust/opencv
#     ratio, and each backend's accuracy against the exact truth on those
#     views;
#  2. the wall time of `aag extract` (PNG decoding included) on the same
#     200 views at both sizes with each backend, one thread (at 640x480
#     with the configuration as given: `aag extract` scales it only above
#     --work-size).
# Needs libopencv-dev clang libclang-dev for the OpenCV side. Uses
# CARGO_TARGET_DIR when set. Pass --criterion to add the criterion stage
# medians (slow).
#
# Usage: scripts/bench-features.sh [--criterion]
set -euo pipefail
TARGET=${CARGO_TARGET_DIR:-target}
# One thread for OpenCV too (its parallel_for would otherwise use every
# core, and the Rust backend runs on one): OpenCV reads this at start-up.
export OPENCV_FOR_THREADS_NUM=${OPENCV_FOR_THREADS_NUM:-1}
cargo bench --bench features --features opencv -- --side-by-side
if [ "${1:-}" = "--criterion" ]; then
  cargo bench --bench features --features opencv -- --noplot --warm-up-time 1 --measurement-time 3
fi
cargo build --release --features opencv --bin aag
AAG=$TARGET/release/aag
WORK=$(mktemp -d)
trap 'rm -rf "$WORK"' EXIT
for size in 320x240 640x480; do
  d="$WORK/mb-$size"
  "$AAG" -q synth plane_2 --size "$size" --steps 200 --noise medium --seed 1 --out "$d"
  "$AAG" -q synth O6 --size "$size" --steps 200 --noise medium --seed 1 --out "$d-2" && mv "$d-2/O6" "$d/O6"
  for obj in plane_2:hvc O6:hvr; do
    o=${obj%%:*}; f=${obj##*:}
    for be in rust opencv; do
      start=$(date +%s%N)
      "$AAG" -q --threads 1 extract "$d/$o" --features "$f" --backend "$be" --out "$WORK/$o-$size-$be.json"
      end=$(date +%s%N)
      echo "aag extract $o ($f) $size $be: $(( (end - start) / 200000 )) µs per image (wall, 1 thread, 200 PNGs incl. decoding)"
    done
  done
done
