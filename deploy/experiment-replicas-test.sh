#!/usr/bin/env bash
# One experiment spread over three replicas behind haproxy (deploy/replicas-lib.sh), as an
# experiment runs across a Kubernetes Service: once with `--server` and bounded
# concurrency, with one replica stopped (SIGTERM, a rolling update's drain) while it serves
# a stream, which must then be resumed on another replica, and
# once as N shards run at once (the pods of deploy/k8s/experiment-job.yaml) joined by
# `panda-planner experiment merge`. Both must equal a single-process local run, cell for
# cell (all but the wall-clock planning time).
#
# Usage: deploy/experiment-replicas-test.sh
#   SHARDS=3  CONCURRENCY=3  STOP=1 (0 keeps every replica)
#   BASE_PORT=18200 (the balancer; replicas on +1..+3, stats on +9)
#   PANDA_PLANNER_BIN=target/release/panda-planner
# Traffic goes only to 127.0.0.1.
set -euo pipefail
cd "$(dirname "$0")/.."

SHARDS="${SHARDS:-3}"
CONCURRENCY="${CONCURRENCY:-3}"
STOP="${STOP:-1}"
BASE_PORT="${BASE_PORT:-18200}"

# shellcheck source=deploy/replicas-lib.sh
source deploy/replicas-lib.sh
prepare_replicas haproxy curl jq

# 2 problems x 2 settings x 60 seeds = 240 cells, cut into 12 streams of 20. map2-demo's
# cells run apf until it stops (deterministic, unlike a deadline): about 30 ms each in a debug
# build on a 2-core VM, so each of its streams runs for about half a second, and the stop
# lands in one. (With 6 seeds, streams of two cells ended in 60 ms, and a stop that came just
# after one found no stream to end: the check below failed on an idle machine.)
cat >"$work/experiment.json" <<'JSON'
{"problems": [{"course_pair": "map2-demo"}, {"course_pair": "map3-demo"}],
 "grid": {"step_size": [0.02, 0.03]}, "seeds": 60, "timeout_ms": 30000, "planner": "apf",
 "params": {"max_iterations": 10000}}
JSON
experiment() { "$BIN" experiment "$work/experiment.json" "$@"; }
# A run's cells without the wall-clock time, one JSON object a line, in file order.
untimed() { jq -c 'del(.planning_time_ms)' "$1"; }

experiment --threads 2 --out "$work/local.jsonl" >"$work/local.table"
cells=$(wc -l <"$work/local.jsonl")
echo "local: $cells cells in one process"

stats >"$work/before"
experiment --server "http://$LB_ADDR" --concurrency "$CONCURRENCY" --out "$work/remote.jsonl" \
    >"$work/remote.table" 2>"$work/remote.err" &
remote=$!
if ((STOP)); then
    for _ in $(seq 500); do
        (($(current_sessions replica3) > 0)) && break
        sleep 0.01
    done
    kill -TERM "${replica_pid[replica3]}"
    echo "SIGTERM to replica3 while it serves a stream (it drains: its streams end with a 503 error event)"
fi
wait "$remote" || fail "the --server run failed: $(cat "$work/remote.err")"
retried=$(grep -c 'trying again' "$work/remote.err" || true)
echo "--server http://$LB_ADDR --concurrency $CONCURRENCY: $(wc -l <"$work/remote.jsonl") cells," \
    "$retried streams tried again"
sed 's/^/  /' "$work/remote.err"
((!STOP || retried > 0)) || fail "no stream was resumed after replica3 stopped"
diff <(untimed "$work/local.jsonl") <(untimed "$work/remote.jsonl") >"$work/remote.diff" ||
    fail "the --server run's cells differ from the local run's: $(head -c 2000 "$work/remote.diff")"
diff "$work/local.table" "$work/remote.table" >/dev/null ||
    echo "  (the summary tables differ only in planning times, as they may)"
stats >"$work/after"
used=$(join "$work/before" "$work/after" | awk '$1 ~ /^replica/ && $7 > $3 { n++ } END { print n + 0 }')
echo "  replicas that ran streams: $used of 3"
((used >= 2)) || fail "the streams did not spread over the replicas: $(cat "$work/after")"

shard_pids=()
for ((i = 0; i < SHARDS; i++)); do
    experiment --server "http://$LB_ADDR" --shard "$i/$SHARDS" --concurrency 1 \
        --out "$work/shard-$i.jsonl" >/dev/null 2>"$work/shard-$i.err" &
    shard_pids+=($!)
done
for ((i = 0; i < SHARDS; i++)); do
    wait "${shard_pids[$i]}" || fail "shard $i/$SHARDS failed: $(cat "$work/shard-$i.err")"
done
"$BIN" experiment merge --document "$work/experiment.json" --out "$work/merged.jsonl" \
    "$work"/shard-*.jsonl >"$work/merged.table" || fail "the merge failed"
echo "$SHARDS shards ($(for ((i = 0; i < SHARDS; i++)); do printf '%s ' "$(wc -l <"$work/shard-$i.jsonl")"; done)cells) merged: $(wc -l <"$work/merged.jsonl") cells"
diff <(untimed "$work/local.jsonl") <(untimed "$work/merged.jsonl") >"$work/merged.diff" ||
    fail "the merged shards differ from the local run: $(head -c 2000 "$work/merged.diff")"
echo "experiment-replicas-test: PASS"
