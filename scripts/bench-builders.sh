#!/usr/bin/env bash
# The criterion benchmarks of both builders (1-DOF `build_1dof`, every
# size in benches/builder.rs; 3-DOF `sphere_builder`, both Q of
# benches/sphere.rs) at COMMIT and in the working tree, side by side in one
# run on the same machine (issue #13: the redesign must be no slower).
#
#   scripts/bench-builders.sh COMMIT [WORKDIR]      build both, then time
#   scripts/bench-builders.sh --time-only WORKDIR   time WORKDIR/bin again
#
# ROUNDS (environment, default 3) sets the number of rounds.
#
# WORKDIR (default: a fresh temporary directory) holds COMMIT's worktree
# and the two sets of bench executables (WORKDIR/bin/{old,new}-{builder,
# sphere}). Both are built in this tree's target directory (only the aag
# crate and its benches are compiled twice; no second copy of the
# dependencies): each tree's sources are touched before its build, so
# cargo rebuilds them (both trees have the same relative paths, hence the
# same artifact names), and the executables are copied out at once.
# `--time-only` skips the builds and times the executables already in
# WORKDIR/bin (for a rerun on a quiet machine).
#
# Each round runs every benchmark old, then new, so that a change in the
# machine's load shows as disagreement between rounds. Prints criterion's
# "time:" line of every case, then one table: per case, new/old of each
# round (criterion's middle estimates), the median of those ratios, and
# the median old and new times.
set -euo pipefail
usage="usage: scripts/bench-builders.sh COMMIT [WORKDIR] | --time-only WORKDIR"
root=$(cd "$(dirname "$0")/.." && pwd)
rounds=${ROUNDS:-3}
if [[ ${1:?$usage} == --time-only ]]; then
  build=no
  work=${2:?$usage}
else
  build=yes
  commit=$1
  work=${2:-$(mktemp -d)}
fi
mkdir -p "$work/bin"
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
if [[ $build == yes ]]; then
  old_tree="$work/old-tree"
  if [[ ! -d "$old_tree" ]]; then
    git -C "$root" worktree add --detach "$old_tree" "$commit" >/dev/null
  else
    git -C "$old_tree" checkout --quiet --detach "$commit"
  fi
  echo "building the benches of $commit" >&2
  touch "$old_tree"/src/lib.rs "$old_tree"/src/main.rs "$old_tree"/benches/builder.rs "$old_tree"/benches/sphere.rs
  benches "$old_tree" old
  echo "building the benches of the working tree" >&2
  touch "$root"/src/lib.rs "$root"/src/main.rs "$root"/benches/builder.rs "$root"/benches/sphere.rs
  benches "$root" new
fi
for b in old-builder old-sphere new-builder new-sphere; do
  [[ -x "$work/bin/$b" ]] || { echo "missing bench executable $b" >&2; exit 1; }
done
crit=(--warm-up-time 1 --measurement-time 4 --noplot)
log="$work/bench.log"
: >"$log"
for round in $(seq "$rounds"); do
  for b in "builder build_1dof" "sphere sphere_builder"; do
    set -- $b
    for side in old new; do
      (cd "$root" && "$work/bin/$side-$1" --bench "$2" "${crit[@]}" 2>/dev/null) |
        grep -E '^[a-z_0-9]+/[0-9]+ +time:' | sed "s#^#$side r$round #" | tee -a "$log"
    done
  done
done
echo
echo "new/old per round (criterion's middle estimate of each run) and the median:"
python3 - "$log" <<'EOF'
import re, statistics, sys
units = {"ns": 1e-9, "µs": 1e-6, "us": 1e-6, "ms": 1e-3, "s": 1.0}
t = {}
for line in open(sys.argv[1]):
    m = re.match(r"(old|new) r(\d+) +(\S+) +time: +\[\S+ \S+ ([\d.]+) (\S+)", line)
    if m:
        side, rnd, case, mid, unit = m.groups()
        t[(side, int(rnd), case)] = float(mid) * units[unit]
cases = sorted({c for (_, _, c) in t}, key=lambda c: (c.split("/")[0], int(c.split("/")[1])))
rounds = sorted({r for (_, r, _) in t})
head = f"{'case':24} " + " ".join(f"{'r' + str(r):>6}" for r in rounds)
print(head + f" {'median':>7} {'old ms':>10} {'new ms':>10}")
for c in cases:
    ratios, olds, news, cells = [], [], [], []
    for r in rounds:
        o, n = t.get(("old", r, c)), t.get(("new", r, c))
        if o and n:
            ratios.append(n / o)
            olds.append(o)
            news.append(n)
            cells.append(f"{n / o:6.3f}")
        else:
            cells.append(f"{'-':>6}")
    if ratios:
        med = statistics.median(ratios)
        mo, mn = statistics.median(olds) * 1e3, statistics.median(news) * 1e3
        print(f"{c:24} " + " ".join(cells) + f" {med:7.3f} {mo:10.3f} {mn:10.3f}")
EOF
