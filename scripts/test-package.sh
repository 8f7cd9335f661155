#!/usr/bin/env bash
# The portable archive tested as a user installs it (issue 20): scripts/package.sh builds it;
# it is unpacked into a fresh home, `install.sh` puts it under ~/.local, and from outside the
# source tree the installed geardyn passes scripts/lib/installed-checks.sh (a study, the window
# under Xvfb, manual pages, bash completion, desktop entry, metainfo, the scenario file type,
# the Python wheel pip-installed into a fresh virtual environment without cargo)
# and needs no newer glibc than the README says; `install.sh --uninstall` then leaves none of
# its files. Exit 1 naming what failed.
set -euo pipefail
cd "$(dirname "$0")/.."
root=$(pwd)
source scripts/lib/installed-checks.sh
archive=$root/$(bash scripts/package.sh | grep '\.tar\.gz$')
home=$(mktemp -d)
trap 'rm -rf "$home"' EXIT
fail() { echo "test-package: $*" >&2; exit 1; }
as_user=(env -i HOME="$home" PATH=/usr/bin:/bin)

tar -C "$home" -xzf "$archive"
unpacked=$(echo "$home"/geardyn-*-x86_64-linux)
cd "$home"
"${as_user[@]}" sh "$unpacked/install.sh" > install.log
installed=$home/.local/bin/geardyn
[ -x "$installed" ] || fail "install.sh put no geardyn in ~/.local/bin"
"$installed" --version | grep -q '^geardyn ' || fail "the installed geardyn has no version"

check_study "$installed" "$home/fig4"
check_python "$home/.local/share/geardyn" "$home/venv" "$home/fig4"
check_gearboxes "$installed" "$home/.local/share/geardyn/gearbox"
# The window on the run's scenario file, as a double-click opens it.
check_window "$installed" "$home/window.png" "$home/fig4/scenario.toml"
check_man "$home/.local/share/man"
check_completion "$home/.local/share/bash-completion/completions/geardyn"
check_desktop "$home/.local/share/applications/geardyn.desktop" \
  "$home/.local/share/metainfo/io.github.geardyn.geardyn.metainfo.xml"
check_mime "$home/.local/share/mime" "$home/.local/share/applications"

needed=$(objdump -T "$installed" | grep -o 'GLIBC_[0-9.]*' | sed 's/GLIBC_//' | sort -V | tail -1)
stated=$(grep -o 'glibc [0-9.]* or newer' "$root/README.md" | head -1 | cut -d' ' -f2 || true)
[ -n "$stated" ] || fail "the README states no glibc version (glibc X.Y or newer)"
[ "$(printf '%s\n%s\n' "$needed" "$stated" | sort -V | tail -1)" = "$stated" ] ||
  fail "the binary needs glibc $needed, the README says $stated"

# Uninstall: none of its files left.
"${as_user[@]}" sh "$unpacked/install.sh" --uninstall > uninstall.log
if [ -d "$home/.local" ]; then
  left=$(find "$home/.local" -mindepth 1 | head -5)
  [ -z "$left" ] || fail "install.sh --uninstall left: $left"
fi
echo "test-package: $(basename "$archive") ($(du -h "$archive" | cut -f1)) installs, runs, opens, completes and uninstalls (glibc $needed needed)"
