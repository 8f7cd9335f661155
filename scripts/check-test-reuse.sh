#!/usr/bin/env bash
# Holds the quick start's promise that the second command does not build the window again:
# after `cargo build --release`, `cargo test --release --no-run` must reuse the release build's
# winit, egui, eframe and egui_plot, nalgebra and the figure stack, and the geardyn binary
# the integration tests run (compile only the test targets and the dev-dependencies' own
# crates). A feature that a dev-dependency switches on in a shared crate breaks it (see the
# build-unification dependencies in Cargo.toml), and so does a build script that reruns
# (build.rs). Exit 1 naming what it compiled again.
set -euo pipefail
cd "$(dirname "$0")/.."
cargo build --release --quiet
shared='^(winit|egui|eframe|egui_plot|egui-winit|egui_glow|epaint|nalgebra|typenum|usvg|resvg|svg2pdf|rustybuzz|write-fonts)$'
rebuilt=$(cargo test --release --no-run --message-format=json 2>/dev/null |
  python3 -c '
import json, re, sys
shared = re.compile(sys.argv[1])
for line in sys.stdin:
    try:
        m = json.loads(line)
    except ValueError:
        continue
    if m.get("reason") == "compiler-artifact" and not m.get("fresh", True):
        # package_id: "registry+URL#name@version", or "path+file:///DIR#version" (name = DIR)
        source, _, tail = m["package_id"].partition("#")
        crate = tail.split("@")[0] if "@" in tail else source.rstrip("/").split("/")[-1]
        binary = crate == "geardyn-cli" and "bin" in m["target"]["kind"] and not m["profile"]["test"]
        if shared.match(crate) or binary:
            print(m["target"]["name"] if binary else crate)
' "$shared" | sort -u | tr '\n' ' ')
if [ -n "$rebuilt" ]; then
  echo "cargo test --release compiled again what cargo build --release had built: $rebuilt" >&2
  exit 1
fi
echo "cargo test --release reuses the release build's window crates and binary"
