#!/usr/bin/env bash
# The Python package tested as a user gets it: `pip install ./python` into a fresh virtual
# environment (pip builds the wheel with maturin from PyPI and cargo), then pytest from outside
# the source tree, against the command line's binary (cargo build --release makes it).
set -euo pipefail
cd "$(dirname "$0")/.."
root=$(pwd)
python=${PYTHON:-python3}
venv="$root/target/python-test-venv"
rm -rf "$venv"
"$python" -m venv "$venv"
"$venv/bin/pip" install --quiet --upgrade pip
# The build reuses the workspace's target directory (the engine's artifacts).
CARGO_TARGET_DIR="$root/target" "$venv/bin/pip" install --quiet "$root/python"
"$venv/bin/pip" install --quiet pytest pandas tqdm matplotlib
cargo build --release --quiet
cd "$(mktemp -d)"
GEARDYN_CLI="$root/target/release/geardyn" "$venv/bin/python" -m pytest -q -p no:cacheprovider "$root/python/tests"
