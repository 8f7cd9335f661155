#!/usr/bin/env bash
# The headless binary builds alone (issue 18): `cargo build --release -p geardyn-cli
# --no-default-features` (its own target directory, so the full binary the tests use stays),
# with none of the window's crates in its tree; it runs a study and says in one line that it
# has no window (exit 2). Exit 1 naming what failed.
set -euo pipefail
cd "$(dirname "$0")/.."
target=target/headless
window='^(eframe|egui|egui_plot|egui-winit|egui_glow|winit|rfd|geardyn-gui) '
if cargo tree -p geardyn-cli --no-default-features -e normal --prefix none | grep -E "$window" >&2; then
  echo "the headless binary's tree has the window's crates above" >&2
  exit 1
fi
cargo build --release --quiet -p geardyn-cli --no-default-features --target-dir "$target"
bin=$target/release/geardyn
out=$(mktemp -d)
trap 'rm -rf "$out"' EXIT
"$bin" run --preset paper-fig3 --set transient_periods=20 --set record_periods=16 \
  --set lyapunov_periods=0 --out "$out/run" >/dev/null
test -s "$out/run/summary.json" || { echo "the headless run wrote no summary" >&2; exit 1; }
set +e
said=$("$bin" gui 2>&1)
code=$?
set -e
if [ "$code" -ne 2 ] || [ "$(printf '%s\n' "$said" | wc -l)" -ne 1 ] ||
   ! printf '%s' "$said" | grep -q "built without the window"; then
  echo "geardyn gui in the headless build: exit $code, said: $said" >&2
  exit 1
fi
echo "headless build: $(du -h "$bin" | cut -f1) binary, runs, and says: $said"
