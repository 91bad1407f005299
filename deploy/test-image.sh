#!/usr/bin/env bash
# Proves the Dockerfile on a machine with no Docker daemon and nothing to pull:
#   1. makes the local base images (deploy/image/make-bases.sh; kept when they exist),
#   2. builds the Dockerfile with buildah from them, offline,
#   3. runs the image with podman, port 8080 published on 127.0.0.1:$PORT, and checks the
#      image's HEALTHCHECK, /healthz, /readyz, a real plan, /metrics, the dashboard page
#      and one of its meshes (compressed, cached as immutable), and the user,
#   4. sends a plan that is still running, stops the container (SIGTERM to PID 1), and
#      checks that the plan was answered and the service exited 0.
# Prints how long each phase took.
#
# Usage: deploy/test-image.sh            (root; needs buildah podman runc debootstrap curl jq)
#   PORT=18080  IMAGE=localhost/panda-planner:test  KEEP=1 (leave the container's log)
set -euo pipefail
cd "$(dirname "$0")/.."
source deploy/image/containers.sh

PORT="${PORT:-18080}"
IMAGE="${IMAGE:-localhost/panda-planner:test}"
NAME="panda-planner-image-test-$$"
URL="http://127.0.0.1:$PORT"
PLAN='{"map":"map3","start":[-1.2,0.4,0.7,-1.5,-0.2,1.8,0.707],"goal":[1.2,0.4,-0.7,-1.5,0.2,1.8,0.707]}'

for tool in buildah podman runc debootstrap curl jq; do
    command -v "$tool" >/dev/null || { echo "test-image: $tool is not installed" >&2; exit 2; }
done

step() { printf '\n== %s\n' "$*"; }
fail() { echo "test-image: FAIL: $*" >&2; exit 1; }
timings=()
timed() {
    local label=$1 start=$SECONDS
    shift
    "$@"
    timings+=("$(printf '%-28s %4ds' "$label" $((SECONDS - start)))")
}

cleanup() {
    if [[ -z "${KEEP:-}" ]]; then
        podman_cmd rm -f "$NAME" >/dev/null 2>&1 || true
    fi
}
trap cleanup EXIT

step "dashboard assets in the build context"
timed "dashboard assets" bash scripts/dashboard-assets.sh

step "local base images"
timed "base images" bash deploy/image/make-bases.sh

step "buildah bud (offline, crates from $BASES_DIR/cargo-home)"
build() {
    buildah bud --layers --format docker \
        --build-arg RUST_IMAGE="$BUILDER_BASE" --build-arg RUNTIME_IMAGE="$RUNTIME_BASE" \
        --volume "$BASES_DIR/cargo-home/registry:/usr/local/cargo/registry" \
        --tag "$IMAGE" . >"$BASES_DIR/build.log" 2>&1 || { tail -40 "$BASES_DIR/build.log"; fail "build"; }
    grep -E "Finished|STEP" "$BASES_DIR/build.log" | grep -E "Finished" || true
}
timed "image build" build
buildah images --format '{{.Name}}:{{.Tag}} {{.Size}}' "$IMAGE"

