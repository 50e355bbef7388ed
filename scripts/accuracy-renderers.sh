#!/usr/bin/env bash
# Accuracy of the feature detectors against the exact ground truth on both
# renderers (issue #14): our renderer (orthographic and perspective camera)
# and Mitsuba 3 (perspective), both model bases, three noise levels, each
# backend given, on a report seed, for all measured objects and for the
# left-out objects alone (never used for tuning).
#
# Usage: scripts/accuracy-renderers.sh [SEED] [STEPS] [BACKENDS] [MITSUBA]
#   SEED      data-set seed (default 2; tune on 1)
#   STEPS     turntable steps of our renders (default 50; Mitsuba's are
#             those of its set)
#   BACKENDS  space-separated, default "rust" ("rust opencv" needs a build
#             with --features opencv: set AAG to that binary)
#   MITSUBA   a set rendered by scripts/mitsuba/render.sh (MITSUBA/<model
#             base>/<level>/<object>/), default out/mitsuba-s2; when absent
#             the committed fixtures/mitsuba (low noise, JPEG) are used.
# Environment: RENDERERS (default "aag-ortho aag-persp mitsuba"), BASES
# (default "polyhedra aircraft"), POLY, AIR (objects measured, default the ones of the
# Mitsuba set: O1 O2 O4 O5 O7 O8, heli_1 plane_2 plane_3 biplane), LEFT_OUT
# (default "O4 O8 plane_3 biplane"), LEVELS (default "low medium high"), RUN=1 also builds the AAGs of each
# polyhedra set from the Rust backend's labels (what `aag run` does after
# extracting) and prints raw and AAG site accuracy against the truth.
# CONFIG=FILE passes `--config FILE` (an ExtractorConfig JSON) to every
# extraction (a candidate default measured before it is built in).
# Prints Markdown tables on standard output.
set -euo pipefail
SEED=${1:-2}
STEPS=${2:-50}
BACKENDS=${3:-rust}
MITSUBA=${4:-out/mitsuba-s2}
AAG=${AAG:-${CARGO_TARGET_DIR:-target}/release/aag}
POLY=${POLY:-O1 O2 O4 O5 O7 O8}
AIR=${AIR:-heli_1 plane_2 plane_3 biplane}
LEFT_OUT=${LEFT_OUT:-O4 O8 plane_3 biplane}
WORK=$(mktemp -d)
trap 'rm -rf "$WORK"' EXIT

# folder_of RENDERER BASE LEVEL → a folder of object folders, or nothing.
folder_of() {
  local r=$1 mb=$2 noise=$3 objs
  objs=$POLY; [ "$mb" = aircraft ] && objs=$AIR
  case "$r" in
    aag-ortho|aag-persp)
      local cam=orthographic; [ "$r" = aag-persp ] && cam=perspective
      local d="$WORK/$r-$mb-$noise"
      # shellcheck disable=SC2086
      "$AAG" -q synth $objs --camera "$cam" --steps "$STEPS" --noise "$noise" \
        --seed "$SEED" --out "$d" >/dev/null
      echo "$d";;
    mitsuba)
      if [ -d "$MITSUBA/$mb/$noise" ]; then echo "$MITSUBA/$mb/$noise"
      elif [ "$noise" = low ] && [ -d "fixtures/mitsuba/$mb" ]; then echo "fixtures/mitsuba/$mb"
      fi;;
  esac
}

score() { # LABELS_DIR renderer mb noise backend
  python3 - "$@" "$LEFT_OUT" <<'PY'
import json, sys, glob, os
d, r, mb, noise, be, left = sys.argv[1:7]
left = set(left.split())
rows = {"all": [0, [0, 0, 0], 0], "left-out": [0, [0, 0, 0], 0]}
for f in sorted(glob.glob(d + "/*.json")):
    L = json.load(open(f))
    groups = ["all"] + (["left-out"] if L["object"] in left else [])
    for s, t in zip(L["sites"], L["truth"]):
        if s is None:
            continue
        for g in groups:
            row = rows[g]
            row[0] += 1
            for k in range(3):
                row[1][k] += s[k] == t[k]
            row[2] += s == t
for g, (n, ok, whole) in rows.items():
    if n == 0:
        continue
    pc = lambda x: f"{100.0 * x / n:.1f}"
    print(f"| {r} | {mb} | {noise} | {be} | {g} | {pc(ok[0])} | {pc(ok[1])} | {pc(ok[2])} | {pc(whole)} | {n} |")
PY
}

echo "| renderer | model base | noise | backend | objects | h % | v % | c/r % | whole % | sites |"
echo "|---|---|---|---|---|---|---|---|---|---|"
RUNS=()
for r in ${RENDERERS:-aag-ortho aag-persp mitsuba}; do
  for mb in ${BASES:-polyhedra aircraft}; do
    feats=hvc; [ "$mb" = polyhedra ] && feats=hvr
    for noise in ${LEVELS:-low medium high}; do
      dir=$(folder_of "$r" "$mb" "$noise")
      [ -n "$dir" ] || continue
      for be in $BACKENDS; do
        out="$WORK/labels-$r-$mb-$noise-$be"
        for obj in "$dir"/*/; do
          o=$(basename "$obj")
          [ -f "$obj/truth.json" ] || continue
          "$AAG" -q extract "$obj" --features "$feats" --backend "$be" \
            ${CONFIG:+--config "$CONFIG"} --truth "$obj/truth.json" --out "$out/$o.json"
        done
        score "$out" "$r" "$mb" "$noise" "$be"
      done
      [ "$mb" = polyhedra ] && RUNS+=("$r|$noise|$WORK/labels-$r-$mb-$noise-rust")
    done
  done
done

if [ "${RUN:-0}" = 1 ]; then
  echo
  echo "| renderer | noise | raw site accuracy % | AAG site accuracy % | objects |"
  echo "|---|---|---|---|---|"
  for entry in "${RUNS[@]}"; do
    IFS='|' read -r r noise labels <<<"$entry"
    # `aag run` is extract + build: build the labels extracted above.
    "$AAG" -q build "$labels"/*.json --out "$WORK/run-$r-$noise" --no-report >/dev/null
    python3 - "$WORK/run-$r-$noise/summary.json" "$r" "$noise" <<'PY'
import json, sys
s = json.load(open(sys.argv[1]))
t = s["model_base"]["truth"]
print(f"| {sys.argv[2]} | {sys.argv[3]} | {t['accuracy_raw']:.1f} | {t['accuracy_out']:.1f} | {len(s['objects'])} |")
PY
  done
fi
