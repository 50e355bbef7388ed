#!/usr/bin/env bash
# Instructions executed inside the builder (`build_with`, both viewing
# spaces) by two `aag` binaries on the same fixed work, under callgrind:
# a ratio that the machine's load does not change (issue #13: the
# redesign must be no slower). One thread, so the count is repeatable.
#
#   scripts/callgrind-builders.sh OLD_AAG NEW_AAG
#
# The work: `aag demo --datasets 5` (1-DOF, 5 × 7 objects × 200 sites) and
# `aag sphere builtin` (3-DOF, the L-block at the default Q and noise
# levels). OLD_AAG is e.g. the release binary scripts/compare-outputs.sh
# builds in WORKDIR/old-tree.
set -euo pipefail
old=$(realpath "${1:?usage: scripts/callgrind-builders.sh OLD_AAG NEW_AAG}")
new=$(realpath "${2:?usage: scripts/callgrind-builders.sh OLD_AAG NEW_AAG}")
work=$(mktemp -d)
count() { # BIN NAME ARGS...
  local bin=$1 name=$2
  shift 2
  (cd "$work" && valgrind --tool=callgrind --callgrind-out-file="$work/$name.cg" \
    --toggle-collect='*build_with*' "$bin" "$@" --out "$work/$name" -q --threads 1 \
    >/dev/null 2>"$work/$name.err")
  grep -o 'Collected : [0-9]*' "$work/$name.err" | awk '{print $3}'
}
for case in "demo demo --datasets 5" "sphere sphere builtin"; do
  set -- $case
  label=$1
  shift
  o=$(count "$old" "old-$label" "$@")
  n=$(count "$new" "new-$label" "$@")
  awk -v l="$label" -v o="$o" -v n="$n" \
    'BEGIN { printf "%-7s build_with instructions: old %d, new %d, new/old %.4f\n", l, o, n, n / o }'
done
rm -rf "$work"
