#!/usr/bin/env bash
# The README's first command: installs the dashboard's files when they are missing (quick
# when they are there), then builds and starts the service; arguments go to panda-planner
# (e.g. `bash scripts/serve.sh serve --addr 0.0.0.0:8080`).
set -euo pipefail
cd "$(dirname "$0")/.."
bash scripts/dashboard-assets.sh
exec cargo run --release -- "$@"
