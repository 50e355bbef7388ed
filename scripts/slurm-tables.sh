#!/usr/bin/env bash
# `aag tables` on a Slurm cluster: a job array of N shards (one shard per
# array task, `aag tables --shard I/N`) and a merge job that starts when
# every task has succeeded (`--dependency=afterok`), writing OUT exactly as
# one unsharded `aag tables --out OUT` would (docs/tables.md, "Sharding").
#
# Usage (on a login node, from the repository, with `aag` built):
#   scripts/slurm-tables.sh N OUT [aag tables options...]
# e.g.
#   scripts/slurm-tables.sh 20 out/tables --size 320x240
#
# Shard I writes OUT.shards/I; the merge writes OUT and leaves the shard
# folders (remove them when the merge is done). Every option after OUT is
# passed to every shard unchanged; the merge reads them back from the
# shards and refuses shards of different settings.
#
# Environment:
#   AAG=path/to/aag        the binary (default: target/release/aag; it must
#                          be reachable from the compute nodes)
#   SBATCH_ARGS="..."      extra sbatch options for both jobs (partition,
#                          account, time limit), e.g. "-p short -t 0:30:00"
#   CPUS=2                 CPUs per task (each shard uses them all)
#
# Inside a job the script runs one step: SLURM_ARRAY_TASK_ID set → shard
# SLURM_ARRAY_TASK_ID of N; AAG_SLURM_STEP=merge → the merge.
set -euo pipefail
if [ $# -lt 2 ]; then
  sed -n '2,27p' "$0" >&2
  exit 2
fi
N=$1
OUT=$2
shift 2
case "$N" in
  '' | *[!0-9]* | 0) echo "N must be a whole number ≥ 1, got '$N'" >&2; exit 2 ;;
esac
AAG=${AAG:-target/release/aag}
CPUS=${CPUS:-2}
SHARDS="$OUT.shards"

if [ "${AAG_SLURM_STEP:-}" = merge ]; then
  dirs=()
  for i in $(seq 1 "$N"); do dirs+=("$SHARDS/$i"); done
  exec "$AAG" merge "${dirs[@]}" --out "$OUT" --quiet
fi
if [ -n "${SLURM_ARRAY_TASK_ID:-}" ]; then
  exec "$AAG" tables "$@" --shard "$SLURM_ARRAY_TASK_ID/$N" \
    --out "$SHARDS/$SLURM_ARRAY_TASK_ID" --threads "$CPUS" --quiet
fi

# On the login node: submit the array, then the dependent merge.
if [ ! -x "$AAG" ]; then
  cargo build --release --quiet
fi
mkdir -p "$SHARDS"
# shellcheck disable=SC2086
array=$(sbatch --parsable ${SBATCH_ARGS:-} --job-name aag-tables \
  --array "1-$N" --cpus-per-task "$CPUS" \
  --output "$SHARDS/slurm-%A_%a.out" \
  --export "ALL,AAG=$AAG,CPUS=$CPUS" \
  "$0" "$N" "$OUT" "$@")
array=${array%%;*}
# shellcheck disable=SC2086
merge=$(sbatch --parsable ${SBATCH_ARGS:-} --job-name aag-tables-merge \
  --dependency "afterok:$array" --cpus-per-task "$CPUS" \
  --output "$SHARDS/slurm-merge-%j.out" \
  --export "ALL,AAG=$AAG,CPUS=$CPUS,AAG_SLURM_STEP=merge" \
  "$0" "$N" "$OUT" "$@")
echo "submitted shards as job array $array (1-$N) and the merge as job ${merge%%;*}"
