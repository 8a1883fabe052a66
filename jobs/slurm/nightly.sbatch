#!/bin/bash
# The nightly batch on a Slurm cluster: a job array of SHARDS tasks, each running one shard of
# the orders with its own cache (so tasks on different nodes never share an SQLite file over a
# network file system), then a dependent job that merges the shard caches into the main cache.
# Keys are content hashes, so the merge is conflict-free and the merged cache equals the cache
# of one process running the whole batch (tests/batch checks this without Slurm).
#
# Submit from the repository root (or wherever the paths below are valid):
#     jobs/slurm/nightly.sbatch --submit [--wait]
# Settings come from the environment:
#     SHARDS (4), JOBS_DIR (jobs/nightly), OUT_DIR (out/nightly), CACHE (cache/pipegrasp.sqlite),
#     PIPEGRASP (build/pipegrasp), THREADS (Slurm's CPUs per task).
# The array tasks seed their caches from the main cache, so orders seen on earlier nights hit.
# A shard that had an invalid order exits with status 2; the merge job depends on the array
# with `afterany` so the caches are merged whatever the shards' statuses were.
#
#SBATCH --job-name=pipegrasp-nightly
#SBATCH --cpus-per-task=2
#SBATCH --time=01:00:00
#SBATCH --output=slurm-%x-%A_%a.out
set -euo pipefail

SHARDS=${SHARDS:-4}
JOBS_DIR=${JOBS_DIR:-jobs/nightly}
OUT_DIR=${OUT_DIR:-out/nightly}
CACHE=${CACHE:-cache/pipegrasp.sqlite}
PIPEGRASP=${PIPEGRASP:-build/pipegrasp}
THREADS=${THREADS:-${SLURM_CPUS_PER_TASK:-2}}
SELF=$(readlink -f "${BASH_SOURCE[0]}")
export SHARDS JOBS_DIR OUT_DIR CACHE PIPEGRASP THREADS

shard_cache() { echo "$(dirname "$CACHE")/shard-$1.sqlite"; }

case "${1:-}" in
  --submit)
    wait_flag=()
    [[ "${2:-}" == "--wait" ]] && wait_flag=(--wait)
    array_id=$(sbatch --parsable --array=1-"$SHARDS" --export=ALL "$SELF")
    sbatch --parsable --dependency=afterany:"$array_id" --job-name=pipegrasp-merge --export=ALL \
      "${wait_flag[@]}" "$SELF" --merge
    ;;
  --merge)
    for k in $(seq 1 "$SHARDS"); do
      part=$(shard_cache "$k")
      [[ -f "$part" ]] && "$PIPEGRASP" cache --cache "$CACHE" merge "$part"
    done
    "$PIPEGRASP" cache --cache "$CACHE" verify
    ;;
  *)
    k=${SLURM_ARRAY_TASK_ID:?run with --submit, or as a task of the job array}
    part=$(shard_cache "$k")
    mkdir -p "$(dirname "$part")"
    # Start from what the main cache already knows; merging into an empty file creates it.
    if [[ -f "$CACHE" ]]; then "$PIPEGRASP" cache --cache "$part" merge "$CACHE" >/dev/null; fi
    status=0
    "$PIPEGRASP" batch "$JOBS_DIR" --out "$OUT_DIR/shard-$k" --cache "$part" --threads "$THREADS" \
      --shard "$k/$SHARDS" || status=$?
    exit "$status"
    ;;
esac
