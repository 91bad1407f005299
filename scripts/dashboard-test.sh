#!/usr/bin/env bash
# The dashboard's page test: headless Chromium (Debian's) driven by playwright-core against
# the real service binary on an ephemeral loopback port (web/test/dashboard.test.mjs).
# Its screenshot goes to target/dashboard/page.png.
set -euo pipefail
cd "$(dirname "$0")/.."
bash scripts/dashboard-assets.sh
# playwright-core (web/package-lock.json) runs on Node.js 20 or newer; Debian bookworm's own
# nodejs is 18, so a machine that has only that one is told so instead of failing obscurely.
node -e 'process.exit(Number(process.versions.node.split(".")[0]) >= 20 ? 0 : 1)' || {
  echo "dashboard-test: the page test needs Node.js 20 or newer (playwright-core); found $(node --version)" >&2
  exit 1
}
# The binary named, or the release build of this checkout (brought up to date).
[[ -n "${PANDA_PLANNER_BIN:-}" ]] || cargo build --release --bin panda-planner
export PANDA_PLANNER_BIN="${PANDA_PLANNER_BIN:-$PWD/target/release/panda-planner}"
export CHROMIUM="${CHROMIUM:-/usr/bin/chromium}"
export DASHBOARD_SCREENSHOT="${DASHBOARD_SCREENSHOT:-$PWD/target/dashboard/page.png}"
node --test --test-reporter=spec web/test/
