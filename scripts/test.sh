#!/usr/bin/env bash
# Every test suite: the Rust crates' (`cargo test --release`, which also works on its own), then
# the Python package's, installed as a user installs it (scripts/test-python.sh).
set -euo pipefail
cd "$(dirname "$0")/.."
cargo test --release
bash scripts/test-python.sh
