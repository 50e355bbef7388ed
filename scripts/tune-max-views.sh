#!/usr/bin/env bash
# The recognition view budget (--max-views, recognize::planner::DEFAULT_MAX_VIEWS)
# chosen on the tuning seed (never Table IV's reported seed 1): one run of
# TRIALS trials with budget MAX gives every smaller budget k, since a trial's
# views do not depend on the budget (it only stops the trial). Prints, per
# knowledge base and budget, the trials decided right, decided wrong and not
# decided within k views, and the mean views.
#
# Usage: scripts/tune-max-views.sh [TRIALS] [SEED] [MAX] [OUT.jsonl] [BASE]
#   BASE: builtin:aircraft (default) or builtin:polyhedra
#   AAG=path/to/aag (default: target/release/aag, built if missing)
set -euo pipefail
TRIALS=${1:-100}
SEED=${2:-1000}
MAX=${3:-12}
OUT=${4:-max-views.jsonl}
BASE=${5:-builtin:aircraft}
AAG=${AAG:-target/release/aag}
if [ ! -x "$AAG" ]; then
  cargo build --release --quiet
fi
"$AAG" --threads 1 recognize --model-base "$BASE" --knowledge both --trials "$TRIALS" \
  --seed "$SEED" --max-views "$MAX" --out "$OUT" -q >/dev/null
python3 - "$OUT" "$MAX" <<'PY'
import json, sys
recs = [json.loads(l) for l in open(sys.argv[1]) if l.startswith('{"trial"')]
for kind in ("raw", "aag"):
    rs = [r for r in recs if r["knowledge"] == kind]
    for k in range(1, int(sys.argv[2]) + 1):
        dec = [r for r in rs if r["decided"] and r["views"] <= k]
        right = sum(r["correct"] for r in dec)
        views = sum(min(r["views"], k) for r in rs) / max(len(rs), 1)
        print(f"{kind} budget {k:2d}: right {right} wrong {len(dec) - right} "
              f"undecided {len(rs) - len(dec)} views {views:.2f}")
PY
