#!/usr/bin/env bash
# The portable archive tested as a user installs it (issue 20): scripts/package.sh builds it;
# it is unpacked into a fresh home, `install.sh` puts it under ~/.local, and from outside the
# source tree the installed geardyn runs a study, opens its window under Xvfb for a screenshot
# that is not blank, has its manual pages and bash completion (a subcommand, a preset name),
# a desktop entry desktop-file-validate accepts and metainfo appstreamcli accepts, the scenario
# file type registered, and needs no newer glibc than the README says;
# `install.sh --uninstall` then leaves none of its files. Exit 1 naming what failed.
set -euo pipefail
cd "$(dirname "$0")/.."
root=$(pwd)
archive=$root/$(bash scripts/package.sh | tail -1)
home=$(mktemp -d)
trap 'rm -rf "$home"' EXIT
fail() { echo "test-package: $*" >&2; exit 1; }

tar -C "$home" -xzf "$archive"
unpacked=$(echo "$home"/geardyn-*-x86_64-linux)
cd "$home"
env -i HOME="$home" PATH=/usr/bin:/bin sh "$unpacked/install.sh" > install.log
installed=$home/.local/bin/geardyn
[ -x "$installed" ] || fail "install.sh put no geardyn in ~/.local/bin"
"$installed" --version | grep -q '^geardyn ' || fail "the installed geardyn has no version"

# A study from the installed path, outside the source tree.
"$installed" run --preset paper-fig4 --set transient_periods=50 --set record_periods=32 \
  --set lyapunov_periods=50 --out "$home/fig4" > run.log
grep -q '"classification"' "$home/fig4/summary.json" || fail "the installed run wrote no summary"

# The installed window on the run's scenario file (as a double-click opens it), under Xvfb when
# there is one: a screenshot that is not blank.
if command -v xvfb-run > /dev/null; then
  env -i HOME="$home" PATH=/usr/bin:/bin xvfb-run -a -s "-screen 0 1280x820x24" \
    "$installed" gui "$home/fig4/scenario.toml" --screenshot "$home/window.png" --frames 30 > gui.log 2>&1 ||
    fail "the installed window did not take its screenshot: $(tail -3 gui.log)"
  python3 - "$home/window.png" <<'PY' || fail "the installed window's screenshot is blank"
import struct, sys, zlib
data = open(sys.argv[1], "rb").read()
assert data[:8] == b"\x89PNG\r\n\x1a\n"
pos, chunks, header = 8, [], None
while pos < len(data):
    n, kind = struct.unpack(">I4s", data[pos:pos + 8])
    body = data[pos + 8:pos + 8 + n]
    if kind == b"IHDR":
        header = struct.unpack(">IIBB", body[:10])
    elif kind == b"IDAT":
        chunks.append(body)
    pos += 12 + n
