#!/usr/bin/env bash
# Contract test: schemathesis (PyPI) generates requests from the served /openapi.json and
# fails on any server error or any response that does not match the spec.
# Usage: scripts/contract-test.sh [max-examples per operation, default 100]
#   PANDA_PLANNER_BIN=target/debug/panda-planner (default: this checkout's release build,
#   brought up to date)
set -euo pipefail
cd "$(dirname "$0")/.."
examples="${1:-100}"
[[ -n "${PANDA_PLANNER_BIN:-}" ]] || cargo build --release --bin panda-planner
bin="${PANDA_PLANNER_BIN:-target/release/panda-planner}"
log="$(mktemp)"
# Few cells per experiment, so a generated valid experiment streams to its end within the
# request timeout.
PANDA_PLANNER_MAX_EXPERIMENT_CELLS=4 PANDA_PLANNER_ADDR=127.0.0.1:0 PANDA_PLANNER_LOG=info "$bin" serve >/dev/null 2>"$log" &
server=$!
trap 'kill "$server" 2>/dev/null || true; rm -f "$log"' EXIT
for _ in $(seq 100); do
  addr="$(sed -n 's/.*listening on \([0-9.:]*\).*/\1/p' "$log" | head -n 1)"
  [ -n "$addr" ] && break
  sleep 0.1
done
[ -n "$addr" ] || { echo "the server did not start:"; cat "$log"; exit 1; }
schemathesis run "http://$addr/openapi.json" \
  --checks not_a_server_error,status_code_conformance,content_type_conformance,response_headers_conformance,response_schema_conformance,negative_data_rejection \
  --max-examples "$examples" \
  --phases examples,coverage,fuzzing \
  --suppress-health-check too_slow,filter_too_much \
  --request-timeout 30 \
  --workers 1
kill -TERM "$server"
wait "$server"
