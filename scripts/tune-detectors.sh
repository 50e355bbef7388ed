#!/usr/bin/env bash
# The seed-1 tuning score of a detector configuration (issue #14): whole-
# vector and per-feature accuracy on the five tuning sets, and their sum
# (the choice rule of docs/features.md): Mitsuba polyhedra O1 O2 O3 O5 O6 O7
# and aircraft heli_2 plane_1 (a set rendered by
# `LEVELS=low scripts/mitsuba/render.sh MITS 1 20 O1 O3 O6 O2 O5 O7 heli_2 plane_1`),
# ours orthographic and perspective polyhedra O1 O2 O3 O5 O6 O7 and
# perspective aircraft heli_1 heli_2 plane_1 plane_2, 20 views, low noise.
# Never the report seed (2) or the left-out objects (O4 O8 plane_3 biplane).
#
# Usage: scripts/tune-detectors.sh MITS [CONFIG.json]
# Environment: AAG (default target/release/aag), BACKEND (rust), NOISE (low).
set -euo pipefail
MITS=${1:?usage: scripts/tune-detectors.sh MITS [CONFIG.json]}
CFG=${2:-}
AAG=${AAG:-target/release/aag}
BE=${BACKEND:-rust}
NOISE=${NOISE:-low}
WORK=$(mktemp -d)
trap 'rm -rf "$WORK"' EXIT
POLY="O1 O2 O3 O5 O6 O7"
# shellcheck disable=SC2086
"$AAG" -q synth $POLY --camera orthographic --steps 20 --noise "$NOISE" --seed 1 --out "$WORK/ortho-poly" >/dev/null
# shellcheck disable=SC2086
"$AAG" -q synth $POLY --camera perspective --steps 20 --noise "$NOISE" --seed 1 --out "$WORK/persp-poly" >/dev/null
"$AAG" -q synth heli_1 heli_2 plane_1 plane_2 --camera perspective --steps 20 --noise "$NOISE" \
  --seed 1 --out "$WORK/persp-air" >/dev/null
line=${CFG:-defaults}
sum=0
for s in "mits-poly:$MITS/polyhedra/$NOISE:hvr" "mits-air:$MITS/aircraft/$NOISE:hvc" \
  "ortho-poly:$WORK/ortho-poly:hvr" "persp-poly:$WORK/persp-poly:hvr" "persp-air:$WORK/persp-air:hvc"; do
  IFS=: read -r name dir f <<<"$s"
  out="$WORK/labels/$name"
  mkdir -p "$out"
  for o in "$dir"/*/; do
    [ -f "$o/truth.json" ] || continue
    "$AAG" -q extract "$o" --features "$f" --backend "$BE" ${CFG:+--config "$CFG"} \
      --truth "$o/truth.json" --out "$out/$(basename "$o").json"
  done
  r=$(python3 - "$out" <<'PY'
import glob, json, sys
n = w = 0
ok = [0, 0, 0]
for f in glob.glob(sys.argv[1] + "/*.json"):
    L = json.load(open(f))
    for s, t in zip(L["sites"], L["truth"]):
        n += 1
        w += s == t
        for k in range(3):
            ok[k] += s[k] == t[k]
print(f"{100 * w / n:.1f} ({' '.join(f'{100 * x / n:.1f}' for x in ok)})")
PY
)
  line="$line | $name $r"
  sum=$(python3 -c "print(round($sum + ${r%% *}, 1))")
done
echo "$line | sum $sum"
