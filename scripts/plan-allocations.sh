#!/usr/bin/env bash
# What plans spend in the allocator, counted in instructions by valgrind's callgrind (the
# counts repeat under any load, unlike times) and in allocations by valgrind's dhat:
#
# 1. in-process: the planners bench's `pipeline` section with PLANNERS_QUICK=1 (30 seeded
#    5-box problems, `auto`, capsules: plan, shorten, time, final check), with the bench's
#    allocator, the system's;
# 2. the real service (the bench-profile binary, its mimalloc allocator, one worker) answering
#    every body of deploy/loadtest/plans.json ROUNDS times: response and HTTP included.
#
# Printed per run: all instructions, those of core::pipeline::run, those of the allocator's
# entry points (__rust_alloc, __rust_dealloc, __rust_realloc, __rust_alloc_zeroed, with all
# they call) and their share; for the in-process run also dhat's blocks and bytes allocated.
#
# Usage: bash scripts/plan-allocations.sh      ROUNDS=3
# Needs valgrind and jq; builds the bench profile. Traffic goes only to 127.0.0.1.
set -euo pipefail
cd "$(dirname "$0")/.."

ROUNDS="${ROUNDS:-3}"
for tool in valgrind callgrind_annotate jq curl; do
    command -v "$tool" >/dev/null || { echo "plan-allocations: $tool is not installed" >&2; exit 2; }
done
work=$(mktemp -d)
server=""
cleanup() {
    [[ -z "$server" ]] || kill -TERM "$server" 2>/dev/null || true
    rm -rf "$work"
}
trap cleanup EXIT

cargo bench --no-run --bench planners 2>"$work/build.log" ||
    { cat "$work/build.log" >&2; exit 1; }
cargo build --quiet --profile bench --bin panda-planner
bench=$(grep -o 'target/release/deps/planners-[0-9a-f]*' "$work/build.log" | tail -n 1)

# Instructions of a callgrind profile: all, pipeline::run's, the allocator's entry points'.
summarise() {
    callgrind_annotate --inclusive=yes --auto=no --threshold=100 "$1" 2>/dev/null | awk '
        { count = $1; gsub(",", "", count); count += 0 }
        /PROGRAM TOTALS/ { total = count }
        /panda_planner_core::pipeline::run/ && count > pipeline { pipeline = count }
        /:__rustc::__rust_(alloc|dealloc|realloc|alloc_zeroed) \[/ { allocator += count }
        END {
            printf "  instructions: %.0f; core::pipeline::run %.0f (%.2f%%)\n", total, pipeline, 100 * pipeline / total
            printf "  allocator entry points, inclusive: %.0f (%.3f%% of all)\n", allocator, 100 * allocator / total
        }'
}

echo "## 1. in-process: PLANNERS_QUICK=1 $bench --bench pipeline (system allocator)"
PLANNERS_QUICK=1 valgrind --tool=callgrind --callgrind-out-file="$work/pipeline.cg" \
    "$bench" --bench pipeline >"$work/pipeline.out" 2>"$work/pipeline.err"
grep -A3 '^| problems' "$work/pipeline.out"
summarise "$work/pipeline.cg"
PLANNERS_QUICK=1 valgrind --tool=dhat --dhat-out-file="$work/pipeline.dhat" \
    "$bench" --bench pipeline >/dev/null 2>"$work/dhat.err"
sed -n 's/^==[0-9]*== \(Total: .*\)/  dhat, the whole run (problem generation included): \1/p' "$work/dhat.err"

echo
echo "## 2. the service: target/release/panda-planner serve --workers 1 (mimalloc), deploy/loadtest/plans.json x $ROUNDS"
valgrind --tool=callgrind --callgrind-out-file="$work/serve.cg" \
    target/release/panda-planner serve --addr 127.0.0.1:0 --workers 1 --log info 2>"$work/serve.err" &
server=$!
addr=""
for _ in $(seq 600); do
    addr=$(sed -n 's/.*listening on \([0-9.:]*\).*/\1/p' "$work/serve.err" | head -n 1)
    [[ -n "$addr" ]] && break
    sleep 0.1
done
[[ -n "$addr" ]] || { echo "plan-allocations: the service did not start: $(tail "$work/serve.err")" >&2; exit 1; }
jq -c '.[].body' deploy/loadtest/plans.json >"$work/bodies.jsonl"
for ((round = 0; round < ROUNDS; round++)); do
    while read -r body; do
        curl -fsS -o "$work/answer.json" -H 'content-type: application/json' \
            --data-binary "$body" "http://$addr/v1/plan"
        jq -r .status "$work/answer.json"
    done <"$work/bodies.jsonl"
done | sort | uniq -c | sed 's/^/  answers: /'
kill -TERM "$server"
wait "$server" || true
server=""
summarise "$work/serve.cg"
