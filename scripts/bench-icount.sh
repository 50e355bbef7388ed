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
set -euo pipefail
bench=${1:?usage: scripts/bench-icount.sh BENCH FUNCTION FILTER...}
fn=${2:?usage: scripts/bench-icount.sh BENCH FUNCTION FILTER...}
shift 2
root=$(cd "$(dirname "$0")/.." && pwd)
exe=$(cd "$root" && cargo bench --no-run --bench "$bench" 2>&1 |
  sed -n "s/.*Executable benches\/$bench.rs (\(.*\))/\1/p" | tail -1)
[[ -x "$root/$exe" ]] || { echo "no bench executable for $bench" >&2; exit 1; }
for f in "$@"; do
  out=$(mktemp)
  (cd "$root" && valgrind --tool=callgrind --callgrind-out-file="$out" \
    --toggle-collect="$fn" "$root/$exe" --bench --profile-time 1 "^$f\$" >/dev/null 2>&1)
  id=$(grep -m1 -F " $fn" "$out" | grep -o '^c\?fn=([0-9]*)' | grep -o '([0-9]*)' || true)
  awk -v id="$id" -v f="$f" '
    index($0, "cfn=" id) == 1 && (length($0) == length("cfn=" id) || substr($0, length("cfn=" id) + 1, 1) == " ") {
      getline; split($0, a, "="); split(a[2], c, " "); calls += c[1]
      getline; split($0, b, " "); ir += b[2]
    }
    END { if (calls) printf "%s: %d calls, %.0f instructions per call\n", f, calls, ir / calls
          else printf "%s: no call of the function found\n", f }' "$out"
  rm -f "$out"
done
