#!/usr/bin/env bash
# Memory traffic of one 1-DOF build in two `builder` bench executables,
# by valgrind's cache simulation (callgrind --cache-sim=yes): data reads
# and writes, D1 and last-level misses per `build_model_base` call. Like
# instruction counts, these do not change with the machine's load (issue
# #16: the per-site cost and the wall time at 10⁶ sites).
#
#   scripts/cachesim-builder.sh OLD_BENCH NEW_BENCH SITES...
#   scripts/cachesim-builder.sh /tmp/redesign-bb/bin/old-builder \
#       /tmp/redesign-bb/bin/new-builder 1000 100000 1000000
#
# OLD_BENCH and NEW_BENCH are `builder` bench executables (e.g. the ones
# scripts/bench-builders.sh keeps in WORKDIR/bin). Each runs criterion's
# `build_1dof/SITES` with `--profile-time 1`, collecting only inside
# build_model_base; the totals are divided by the calls made. The
# simulated caches are valgrind's defaults for this machine (its D1 and
# LL sizes). Needs valgrind; page faults are not simulated
# (examples/build_memory.rs counts them).
set -euo pipefail
usage="usage: scripts/cachesim-builder.sh OLD_BENCH NEW_BENCH SITES..."
old=$(realpath "${1:?$usage}")
new=$(realpath "${2:?$usage}")
shift 2
[[ $# -gt 0 ]] || { echo "$usage" >&2; exit 2; }
work=$(mktemp -d)
fn=aag::aag::build_model_base
printf '%-4s %9s %12s %12s %12s %11s %11s %11s %11s\n' side sites "Ir/call" "Dr/call" "Dw/call" \
  "D1mr/call" "D1mw/call" "LLdr/call" "LLdw/call"
for sites in "$@"; do
  for side in old new; do
    exe=$old
    [[ $side == new ]] && exe=$new
    out="$work/$side-$sites.cg"
    valgrind --tool=callgrind --cache-sim=yes --callgrind-out-file="$out" \
      --toggle-collect="$fn" "$exe" --bench --profile-time 1 "^build_1dof/$sites\$" \
      >/dev/null 2>"$out.err"
    # Events: Ir Dr Dw I1mr D1mr D1mw ILmr DLmr DLmw (summed over every
    # process part: criterion may fork).
    read -r -a tot < <(grep -h 'Collected :' "$out.err" | awk '
      { for (i = 4; i <= NF; i++) s[i] += $i; n = NF }
      END { for (i = 4; i <= n; i++) printf "%d ", s[i]; print "" }')
    id=$(grep -m1 -F " $fn" "$out" | grep -o '^c\?fn=([0-9]*)' | grep -o '([0-9]*)' || true)
    calls=$(awk -v id="$id" '
      index($0, "cfn=" id) == 1 && (length($0) == length("cfn=" id) || substr($0, length("cfn=" id) + 1, 1) == " ") {
        getline; split($0, a, "="); split(a[2], c, " "); calls += c[1]
      }
      END { print calls + 0 }' "$out")
    if [[ $calls -eq 0 ]]; then
      echo "$side $sites: no call of $fn found" >&2
      continue
    fi
    printf '%-4s %9s' "$side" "$sites"
    for i in 0 1 2 4 5 7 8; do
      printf ' %11.0f' "$(echo "${tot[$i]} / $calls" | bc -l)"
    done
    echo
  done
done
rm -rf "$work"
