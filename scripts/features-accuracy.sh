#!/usr/bin/env bash
# Accuracy of the feature detectors against the renderer's exact ground
# truth: per feature and for the whole class-candidate, on both synthetic
# model bases, at three noise levels, for each backend built in.
#
# Usage: scripts/features-accuracy.sh [SEED] [STEPS] [BACKENDS]
#   SEED      data-set seed (default 2; defaults were tuned on seed 1)
#   STEPS     turntable steps per object (default 50)
#   BACKENDS  space-separated, default "rust" ("rust opencv" needs a build
#             with --features opencv: set AAG to that binary)
# Set CONFIG to a detector configuration (JSON file of ExtractorConfig) to
# measure other values than the defaults.
# Prints a Markdown table on standard output.
set -euo pipefail
SEED=${1:-2}
STEPS=${2:-50}
BACKENDS=${3:-rust}
AAG=${AAG:-${CARGO_TARGET_DIR:-target}/release/aag}
CONFIG_ARGS=()
[ -n "${CONFIG:-}" ] && CONFIG_ARGS=(--config "$CONFIG")
WORK=$(mktemp -d)
trap 'rm -rf "$WORK"' EXIT

echo "| model base | noise | backend | h % | v % | c/r % | whole % | sites |"
echo "|---|---|---|---|---|---|---|---|"
for mb in aircraft polyhedra; do
  feats=hvc; [ "$mb" = polyhedra ] && feats=hvr
  for noise in low medium high; do
    "$AAG" -q synth "$mb" --steps "$STEPS" --noise "$noise" --seed "$SEED" --out "$WORK/$mb-$noise"
    for be in $BACKENDS; do
      for obj in "$WORK/$mb-$noise"/*/; do
        o=$(basename "$obj")
        "$AAG" -q extract "$obj" --features "$feats" --backend "$be" \
          --truth "$obj/truth.json" "${CONFIG_ARGS[@]}" --out "$WORK/out-$mb-$noise-$be/$o.json"
      done
      python3 - "$WORK/out-$mb-$noise-$be" "$mb" "$noise" "$be" <<'PY'
import json, sys, glob
d, mb, noise, be = sys.argv[1:5]
n = 0; ok = [0, 0, 0]; whole = 0
for f in sorted(glob.glob(d + "/*.json")):
    L = json.load(open(f))
    for s, t in zip(L["sites"], L["truth"]):
        if s is None:
            continue
        n += 1
        for k in range(3):
            ok[k] += s[k] == t[k]
        whole += s == t
pc = lambda x: f"{100.0 * x / max(n, 1):.1f}"
print(f"| {mb} | {noise} | {be} | {pc(ok[0])} | {pc(ok[1])} | {pc(ok[2])} | {pc(whole)} | {n} |")
PY
    done
  done
done
