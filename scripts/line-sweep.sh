#!/usr/bin/env bash
# The measurement behind the line defaults: exact-count accuracy of h and v
# on rendered views of both model bases at three noise levels, and the
# number of truth aspects an aircraft keeps over 200 steps, for a list of
# detector configurations (JSON of `ExtractorConfig`, overriding the
# defaults). Run on the tuning seed (1); scripts/features-accuracy.sh
# reports the chosen defaults on seed 2.
#
# Usage: scripts/line-sweep.sh [SEED] [STEPS] [CONFIG...]
#   defaults: seed 1, 20 steps, and the steps from the session-2 lines to
#   today's defaults (see docs/features.md).
# Prints a Markdown table on standard output.
set -euo pipefail
SEED=${1:-1}
STEPS=${2:-20}
shift $(( $# > 2 ? 2 : $# ))
if [ $# -eq 0 ]; then
  set -- \
    '{"detector":{"min_line_length_px":18,"line_merge_distance_px":3.5},"tuning":{"line_end_extension_px":0,"line_walk_gap_px":4}}' \
    '{"detector":{"line_merge_distance_px":3.5},"tuning":{"line_end_extension_px":0,"line_walk_gap_px":4}}' \
    '{"detector":{"line_merge_distance_px":3.5},"tuning":{"line_walk_gap_px":4}}' \
    '{"detector":{"line_merge_distance_px":3.5}}' \
    '{}' \
    '{"detector":{"min_line_length_px":25}}' \
    '{"detector":{"min_line_length_px":35}}'
fi
cargo build --release -q --example line_diagnosis --bin aag
DIAG=${CARGO_TARGET_DIR:-target}/release/examples/line_diagnosis
AAG=${CARGO_TARGET_DIR:-target}/release/aag
WORK=$(mktemp -d)
trap 'rm -rf "$WORK"' EXIT
echo "| config (overrides of the defaults) | noise | aircraft h % | aircraft v % | polyhedra h % | polyhedra v % | aircraft truth aspects |"
echo "|---|---|---|---|---|---|---|"
for cfg in "$@"; do
  python3 -c 'import json,sys; print(json.dumps(json.loads(sys.argv[1]).get("detector", {})))' "$cfg" > "$WORK/det.json"
  rm -rf "$WORK/truth"
  "$AAG" -q synth aircraft --steps 200 --no-images --detector "$WORK/det.json" --out "$WORK/truth"
  aspects=$(python3 - "$WORK/truth" <<'PY'
import json, glob, sys
runs = []
for f in sorted(glob.glob(sys.argv[1] + "/*/truth.json")):
    t = json.load(open(f))["truth"]
    runs.append(max(1, sum(t[i] != t[i - 1] for i in range(len(t)))))
print(f"{sum(runs) / len(runs):.1f}")
PY
)
  for noise in low medium high; do
    a=$(DIAG_CONFIG="$cfg" "$DIAG" aircraft "$STEPS" "$SEED" "$noise" | grep '^sites' | sed -E 's/.*h exact ([0-9.]+)%  v exact ([0-9.]+)%/\1 | \2/')
    p=$(DIAG_CONFIG="$cfg" "$DIAG" polyhedra "$STEPS" "$SEED" "$noise" | grep '^sites' | sed -E 's/.*h exact ([0-9.]+)%  v exact ([0-9.]+)%/\1 | \2/')
    echo "| \`$cfg\` | $noise | $a | $p | $aspects |"
  done
done