step "podman run -p 127.0.0.1:$PORT:8080"
run_checks() {
    without_systemd_noise podman_cmd run -d --name "$NAME" "${PODMAN_RUN_FLAGS[@]}" \
        -p "127.0.0.1:$PORT:8080" "$IMAGE" >/dev/null
    local ready=""
    for _ in $(seq 100); do
        if curl -fsS "$URL/readyz" >/dev/null 2>&1; then ready=yes; break; fi
        sleep 0.1
    done
    [[ -n "$ready" ]] || { podman_cmd logs "$NAME" | tail -20; fail "no answer on $URL/readyz"; }

    podman_cmd healthcheck run "$NAME" >/dev/null || fail "the image's HEALTHCHECK failed"
    echo "HEALTHCHECK: healthy"
    [[ "$(curl -fsS "$URL/healthz" | jq -r .status)" == ok ]] || fail "/healthz"
    echo "/healthz: ok; /readyz: $(curl -fsS "$URL/readyz" | jq -c .)"

    local answer status rows
    answer=$(curl -fsS -X POST "$URL/v1/plan" -H 'content-type: application/json' -d "$PLAN")
    status=$(jq -r .status <<<"$answer")
    rows=$(jq '.path | length' <<<"$answer")
    [[ "$(jq -c '.path[0]' <<<"$answer")" == "$(jq -c .start <<<"$PLAN")" ]] || fail "the path does not start at the start"
    case "$status" in reached | collision | local_minimum | max_iterations | timeout) ;; *) fail "plan status $status" ;; esac
    echo "POST /v1/plan map3: $status, $rows path rows, planning $(jq .diagnostics.planning_time_ms <<<"$answer") ms"
    curl -fsS "$URL/metrics" | grep -q "^panda_planner_plans_total{status=\"$status\"} 1" || fail "/metrics does not count the plan"
    echo "/metrics: panda_planner_plans_total{status=\"$status\"} 1"

    # The dashboard: the page, and one Panda mesh compressed with its cache policy.
    local page package headers
    page=$(curl -fsS --compressed "$URL/")
    grep -q 'type="importmap"' <<<"$page" || fail "GET / is not the dashboard page (assets missing from the image?)"
    package=$(sed -n 's/.*name="robot-package" content="\([^"]*\)".*/\1/p' <<<"$page")
    headers=$(curl -fsS -o /dev/null -D - -H 'accept-encoding: br, gzip' \
        "$URL$package/robots/panda_description/meshes/collision/link0.stl" | tr -d '\r')
    grep -qiE '^content-encoding: (br|gzip)$' <<<"$headers" || fail "the mesh is not served compressed"
    grep -qi '^cache-control: public, max-age=31536000, immutable$' <<<"$headers" || fail "the mesh's cache policy"
    echo "GET /: the dashboard; $package/.../link0.stl: $(grep -i '^content-encoding' <<<"$headers")"

    local uid
    # shellcheck disable=SC2016 # an awk program, run in the container
    uid=$(podman_cmd exec "$NAME" awk '/^Uid:/ { print $2 }' /proc/1/status)
    [[ "$uid" != 0 ]] || fail "PID 1 runs as root"
    echo "PID 1 runs as uid $uid: $(podman_cmd exec "$NAME" cat /proc/1/cmdline | tr '\0' ' ')"
}
timed "run and HTTP checks" run_checks

step "SIGTERM with a plan in flight"
stop_checks() {
    # A potential-field plan on the empty map that runs to its deadline (steps of 1e-9 rad)
    # keeps a worker busy while the container is stopped; the service must answer it, as a
    # timeout, before it exits.
    local long='{"map":"emptyMap","planner":"apf","start":[0,0,0,-1.5,0,1.5,0.7],"goal":[1,0.5,0.5,-1.2,0.3,1.9,0.2],"timeout_ms":2000,"params":{"step_size":1e-9,"minimum_progress":0,"max_iterations":1000000000}}'
    curl -sS -o "$BASES_DIR/inflight.json" -w '%{http_code}' -X POST "$URL/v1/plan" \
        -H 'content-type: application/json' -d "$long" >"$BASES_DIR/inflight.code" &
    local client=$!
    sleep 0.5
    local stop_start=$SECONDS
    without_systemd_noise podman_cmd stop --time 30 "$NAME" >/dev/null
    wait "$client" || true
    local code exit_code
    code=$(cat "$BASES_DIR/inflight.code")
    exit_code=$(podman_cmd inspect --format '{{.State.ExitCode}}' "$NAME")
    podman_cmd logs "$NAME" 2>&1 | tail -3
    echo "in-flight plan: HTTP $code, status $(jq -r .status "$BASES_DIR/inflight.json" 2>/dev/null)"
    echo "container exit code $exit_code after $((SECONDS - stop_start)) s"
    [[ "$code" == 200 ]] || fail "the plan in flight was not answered (HTTP $code)"
    [[ "$(jq -r .status "$BASES_DIR/inflight.json")" == timeout ]] ||
        fail "the plan in flight did not run to its deadline"
    [[ "$exit_code" == 0 ]] || fail "exit code $exit_code after SIGTERM"
}
timed "graceful stop" stop_checks

step "timings"
printf '%s\n' "${timings[@]}"
echo "test-image: PASS"
