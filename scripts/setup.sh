#!/usr/bin/env bash
# Installs what the tests need on a fresh machine; quick when everything is present.
set -euo pipefail
cd "$(dirname "$0")/.."
rustup component add rustfmt clippy >/dev/null 2>&1 || true
# Deployment checks (deploy/): Debian's Prometheus (promtool, and a real server for the
# dashboard's queries), haproxy and wrk for the replicas test, shellcheck for the scripts.
missing=""
for tool in curl jq haproxy wrk prometheus shellcheck; do
  command -v "$tool" >/dev/null 2>&1 || missing="$missing $tool"
done
# Headless Chromium for the lab dashboard's page test (scripts/dashboard-test.sh).
command -v chromium >/dev/null 2>&1 || missing="$missing chromium"
if [ -n "$missing" ]; then
  apt-get update -qq
  # shellcheck disable=SC2086 # one word per package
  DEBIAN_FRONTEND=noninteractive apt-get install -y -qq --no-install-recommends $missing >/dev/null
fi
# schemathesis for the contract test; schema validators and pytest for deploy/tests.
python3 -m pip install --quiet --disable-pip-version-check --root-user-action=ignore \
  'schemathesis==4.32.5' -r deploy/requirements.txt
# mdBook for the book in docs/ (scripts/test.sh builds it): only the renderer and its search,
# without the serve/watch web stack, and unoptimised (--debug): side by side, its install took
# 179 s of CPU against 397 s, and the book 9 to 13 s against 1 to 2 s, once per run
# (docs/benchmarks/2026-12-25-setup-mdbook-debug.md).
if [ "$(mdbook --version 2>/dev/null)" != "mdbook v0.5.4" ]; then
  cargo install mdbook --version 0.5.4 --locked --no-default-features --features search --quiet --debug
fi
# The dashboard's files (npm packages, the Panda meshes from PyPI) into web/dist.
bash scripts/dashboard-assets.sh