width, height, depth, colour = header
channels = {2: 3, 6: 4}[colour]
raw = zlib.decompress(b"".join(chunks))
stride = width * channels
rows, previous, colours = [], bytearray(stride), set()
for y in range(height):
    kind, line = raw[y * (stride + 1)], bytearray(raw[y * (stride + 1) + 1:(y + 1) * (stride + 1)])
    for i in range(stride):
        left = line[i - channels] if i >= channels else 0
        up, corner = previous[i], previous[i - channels] if i >= channels else 0
        if kind == 1: line[i] = (line[i] + left) & 255
        elif kind == 2: line[i] = (line[i] + up) & 255
        elif kind == 3: line[i] = (line[i] + (left + up) // 2) & 255
        elif kind == 4:
            p = left + up - corner
            pa, pb, pc = abs(p - left), abs(p - up), abs(p - corner)
            line[i] = (line[i] + (left if pa <= pb and pa <= pc else up if pb <= pc else corner)) & 255
    previous = line
    if y % 4 == 0:
        colours.update(bytes(line[x:x + 3]) for x in range(0, stride, channels * 4))
sys.exit(0 if len(colours) > 50 else 1)
PY
else
  echo "test-package: no xvfb-run here: the installed window is not opened" >&2
fi

# The manual pages and the bash completion, as installed.
[ -f "$home/.local/share/man/man1/geardyn.1" ] && [ -f "$home/.local/share/man/man1/geardyn-run.1" ] ||
  fail "no manual pages under ~/.local/share/man/man1"
if command -v man > /dev/null; then
  MANPATH="$home/.local/share/man" man -P cat geardyn-run 2>/dev/null | grep -q -- '--preset' ||
    fail "man geardyn-run does not render"
fi
completion=$home/.local/share/bash-completion/completions/geardyn
completes() { # completes WORD... : what bash's completion offers for the last word
  bash -c "source '$completion'; COMP_WORDS=($*); COMP_CWORD=$(($# - 1)); COMP_LINE='$*'; \
    COMP_POINT=\${#COMP_LINE}; _geardyn geardyn '${!#}' '${*: -2:1}'; printf '%s\n' \"\${COMPREPLY[@]}\""
}
[ "$(completes geardyn ru)" = run ] || fail "bash does not complete 'geardyn ru' to run"
completes geardyn map --preset regime | grep -qx regime-map ||
  fail "bash does not complete a preset name"

# The desktop entry, and the glibc the README states.
desktop=$home/.local/share/applications/geardyn.desktop
[ -f "$desktop" ] || fail "no desktop entry"
if command -v desktop-file-validate > /dev/null; then
  desktop-file-validate "$desktop" || fail "desktop-file-validate refuses the desktop entry"
elif [ -n "${CI:-}" ]; then
  fail "CI must provide desktop-file-validate (desktop-file-utils, see .ci/run)"
fi
# The scenario file type, registered with the desktop (the shared MIME database and the
# desktop entry's cache), so a double-click on a saved scenario opens the window on it.
grep -q '^Exec=geardyn gui %f$' "$desktop" || fail "the desktop entry does not open a file"
if command -v update-mime-database > /dev/null; then
  [ -f "$home/.local/share/mime/application/x-geardyn-scenario.xml" ] ||
    fail "the MIME database has no application/x-geardyn-scenario"
  grep -q 'application/x-geardyn-scenario=geardyn.desktop' "$home/.local/share/applications/mimeinfo.cache" ||
    fail "the desktop database does not open scenarios with geardyn"
elif [ -n "${CI:-}" ]; then
  fail "CI must provide update-mime-database (shared-mime-info, see .ci/run)"
fi
metainfo=$home/.local/share/metainfo/io.github.geardyn.geardyn.metainfo.xml
[ -f "$metainfo" ] || fail "no AppStream metainfo"
if command -v appstreamcli > /dev/null; then
  appstreamcli validate --no-net "$metainfo" > appstream.log || fail "appstreamcli refuses the metainfo: $(cat appstream.log)"
elif [ -n "${CI:-}" ]; then
  fail "CI must provide appstreamcli (appstream, see .ci/run)"
fi
needed=$(objdump -T "$installed" | grep -o 'GLIBC_[0-9.]*' | sed 's/GLIBC_//' | sort -V | tail -1)
stated=$(grep -o 'glibc [0-9.]* or newer' "$root/README.md" | head -1 | cut -d' ' -f2 || true)
[ -n "$stated" ] || fail "the README states no glibc version (glibc X.Y or newer)"
[ "$(printf '%s\n%s\n' "$needed" "$stated" | sort -V | tail -1)" = "$stated" ] ||
  fail "the binary needs glibc $needed, the README says $stated"

# Uninstall: none of its files left.
env -i HOME="$home" PATH=/usr/bin:/bin sh "$unpacked/install.sh" --uninstall > uninstall.log
if [ -d "$home/.local" ]; then
  left=$(find "$home/.local" -mindepth 1 | head -5)
  [ -z "$left" ] || fail "install.sh --uninstall left: $left"
fi
echo "test-package: $(basename "$archive") ($(du -h "$archive" | cut -f1)) installs, runs, opens, completes and uninstalls (glibc $needed needed)"
