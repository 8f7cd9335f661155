#!/usr/bin/env bash
# Every test suite: the Rust crates' (`cargo test --release`, which also works on its own), then
# the Python package's, installed as a user installs it (scripts/test-python.sh), then the
# portable archive's, installed into a fresh home (scripts/test-package.sh).
set -euo pipefail
cd "$(dirname "$0")/.."
cargo test --release
bash scripts/test-python.sh
bash scripts/test-package.sh
