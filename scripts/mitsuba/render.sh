#!/usr/bin/env bash
# Renders the Mitsuba 3 development sets (issue #14): aag's built-in models
# on a turntable, perspective camera, area lights, textured floor, coloured
# paint, sensor noise at three levels, with aag's ground truth (our
# geometry, the same camera, the contrast rule read from Mitsuba's
# noise-free face shades). See docs/synth.md, "A second renderer".
#
# Usage: scripts/mitsuba/render.sh OUT [SEED] [STEPS] [OBJECTS...]
#   OUT      output folder: OUT/<model base>/<level>/<object>/img_000.png,
#            truth.json, OUT/<model base>/<level>/manifest.json,
#            OUT/<model base>/shades/<object>/shades.json
#   SEED     data-set seed (default 2, a report seed; tune on 1)
#   STEPS    turntable steps (default 200: the full sets)
#   OBJECTS  default: every object of both model bases
# Environment: THREADS (Mitsuba's render threads, default 1), SPP (16),
# LEVELS (low,medium,high), AAG (the aag binary; built if unset).
# About 2.5 s per view on one idle core at 320x240 and 16 spp.
set -euo pipefail
OUT=${1:?usage: scripts/mitsuba/render.sh OUT [SEED] [STEPS] [OBJECTS...]}
SEED=${2:-2}
STEPS=${3:-200}
shift $(( $# < 3 ? $# : 3 ))
HERE=$(cd "$(dirname "$0")" && pwd)
ROOT=$(cd "$HERE/../.." && pwd)
if ! python3 -c "import mitsuba, numpy, PIL" 2>/dev/null; then
  pip install -q -r "$HERE/requirements.txt"
fi
if [ -z "${AAG:-}" ]; then
  (cd "$ROOT" && cargo build --release -q)
  AAG="$ROOT/target/release/aag"
fi
POLY=(O1 O2 O3 O4 O5 O6 O7 O8)
AIR=(heli_1 heli_2 plane_1 plane_2 plane_3 plane_4 biplane)
if [ $# -gt 0 ]; then
  POLY=(); AIR=()
  for o in "$@"; do
    case "$o" in O[0-9]*) POLY+=("$o");; *) AIR+=("$o");; esac
  done
fi
run() { # base objects...
  local base=$1; shift
  [ $# -eq 0 ] && return 0
  python3 "$HERE/render.py" "$@" --aag "$AAG" --out "$OUT/$base" --steps "$STEPS" \
    --seed "$SEED" --spp "${SPP:-16}" --threads "${THREADS:-1}" \
    --levels "${LEVELS:-low,medium,high}"
}
run polyhedra "${POLY[@]}"
run aircraft "${AIR[@]}"
