# Sourced by deploy/replicas-test.sh and deploy/experiment-replicas-test.sh: three
# single-worker replicas of the service on loopback ports behind haproxy
# (deploy/haproxy/haproxy.cfg), and haproxy's per-replica statistics.
#
# Needs BASE_PORT (the balancer; replicas on +1..+3, stats on +9). Sets BIN (the binary:
# PANDA_PLANNER_BIN, or this checkout's release build), LB_ADDR, STATS_ADDR, REPLICA1..3,
# work (a scratch directory, removed on exit), pids (the processes stopped on exit) and
# replica_pid[replica1..3]. The caller's startup is prepare_replicas TOOL...; fail MESSAGE
# ends the test, named after the calling script.
# shellcheck shell=bash
# The caller reads replica_pid:
# shellcheck disable=SC2034

BIN="${PANDA_PLANNER_BIN:-target/release/panda-planner}"
test_name=$(basename "$0" .sh)

fail() { echo "$test_name: FAIL: $*" >&2; exit 1; }

export RETRY_ON="${RETRY_ON:-conn-failure empty-response response-timeout}"
export LB_ADDR="127.0.0.1:$BASE_PORT" STATS_ADDR="127.0.0.1:$((BASE_PORT + 9))"
export REPLICA1="127.0.0.1:$((BASE_PORT + 1))" REPLICA2="127.0.0.1:$((BASE_PORT + 2))"
export REPLICA3="127.0.0.1:$((BASE_PORT + 3))"
declare -A replica_pid
work=$(mktemp -d)
pids=()
cleanup() {
    for pid in "${pids[@]}"; do kill -TERM "$pid" 2>/dev/null || true; done
    wait 2>/dev/null || true
    rm -rf "$work"
}
trap cleanup EXIT

# name status stot(total sessions) wretr(retries) wredis(redispatches), one line per row.
stats() {
    curl -fsS "http://$STATS_ADDR/stats;csv" | awk -F, '
        NR == 1 { for (i = 1; i <= NF; i++) col[$i] = i; next }
        $1 == "replicas" { print $2, $col["status"], $col["stot"], $col["wretr"], $col["wredis"] }'
}

# The requests replica NAME is serving now (haproxy's scur).
current_sessions() {
    curl -fsS "http://$STATS_ADDR/stats;csv" | awk -F, -v name="$1" '
        NR == 1 { for (i = 1; i <= NF; i++) col[$i] = i; next }
        $1 == "replicas" && $2 == name { print $col["scur"] }'
}

# Starts the replicas and haproxy, and waits until haproxy counts all three UP.
start_replicas() {
    local name addr_var
    for name in replica1 replica2 replica3; do
        addr_var=${name^^}
        # One planning thread each: three replicas share this machine's cores.
        env PANDA_PLANNER_ADDR="${!addr_var}" PANDA_PLANNER_WORKERS=1 PANDA_PLANNER_LOG=warn \
            "$BIN" serve 2>"$work/$name.log" &
        replica_pid[$name]=$!
        pids+=($!)
    done
    haproxy -db -f deploy/haproxy/haproxy.cfg >"$work/haproxy.log" 2>&1 &
    pids+=($!)
    for _ in $(seq 100); do
        [[ "$(stats 2>/dev/null | grep -c '^replica[0-9] UP')" == 3 ]] && return 0
        sleep 0.1
    done
    echo "the replicas did not all come up: $(stats)" >&2
    return 1
}

# The test's startup: exits 2 naming the first of TOOL... that is not installed, builds this
# checkout's release binary (brought up to date) unless PANDA_PLANNER_BIN names one, then
# starts the replicas and haproxy.
prepare_replicas() {
    local tool
    for tool in "$@"; do
        command -v "$tool" >/dev/null || { echo "$test_name: $tool is not installed" >&2; exit 2; }
    done
    [[ -n "${PANDA_PLANNER_BIN:-}" ]] || cargo build --release --quiet --bin panda-planner
    start_replicas || fail "the replicas did not all come up"
}
