#!/usr/bin/env bash
# Regenerates the paper's tables end to end (issue #7): Model Base I
# (100 data sets) and II (4) through render → extract → build, the 3-DOF
# L-block at the eight noise levels; Tables I–III and Figs. 12–14 beside
# the paper's, with truth rows and baselines. docs/tables.md quotes its
# output.
#
#   scripts/regenerate-tables.sh [OUT]               the full run (default out/tables)
#   scripts/regenerate-tables.sh OUT --calibrate     first recalibrate the noise scales (into OUT-calibration)
#
# After --calibrate, copy the chosen scales into NOISE_SCALE_I/II
# (src/experiment/images.rs) or pass them as --noise-i/--noise-ii. When a
# model base cannot reach the paper's S(I) (Model Base I on the issue-#4
# detectors), the constant follows the rule stated in docs/tables.md
# instead (the largest scale whose full run fits 10 minutes).
# The baselines AND the builder (decision rule incl. the ASSOC decoder,
# Θmin, T2–T4, λ_d, a prior ASSOC learned on the tuning seeds' truth) are
# tuned on the tuning seeds by mean site accuracy (issue #15; a point with
# the prior is scored on each tuning set with the prior of the others); the untuned
# builder defaults are reported beside. Table III has Potts by ICM and by
# alpha-expansion. docs/tables.md's first section quotes a reduced run
# (--datasets-i 4 --datasets-ii 4 --no-report).
# Extra arguments after OUT go to `aag tables`.
set -euo pipefail
cd "$(dirname "$0")/.."
out=${1:-out/tables}
shift || true
cargo build --release --quiet
aag=${CARGO_TARGET_DIR:-target}/release/aag
if [[ "${1:-}" == "--calibrate" ]]; then
  shift
  # Beside OUT, not inside: `aag tables --out OUT` replaces OUT whole.
  "$aag" tables --out "$out-calibration" --calibrate "$@"
fi
/usr/bin/time -f "regenerate-tables: %e s wall, %U s user" "$aag" tables --out "$out" "$@"
