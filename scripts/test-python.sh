#!/usr/bin/env bash
# The Python package tested as a user gets it: its wheel built by pip (maturin from PyPI, the
# engine compiled by cargo: one abi3 wheel for every CPython from 3.9 on), installed into a
# fresh virtual environment, and pytest run from outside the source tree against the command
# line's binary (cargo build --release makes it). When an older CPython is on the machine
# (PYTHON_OLDEST, else python3.9 on the PATH or in pyenv's versions), the same wheel is installed into a fresh
# environment of it and tested too.
set -euo pipefail
cd "$(dirname "$0")/.."
root=$(pwd)
python=${PYTHON:-python3}
wheels="$root/target/python-wheels"

# A fresh environment of interpreter $1 in $2 with the wheel and the tests' packages.
environment() {
  rm -rf "$2"
  "$1" -m venv "$2"
  "$2/bin/pip" install --quiet --upgrade pip
  "$2/bin/pip" install --quiet "$wheels"/geardyn-*.whl pytest pandas tqdm matplotlib
}

# pytest of python/tests with the environment $1, from a temporary directory.
suite() {
  (cd "$(mktemp -d)" && GEARDYN_CLI="$root/target/release/geardyn" \
    "$1/bin/python" -m pytest -q -p no:cacheprovider "$root/python/tests")
}

source scripts/lib/wheel.sh
PYTHON=$python build_wheel "$wheels"
venv="$root/target/python-test-venv"
environment "$python" "$venv"
cargo build --release --quiet
suite "$venv"

oldest=${PYTHON_OLDEST:-}
for candidate in python3.9 "$(pyenv root 2>/dev/null)"/versions/3.9*/bin/python3.9; do
  [ -n "$oldest" ] && break
  "$candidate" -c '' 2>/dev/null && oldest=$candidate
done
if [ -n "$oldest" ] && "$oldest" -c 'import sys, venv; sys.exit(sys.version_info[:2] != (3, 9))' 2>/dev/null; then
  echo "the same wheel on $("$oldest" --version):"
  environment "$oldest" "$root/target/python-test-venv-3.9"
  suite "$root/target/python-test-venv-3.9"
else
  echo "no CPython 3.9 on this machine (PYTHON_OLDEST): the wheel is tested on $("$python" --version) only"
fi
