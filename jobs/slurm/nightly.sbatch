#!/bin/bash
# The nightly batch on a Slurm cluster, as one batch: a job array of SHARDS tasks, each running
# one shard of the orders with its own cache (so tasks on different nodes never share an SQLite
# file), then a dependent merge job that merges the shard caches into the main cache, removes
# them, and combines the shards' summaries into one (`pipegrasp combine`). Keys are content
# hashes, so the merge is conflict-free and the merged cache equals the cache of one process
# running the whole batch (tests/batch checks this).
#
# Submit from the repository root (or wherever the paths below are valid):
#     jobs/slurm/nightly.sbatch --submit [--wait]
# It prints the array's and the merge job's ids. With --wait it returns when the merge job has
# ended, with the batch's exit status: 0 every order succeeded, 2 some order was invalid, 1 some
# order failed with an internal error or some task wrote no summary (130/143 when a task was
# stopped by a signal, such as Slurm's SIGTERM at the time limit), the worst over the shards,
# which is what `pipegrasp batch` over all the orders would have returned.
#
# Settings come from the environment:
#     SHARDS (4), JOBS_DIR (jobs/nightly), OUT_DIR (out/nightly), CACHE (cache/pipegrasp.sqlite),
#     PIPEGRASP (build/pipegrasp), CPUS_PER_TASK (2), THREADS (Slurm's CPUs per task),
#     LOG_DIR (OUT_DIR/logs),
#     PARTITION (the cluster's default), TIME_LIMIT (01:00:00, per task),
#     MERGE_TIME_LIMIT (00:15:00).
# Results go to OUT_DIR/shard-K/<order id>/, the combined summary to OUT_DIR/summary.json, .md
# and .html, the logs to LOG_DIR/pipegrasp-nightly-<array job>_<task>.out and
# LOG_DIR/pipegrasp-nightly-<array job>_merge.out. The array tasks seed their caches from the
# main cache, so orders seen on earlier nights hit.
#
#SBATCH --job-name=pipegrasp-nightly
set -euo pipefail

SHARDS=${SHARDS:-4}
JOBS_DIR=${JOBS_DIR:-jobs/nightly}
OUT_DIR=${OUT_DIR:-out/nightly}
CACHE=${CACHE:-cache/pipegrasp.sqlite}
PIPEGRASP=${PIPEGRASP:-build/pipegrasp}
THREADS=${THREADS:-${SLURM_CPUS_PER_TASK:-2}}
LOG_DIR=${LOG_DIR:-$OUT_DIR/logs}
CPUS_PER_TASK=${CPUS_PER_TASK:-2}
TIME_LIMIT=${TIME_LIMIT:-01:00:00}
MERGE_TIME_LIMIT=${MERGE_TIME_LIMIT:-00:15:00}
SELF=$(readlink -f "${BASH_SOURCE[0]}")
export SHARDS JOBS_DIR OUT_DIR CACHE PIPEGRASP THREADS LOG_DIR

shard_cache() { echo "$(dirname "$CACHE")/shard-$1.sqlite"; }

# The worse of two batch exit statuses: a signal's (128+) over an internal error (1) over bad
# input (2) over success (0).
rank() { if (($1 >= 128)); then echo 3; elif (($1 == 1)); then echo 2; elif (($1 == 2)); then echo 1; else echo 0; fi; }
worst() { if (($(rank "$1") >= $(rank "$2"))); then echo "$1"; else echo "$2"; fi; }

case "${1:-}" in
  --submit)
    wait_flag=()
    [[ "${2:-}" == "--wait" ]] && wait_flag=(--wait)
    common=(--parsable --export=ALL)
    [[ -n "${PARTITION:-}" ]] && common+=(--partition="$PARTITION")
    mkdir -p "$LOG_DIR"
    array_id=$(sbatch "${common[@]}" --array=1-"$SHARDS" --cpus-per-task="$CPUS_PER_TASK" --time="$TIME_LIMIT" \
      --output="$LOG_DIR/pipegrasp-nightly-%A_%a.out" "$SELF")
    array_id=${array_id%%;*}
    echo "array job $array_id: $SHARDS tasks, logs $LOG_DIR/pipegrasp-nightly-${array_id}_K.out"
    # sbatch prints the job's id at once, then (with --wait) waits for its end: read from a file.
    submitted=$(mktemp)
    trap 'rm -f "$submitted"' EXIT
    sbatch "${common[@]}" --dependency=afterany:"$array_id" --job-name=pipegrasp-merge \
      --time="$MERGE_TIME_LIMIT" --output="$LOG_DIR/pipegrasp-nightly-${array_id}_merge.out" \
      "${wait_flag[@]}" "$SELF" --merge >"$submitted" &
    submitter=$!
    while [[ ! -s "$submitted" ]] && kill -0 "$submitter" 2>/dev/null; do sleep 0.1; done
    merge_id=$(head -n 1 "$submitted")
    echo "merge job ${merge_id%%;*}: log $LOG_DIR/pipegrasp-nightly-${array_id}_merge.out"
    status=0
    wait "$submitter" || status=$?
    ((${#wait_flag[@]} == 0)) || echo "batch exit status $status (summary: $OUT_DIR/summary.md)"
    exit "$status"
    ;;
  --merge)
    status=0
    for k in $(seq 1 "$SHARDS"); do
      part=$(shard_cache "$k")
      [[ -f "$part" ]] || continue
      if "$PIPEGRASP" cache --cache "$CACHE" merge "$part"; then
        rm -f "$part" "$part-wal" "$part-shm"
      else
        status=1
      fi
    done
    "$PIPEGRASP" cache --cache "$CACHE" verify || status=1
    shards=()
    for k in $(seq 1 "$SHARDS"); do shards+=("$OUT_DIR/shard-$k"); done
    combined=0
    "$PIPEGRASP" combine "${shards[@]}" --out "$OUT_DIR" || combined=$?
    exit "$(worst "$status" "$combined")"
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
