#!/usr/bin/env bash
# Behaviour check for refactors (issue #13): builds COMMIT in a temporary
# worktree and the working tree, runs the same commands with both binaries
# and `diff -r`s the outputs. Exit status 0 iff every output is
# byte-identical.
#
#   scripts/compare-outputs.sh COMMIT [WORKDIR]
#
# WORKDIR (default: a fresh temporary directory) keeps the old worktree,
# the two binaries and both output trees. Both binaries are built in this
# tree's target directory, one after the other (only the aag crate is
# compiled twice; no copy of target/): the two trees have the same
# relative paths, so cargo gives their artifacts the same names and
# judges freshness by modification times alone; each tree's crate roots
# are touched before its build so that cargo never takes one tree's
# artifacts for the other's, and the binaries are copied out at once.
# The script refuses to compare if the two binaries are the same file
# while the sources differ.
# The commands are the list of issue #13:
#   aag demo --datasets 5, aag build fixtures/labels/*.json, aag sphere
#   builtin, aag synth polyhedra --steps 20 then aag run --features hvr,
#   and a reduced aag tables run (the one tests/integration/tables.rs uses).
# Wall times (stdout of `aag tables`, the first line of demo-tables.md)
# are not compared.
set -euo pipefail
commit=${1:?usage: scripts/compare-outputs.sh COMMIT [WORKDIR]}
root=$(cd "$(dirname "$0")/.." && pwd)
work=${2:-$(mktemp -d)}
mkdir -p "$work"
old_tree="$work/old-tree"
if [[ ! -d "$old_tree" ]]; then
  git -C "$root" worktree add --detach "$old_tree" "$commit" >/dev/null
else
  git -C "$old_tree" checkout --quiet --detach "$commit"
fi
build_bin() { # TREE OUT
  touch "$1/src/lib.rs" "$1/src/main.rs"
  (cd "$1" && CARGO_TARGET_DIR="$root/target" cargo build --release --quiet --bin aag)
  cp "$root/target/release/aag" "$2"
}
echo "building $commit in $old_tree" >&2
build_bin "$old_tree" "$work/old-aag"
echo "building the working tree" >&2
build_bin "$root" "$work/new-aag"
if cmp -s "$work/old-aag" "$work/new-aag" &&
  ! git -C "$root" diff --quiet "$commit" -- src Cargo.toml Cargo.lock; then
  echo "the two builds are the same binary although the sources differ: not compared" >&2
  exit 2
fi

run_all() { # BIN OUT
  local aag=$1 out=$2
  rm -rf "$out"
  mkdir -p "$out"
  # Relative output paths: files that record their input folder then
  # agree between the two trees.
  (
    cd "$out"
    "$aag" demo --datasets 5 --out demo -q
    "$aag" build "$root"/fixtures/labels/*.json --out build -q
    "$aag" sphere builtin --out sphere -q
    "$aag" synth polyhedra --steps 20 --out synth -q
    "$aag" run synth --features hvr --out run -q
    "$aag" tables --out tables --datasets-i 2 --datasets-ii 2 --steps 10 \
      --size 64x48 --tuning-datasets 1 --frequency 3 --seed 5 -q --threads 2 \
      >/dev/null
  )
}
run_all "$work/old-aag" "$work/old"
run_all "$work/new-aag" "$work/new"
# `aag demo` states its wall time in demo-tables.md: not compared.
if diff -r -I '^aag demo: .*, built in [0-9.]* s$' "$work/old" "$work/new" >"$work/diff.txt"; then
  echo "identical: all outputs of $commit and the working tree agree ($work)"
else
  echo "DIFFERENT: see $work/diff.txt ($(grep -c '' "$work/diff.txt") lines)"
  grep -E '^(diff|Only in)' "$work/diff.txt" | awk '/^diff/ {print "differ:", $NF; next} {print}' || true
  exit 1
fi
