#!/usr/bin/env bash
# Every check CI runs: formatting, lints (with and without the real-robot feature), the
# API docs without a rustdoc warning, all tests, the OpenAPI contract test against a live
# server, and the lab dashboard's page test in headless Chromium, the deployment checks,
# and the book in docs/ with its links.
set -euo pipefail
cd "$(dirname "$0")/.."
bash scripts/setup.sh
export CARGO_TERM_COLOR=never
cargo fmt --all -- --check
# No import cycle between the modules inside any crate (the crates keep the layers apart).
python3 -m pytest scripts/tests -q -p no:cacheprovider
python3 scripts/module-cycles.py
cargo clippy --all-targets -- -D warnings
# The real-robot backend of panda-stream is a feature: keep it building and lint-clean.
cargo clippy --features franka --all-targets -- -D warnings
# The API docs build without a rustdoc warning (broken or ambiguous intra-doc links).
RUSTDOCFLAGS="-D warnings" cargo doc --no-deps --workspace
cargo test --all-targets
# The franka backend's own end-to-end test (a robot address that does not answer), with
# panda-stream built with the feature.
cargo test -p panda-planner-client --features franka --test franka_backend
bash scripts/contract-test.sh 100
# The dashboard in a real browser against the release binary the contract test built.
bash scripts/dashboard-test.sh
# Deployment files parse and name real ports, paths, variables and metrics; the scripts
# pass shellcheck; three replicas behind haproxy survive losing one under load, and spread
# one experiment (as streams and as merged shards) with the cells of a local run.
shellcheck -x deploy/*.sh deploy/image/*.sh scripts/*.sh .ci/run
python3 -m pytest deploy/tests -q -p no:cacheprovider
PANDA_PLANNER_BIN=target/debug/panda-planner bash deploy/replicas-test.sh
PANDA_PLANNER_BIN=target/debug/panda-planner bash deploy/experiment-replicas-test.sh
# The book (docs/) builds, and every internal link of its pages and every link of the README
# into docs/ resolves, anchors included (docs/linkcheck.py says why it is not a plugin).
mdbook build docs
python3 -m pytest docs/tests -q -p no:cacheprovider
python3 docs/linkcheck.py
