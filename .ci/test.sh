#!/usr/bin/env bash
# The README's test command. cargo-nextest runs every test in its own process (libsumo is a
# per-process singleton, so SUMO tests cannot collide); plain `cargo test` runs tests as
# threads of one process, so it runs them one at a time. Doc tests run with cargo test --doc.
set -euo pipefail
cd "$(dirname "$0")/.."
if cargo nextest --version >/dev/null 2>&1; then
    cargo nextest run --no-fail-fast "$@"
    cargo test --doc --quiet
else
    cargo test --no-fail-fast "$@" -- --test-threads=1
fi
