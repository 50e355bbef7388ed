#!/usr/bin/env bash
# The criterion benchmarks of both builders (1-DOF `build_1dof`, 3-DOF
# `sphere_builder`) at COMMIT and in the working tree, side by side in one
# run on the same machine (issue #13: the redesign must be no slower).
#
#   scripts/bench-builders.sh COMMIT [WORKDIR]
#
# WORKDIR (default: a fresh temporary directory) holds COMMIT's worktree
# and its target dir; scripts/compare-outputs.sh uses the same layout, so
# both can share one WORKDIR. Each benchmark runs old, new, old, new so
# that a change in the machine's load shows as disagreement between the
# two runs of one side. Prints criterion's "time:" line of every case.
set -euo pipefail
commit=${1:?usage: scripts/bench-builders.sh COMMIT [WORKDIR]}
root=$(cd "$(dirname "$0")/.." && pwd)
work=${2:-$(mktemp -d)}
old_tree="$work/old-tree"
if [[ ! -d "$old_tree" ]]; then
  git -C "$root" worktree add --detach "$old_tree" "$commit" >/dev/null
else
  git -C "$old_tree" checkout --quiet --detach "$commit"
fi
crit=(--warm-up-time 1 --measurement-time 4 --noplot)
for tree in "$old_tree" "$root"; do
  (cd "$tree" && cargo bench --no-run --quiet --bench builder --bench sphere 2>/dev/null)
done
run() { # TREE BENCH FILTER LABEL
  (cd "$1" && cargo bench --quiet --bench "$2" -- "$3" "${crit[@]}" 2>/dev/null) |
    grep -E '^[a-z_0-9/]+ +time:|^[a-z_0-9]+/[0-9]+$|time:' |
    sed "s#^#$4 #"
}
for round in 1 2; do
  for b in "builder build_1dof" "sphere sphere_builder"; do
    set -- $b
    run "$old_tree" "$1" "$2" "old($commit) r$round"
    run "$root" "$1" "$2" "new r$round"
  done
done
