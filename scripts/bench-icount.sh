#!/usr/bin/env bash
# Instruction counts per call of one function inside a criterion benchmark,
# under valgrind's callgrind: repeatable on a loaded machine, where wall
# times are not (issue #16).
#
#   scripts/bench-icount.sh BENCH FUNCTION FILTER...
#   scripts/bench-icount.sh builder aag::aag::build_model_base \
#       build_1dof/1000 build_1dof/10000 build_1dof/1000000
#
# Builds `cargo bench --bench BENCH`, runs each criterion FILTER (an exact
# benchmark id) with `--profile-time 1` under callgrind collecting only
# inside FUNCTION (a demangled name, as callgrind_annotate prints it), and
# prints the calls made and the instructions per call. Needs valgrind.
# With ICOUNT_EXE=PATH set, runs that bench executable instead of building
# one (a binary of another commit kept aside, for before/after figures).
# With ICOUNT_STAGES=N set, also prints the N costliest `aag::` functions
# inside FUNCTION, inclusive, in instructions per call of FUNCTION (the
# per-stage tables of docs/results.md).
set -euo pipefail
bench=${1:?usage: scripts/bench-icount.sh BENCH FUNCTION FILTER...}
fn=${2:?usage: scripts/bench-icount.sh BENCH FUNCTION FILTER...}
shift 2
root=$(cd "$(dirname "$0")/.." && pwd)
if [[ -n "${ICOUNT_EXE:-}" ]]; then
  # A bench executable built before (another commit's, kept aside).
  exe=$(realpath "$ICOUNT_EXE")
else
  exe=$root/$(cd "$root" && cargo bench --no-run --bench "$bench" 2>&1 |
    sed -n "s/.*Executable benches\/$bench.rs (\(.*\))/\1/p" | tail -1)
fi
[[ -f "$exe" && -x "$exe" ]] || { echo "no bench executable for $bench" >&2; exit 1; }
for f in "$@"; do
  out=$(mktemp)
  (cd "$root" && valgrind --tool=callgrind --callgrind-out-file="$out" \
    --toggle-collect="$fn" "$exe" --bench --profile-time 1 "^$f\$" >/dev/null 2>&1)
  # The function's id: the first `fn=(id) NAME` or `cfn=(id) NAME` line
  # naming exactly FUNCTION (not a longer name it is a prefix of, such as
  # aag::features::detect_planes_rust for aag::features::detect).
  id=$(awk -v fn="$fn" '/^c?fn=\([0-9]+\) / { sp = index($0, " ");
    if (substr($0, sp + 1) == fn) { print substr($0, index($0, "("), sp - index($0, "(")); exit } }' "$out")
  awk -v id="$id" -v f="$f" '
    index($0, "cfn=" id) == 1 && (length($0) == length("cfn=" id) || substr($0, length("cfn=" id) + 1, 1) == " ") {
      getline; split($0, a, "="); split(a[2], c, " "); calls += c[1]
      getline; split($0, b, " "); ir += b[2]
    }
    END { if (calls) printf "%s: %d calls, %.0f instructions per call\n", f, calls, ir / calls
          else printf "%s: no call of the function found\n", f }' "$out"
  if [[ -n "${ICOUNT_STAGES:-}" ]]; then
    calls=$(awk -v id="$id" '
      index($0, "cfn=" id) == 1 && (length($0) == length("cfn=" id) || substr($0, length("cfn=" id) + 1, 1) == " ") {
        getline; split($0, a, "="); split(a[2], c, " "); calls += c[1] }
      END { print calls + 0 }' "$out")
    callgrind_annotate --inclusive=yes "$out" 2>/dev/null |
      sed -n 's/^ *\([0-9,]*\) ([^)]*) *???:\(aag::[^ ]*\).*/\1 \2/p' | head -n "$ICOUNT_STAGES" |
      awk -v calls="$calls" '{ gsub(",", "", $1); if (calls > 0) printf "  %8.2f M  %s\n", $1 / calls / 1e6, $2 }'
  fi
  rm -f "$out"
done
