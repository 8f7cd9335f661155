# The Python package's wheel, as scripts/test-python.sh tests it and scripts/package.sh ships
# it: pip builds it in an environment of its own (maturin fetched from PyPI into an isolated
# one; the engine compiled by cargo into the workspace's target directory, whose artifacts it
# reuses): one abi3 wheel for every CPython from 3.9 on. Sourced; needs $root (the checkout).

# build_wheel OUT_DIR: the wheel, alone in OUT_DIR (emptied first).
build_wheel() {
  local out=$1 build="$root/target/python-build-venv"
  rm -rf "$out" "$build"
  "${PYTHON:-python3}" -m venv "$build"
  "$build/bin/pip" install --quiet --upgrade pip
  CARGO_TARGET_DIR="$root/target" "$build/bin/pip" wheel --quiet --no-deps -w "$out" "$root/python"
}
