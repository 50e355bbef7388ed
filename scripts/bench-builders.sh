#!/usr/bin/env bash
# The criterion benchmarks of both builders (1-DOF `build_1dof`, 3-DOF
# `sphere_builder`) at COMMIT and in the working tree, side by side in one
# run on the same machine (issue #13: the redesign must be no slower).
#
#   scripts/bench-builders.sh COMMIT [WORKDIR]
#
# WORKDIR (default: a fresh temporary directory) holds COMMIT's worktree
# and the two sets of bench executables. Both are built in this tree's
# target directory (only the aag crate and its benches are compiled
# twice; no second copy of the dependencies): COMMIT's sources are a
# fresh checkout, so cargo rebuilds them, and the working tree's sources
# are touched before its build, so cargo rebuilds them again (both trees
# have the same relative paths, hence the same artifact names).
#
# Each benchmark runs old, new, old, new, so that a change in the
# machine's load shows as disagreement between the two runs of one side.
# Prints criterion's "time:" line of every case, then a table of the
# median times and new/old per round.
set -euo pipefail
commit=${1:?usage: scripts/bench-builders.sh COMMIT [WORKDIR]}
root=$(cd "$(dirname "$0")/.." && pwd)
work=${2:-$(mktemp -d)}
mkdir -p "$work/bin"
old_tree="$work/old-tree"
if [[ ! -d "$old_tree" ]]; then
  git -C "$root" worktree add --detach "$old_tree" "$commit" >/dev/null
else
  git -C "$old_tree" checkout --quiet --detach "$commit"
fi
benches() { # TREE PREFIX: builds the two benches, copies them to WORKDIR/bin
  local tree=$1 prefix=$2
  (cd "$tree" && CARGO_TARGET_DIR="$root/target" cargo bench --no-run --bench builder --bench sphere \
    --message-format=json 2>/dev/null) |
    python3 -c '
import json, sys
for line in sys.stdin:
    try:
        m = json.loads(line)
    except ValueError:
        continue
    if m.get("reason") == "compiler-artifact" and m.get("executable") and m["target"]["kind"] == ["bench"]:
        print(m["target"]["name"], m["executable"])' |
    while read -r name exe; do cp "$exe" "$work/bin/$prefix-$name"; done
}
echo "building the benches of $commit" >&2
benches "$old_tree" old
echo "building the benches of the working tree" >&2
touch "$root"/src/lib.rs "$root"/src/main.rs "$root"/benches/builder.rs "$root"/benches/sphere.rs
benches "$root" new
for b in old-builder old-sphere new-builder new-sphere; do
  [[ -x "$work/bin/$b" ]] || { echo "missing bench executable $b" >&2; exit 1; }
done
crit=(--warm-up-time 1 --measurement-time 4 --noplot)
log="$work/bench.log"
: >"$log"
for round in 1 2; do
  for b in "builder build_1dof" "sphere sphere_builder"; do
    set -- $b
    for side in old new; do
      (cd "$root" && "$work/bin/$side-$1" --bench "$2" "${crit[@]}" 2>/dev/null) |
        grep -E '^[a-z_0-9]+/[0-9]+ +time:' | sed "s#^#$side r$round #" | tee -a "$log"
    done
  done
done
echo
echo "median time per case (criterion's middle estimate), new/old per round:"
python3 - "$log" <<'EOF'
import re, sys
units = {"ns": 1e-9, "µs": 1e-6, "us": 1e-6, "ms": 1e-3, "s": 1.0}
t = {}
for line in open(sys.argv[1]):
    m = re.match(r"(old|new) r(\d) +(\S+) +time: +\[\S+ \S+ ([\d.]+) (\S+)", line)
    if m:
        side, rnd, case, mid, unit = m.groups()
        t[(side, rnd, case)] = float(mid) * units[unit]
cases = sorted({c for (_, _, c) in t}, key=lambda c: (c.split("/")[0], int(c.split("/")[1])))
for c in cases:
    cells = []
    for r in ("1", "2"):
        o, n = t.get(("old", r, c)), t.get(("new", r, c))
        if o and n:
            cells.append(f"r{r}: old {o*1e3:9.3f} ms new {n*1e3:9.3f} ms new/old {n/o:.3f}")
    print(f"{c:24} " + "  ".join(cells))
EOF
