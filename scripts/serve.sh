#!/usr/bin/env bash
# The README's first command: installs the dashboard's files when they are missing (quick
# when they are there), then builds and starts the service; arguments go to panda-planner
# (e.g. `bash scripts/serve.sh serve --addr 0.0.0.0:8080`).
set -euo pipefail
cd "$(dirname "$0")/.."
# Without the dashboard's files the service still serves the whole API, and at / a page
# naming the command that installs them; so a failed install is said, not fatal.
bash scripts/dashboard-assets.sh ||
  echo "serve: the dashboard's files could not be installed (above); serving the API without them" >&2
exec cargo run --release -- "$@"
