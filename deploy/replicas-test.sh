#!/usr/bin/env bash
# Three replicas of the service on loopback ports behind haproxy (deploy/replicas-lib.sh),
# under the mixed plan load of deploy/loadtest/ from wrk. Partway through, one replica is
# killed; the test passes when the other two keep answering, and it reports every request
# that failed.
#
# Usage: deploy/replicas-test.sh
#   SIGNAL=KILL   KILL for a crash, TERM for a graceful stop (drain, as a rolling update does)
#   RETRY_ON="conn-failure empty-response response-timeout"   haproxy's retries; "none" shows
#                 what they save
#   DURATION=20   seconds of load;  KILL_AFTER=8  seconds before the kill
#   CONNECTIONS=8 BASE_PORT=18100 (the balancer; replicas on +1..+3, stats on +9)
#   PANDA_PLANNER_BIN=target/release/panda-planner
# Traffic goes only to 127.0.0.1; the run is bounded by DURATION.
set -euo pipefail
cd "$(dirname "$0")/.."

SIGNAL="${SIGNAL:-KILL}"
DURATION="${DURATION:-20}"
KILL_AFTER="${KILL_AFTER:-8}"
CONNECTIONS="${CONNECTIONS:-8}"
BASE_PORT="${BASE_PORT:-18100}"

# shellcheck source=deploy/replicas-lib.sh
source deploy/replicas-lib.sh
prepare_replicas haproxy wrk curl jq
echo "balancer http://$LB_ADDR (retry-on $RETRY_ON), replicas $REPLICA1 $REPLICA2 $REPLICA3 (1 worker each)"

jq -c '.[].body' deploy/loadtest/plans.json >"$work/bodies.jsonl"
wrk --threads 2 --connections "$CONNECTIONS" --duration "${DURATION}s" --timeout 10s \
    --script deploy/loadtest/plans.lua "http://$LB_ADDR" -- "$work/bodies.jsonl" >"$work/wrk.out" 2>&1 &
load=$!

sleep "$KILL_AFTER"
stats >"$work/at-kill"
kill -"$SIGNAL" "${replica_pid[replica2]}"
echo "t=${KILL_AFTER}s: SIG$SIGNAL to replica2 (pid ${replica_pid[replica2]})"
{ wait "${replica_pid[replica2]}"; } 2>/dev/null && stopped=0 || stopped=$?
echo "replica2 exited with status $stopped"
wait "$load" || fail "wrk failed: $(cat "$work/wrk.out")"
stats >"$work/at-end"

sed -n '/^-- panda-planner load report/,$p' "$work/wrk.out"
echo "-- haproxy, per replica: state at the end, connections sent before/after the kill"
join "$work/at-kill" "$work/at-end" | grep '^replica' | while read -r name _ before _ _ state after _; do
    printf '  %-9s %-5s %6d before %6d after\n' "$name" "$state" "$before" $((after - before))
done
read -r _ _ _ retries redispatches < <(awk '$1 == "BACKEND"' "$work/at-end")
echo "  retried on another replica: $retries retries, $redispatches redispatches"

# Every request that did not get a 200: other status codes, and socket errors.
codes=$(awk '/^http status/ { for (i = 3; i <= NF; i++) print $i }' "$work/wrk.out")
failed_status=$(awk -F= '$1 != 200 { n += $2 } END { print n + 0 }' <<<"$codes")
socket_errors=$(awk '/^socket errors/ { for (i = 3; i <= NF; i++) { split($i, kv, "="); n += kv[2] } } END { print n + 0 }' "$work/wrk.out")
answered=$(awk -F= '$1 == 200 { print $2 }' <<<"$codes")
echo "-- errors: $failed_status non-200 answers, $socket_errors socket errors, of $((answered + failed_status)) answered"

[[ "$(awk '$1 == "replica2" { print $2 }' "$work/at-end")" != UP ]] || fail "haproxy still counts replica2 as UP"
for name in replica1 replica3; do
    before=$(awk -v n=$name '$1 == n { print $3 }' "$work/at-kill")
    after=$(awk -v n=$name '$1 == n { print $3 }' "$work/at-end")
    ((after > before)) || fail "$name answered nothing after the kill"
    kill -0 "${replica_pid[$name]}" 2>/dev/null || fail "$name died"
done
# At most the requests in flight on the killed replica may be lost; haproxy's retries
# should save those too.
((failed_status + socket_errors <= CONNECTIONS)) || fail "$((failed_status + socket_errors)) requests failed"
echo "replicas-test: PASS"
