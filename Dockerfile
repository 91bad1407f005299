# panda-planner: the planning service in a small image.
#
#   bash scripts/dashboard-assets.sh      # once: the dashboard's files into web/dist
#   docker build -t panda-planner .
#   docker run --rm -p 8080:8080 panda-planner
#
# Offline machines build the same file from local bases (deploy/test-image.sh):
#   --build-arg RUST_IMAGE=localhost/panda-base/rust:1.95-bookworm
#   --build-arg RUNTIME_IMAGE=localhost/panda-base/debian:bookworm-slim
ARG RUST_IMAGE=rust:1.95-bookworm
ARG RUNTIME_IMAGE=debian:bookworm-slim

FROM ${RUST_IMAGE} AS builder
WORKDIR /build
# The repository's release profile keeps debug info for profiling on a workstation; the
# image does not need it (a third of the binary, and time to build).
ENV CARGO_PROFILE_RELEASE_DEBUG=0
# Dependencies first, from the manifest and the lock file alone, against stub sources:
# this layer is rebuilt only when Cargo.toml or Cargo.lock change.
COPY Cargo.toml Cargo.lock ./
COPY crates/core/Cargo.toml crates/core/
COPY crates/api/Cargo.toml crates/api/
COPY crates/client/Cargo.toml crates/client/
COPY deploy/image/cargo-stubs.sh /usr/local/bin/
RUN sh /usr/local/bin/cargo-stubs.sh . crates/core crates/api crates/client \
    && cargo fetch --locked \
    && cargo build --release --locked --bin panda-planner \
    && rm -rf src crates/*/src
# Then the project itself. COPY keeps the files' old times, older than the stub build's
# output, so touch them or cargo would keep the stub binary.
COPY src src
COPY crates crates
COPY maps maps
COPY openapi openapi
RUN find src crates maps openapi -type f -exec touch {} + \
    && cargo build --release --locked --bin panda-planner \
    && install -D -m 0755 target/release/panda-planner /out/panda-planner

FROM ${RUNTIME_IMAGE}
RUN useradd --uid 10001 --user-group --no-create-home --home-dir /nonexistent \
        --shell /usr/sbin/nologin panda
COPY --from=builder /out/panda-planner /usr/local/bin/panda-planner
# The dashboard's files as scripts/dashboard-assets.sh installed them in the build context
# (the build itself is offline): three.js, urdf-loader, uPlot, the Panda meshes, the page.
COPY web/dist /usr/local/share/panda-planner/web
ENV PANDA_PLANNER_ASSETS_DIR=/usr/local/share/panda-planner/web
USER 10001:10001
# Listen on every interface inside the container; every other setting is a
# PANDA_PLANNER_* variable too (`docker run --rm panda-planner serve --help` lists them).
ENV PANDA_PLANNER_ADDR=0.0.0.0:8080
EXPOSE 8080
# `panda-planner health` GETs /healthz at PANDA_PLANNER_ADDR (no curl in the image).
HEALTHCHECK --interval=10s --timeout=3s --start-period=5s --retries=3 \
    CMD ["/usr/local/bin/panda-planner", "health"]
# The service handles SIGTERM itself (stops accepting, finishes the plans in flight, exits
# 0) and starts no child processes, so it is safe as PID 1 without an init.
STOPSIGNAL SIGTERM
ENTRYPOINT ["/usr/local/bin/panda-planner"]
CMD ["serve"]
