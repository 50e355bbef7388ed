#!/usr/bin/env bash
# Byte-identity check of the view pipeline between two `aag` binaries
# (issue #16: a faster stage must give the same images and labels). Runs
# the same renders and extractions with OLD and NEW and `diff -r`s the
# two output trees; exit status 0 iff they are identical.
#
#   scripts/bench-compare-views.sh OLD_AAG NEW_AAG [WORKDIR]
#
# The renders cover every path of the shading and the sensor model:
# plane_2 (⟨h v c⟩) and O6 (⟨h v r⟩) at noise none, medium and high (no
# sensor model; blur σ 0.8, noise σ 5, JPEG 85; blur 1.2, noise 10,
# JPEG 60), O3 and heli_1 under the perspective camera (the shadow map's
# exact per-sample path), biplane at 160×120 with supersampling 1 and 3,
# and plane_2 at 640×480; each folder is then extracted with hvc, hvr and
# hvcr (grey and colour planes, both floors, circles, lines, regions).
# One thread each, so the run is deterministic and light on a shared
# machine. WORKDIR (default: a fresh temporary directory) keeps both
# trees and diff.txt.
set -euo pipefail
old=${1:?usage: scripts/bench-compare-views.sh OLD_AAG NEW_AAG [WORKDIR]}
new=${2:?usage: scripts/bench-compare-views.sh OLD_AAG NEW_AAG [WORKDIR]}
work=${3:-$(mktemp -d)}
mkdir -p "$work"
run_all() { # BIN OUT
  local aag=$1 out=$2
  rm -rf "$out"
  mkdir -p "$out"
  (
    cd "$out"
    local s="$aag --threads 1 synth -q --seed 3"
    for noise in none medium high; do
      $s plane_2 --steps 12 --noise "$noise" --out "plane_2-$noise"
      $s O6 --steps 12 --noise "$noise" --out "O6-$noise"
    done
    $s O3 --steps 8 --camera perspective --out O3-persp
    $s heli_1 --steps 8 --camera perspective --out heli_1-persp
    $s biplane --steps 8 --size 160x120 --supersample 1 --out biplane-ss1
    $s biplane --steps 8 --size 160x120 --supersample 3 --out biplane-ss3
    $s plane_2 --steps 6 --size 640x480 --out plane_2-640
    for dir in */; do
      dir=${dir%/}
      obj=$(ls "$dir" | grep -v manifest.json | head -1)
      for f in hvc hvr hvcr; do
        "$aag" --threads 1 extract -q --features "$f" --out "$dir-$f.json" "$dir/$obj"
      done
    done
  )
}
run_all "$old" "$work/old"
run_all "$new" "$work/new"
if diff -r "$work/old" "$work/new" >"$work/diff.txt"; then
  echo "identical: every image and labels file of the two binaries agrees ($work)"
else
  echo "DIFFERENT: see $work/diff.txt ($(grep -c '' "$work/diff.txt") lines)"
  grep -E '^(diff|Only in|Binary)' "$work/diff.txt" | head -40 || true
  exit 1
fi
