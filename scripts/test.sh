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
# panda-stream built with the feature. Selected from the whole workspace, not with `-p`, so
# that the dependencies keep the features the tests above built them with and only the
# crates the feature touches are built again (50 s here, against 2 min 54 s with `-p`).
cargo test --features franka --test franka_backend
# The contract test and the dashboard in a real browser run against the binary
# `cargo test` built above (optimised: opt-level 1, dependencies 2), like the replicas tests
# below: the release profile's whole-program LTO build would add 4 min 42 s on a fresh 2-core
# machine (7 min 14 s on a slow one), a sixth of the whole run. Without PANDA_PLANNER_BIN
# both scripts build and test the release binary the README's first command runs.
test_binary="$PWD/target/debug/panda-planner"
PANDA_PLANNER_BIN="$test_binary" bash scripts/contract-test.sh 100
PANDA_PLANNER_BIN="$test_binary" bash scripts/dashboard-test.sh
# Deployment files parse and name real ports, paths, variables and metrics; the scripts
# pass shellcheck; three replicas behind haproxy survive losing one under load, and spread
# one experiment (as streams and as merged shards) with the cells of a local run.
shellcheck -x deploy/*.sh deploy/image/*.sh scripts/*.sh .ci/run
python3 -m pytest deploy/tests -q -p no:cacheprovider
PANDA_PLANNER_BIN="$test_binary" bash deploy/replicas-test.sh
PANDA_PLANNER_BIN="$test_binary" bash deploy/experiment-replicas-test.sh
# The book (docs/) builds, and every internal link of its pages and every link of the README
# into docs/ resolves, anchors included (docs/linkcheck.py says why it is not a plugin).
mdbook build docs
python3 -m pytest docs/tests -q -p no:cacheprovider
python3 docs/linkcheck.py
