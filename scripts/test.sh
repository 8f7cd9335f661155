#!/usr/bin/env bash
# Every test suite: the Rust crates' (`cargo test --release`, which also works on its own), then
# the Python package's, installed as a user installs it (scripts/test-python.sh), then the
# portable archive's, installed into a fresh home (scripts/test-package.sh), then the Debian
# package's, installed with apt and run as another user (scripts/test-deb.sh), and on a bare
# Debian system made by debootstrap (scripts/test-deb-bare.sh; both as root only).
set -euo pipefail
cd "$(dirname "$0")/.."
cargo test --release
bash scripts/test-python.sh
bash scripts/test-package.sh
bash scripts/test-deb.sh
bash scripts/test-deb-bare.sh
