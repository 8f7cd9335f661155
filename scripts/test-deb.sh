#!/usr/bin/env bash
# The Debian package tested as a user installs it (issue 20): scripts/package.sh builds it,
# `apt-get install ./geardyn_*.deb` puts it on this machine, and then, from a directory outside
# the source tree and as the user nobody, the installed /usr/bin/geardyn passes
# scripts/lib/installed-checks.sh (a study, the window under Xvfb, `man geardyn`, bash
# completion, the desktop entry, the metainfo, the scenario file type, the Python wheel
# pip-installed into a fresh virtual environment without cargo). Every shared library
# the window loaded (ld.so's own record of it) belongs to a package that the .deb's Depends
# bring in, so apt on a bare machine installs what the window needs. `apt-get purge` then
# leaves none of its files. Needs root (apt); elsewhere it says so and passes, in CI it fails.
# Exit 1 naming what failed.
set -euo pipefail
cd "$(dirname "$0")/.."
root=$(pwd)
fail() { echo "test-deb: $*" >&2; exit 1; }
if [ "$(id -u)" -ne 0 ] || ! command -v apt-get > /dev/null; then
  [ -z "${CI:-}" ] || fail "CI must run as root on a Debian machine (apt-get)"
  echo "test-deb: not root on a Debian machine: the Debian package is not installed" >&2
  exit 0
fi
if dpkg-query -W -f='${Status}' geardyn 2>/dev/null | grep -q "install ok installed"; then
  fail "geardyn is installed on this machine already; the test would remove it (apt-get purge geardyn first)"
fi
source scripts/lib/installed-checks.sh
deb=$root/$(bash scripts/package.sh | grep '\.deb$')
home=$(mktemp -d /tmp/geardyn-deb-user.XXXXXX)
chown nobody "$home"
purge() { DEBIAN_FRONTEND=noninteractive apt-get purge -y -qq geardyn > /dev/null 2>&1 || true; }
trap 'purge; rm -rf "$home"' EXIT
as_user=(runuser -u nobody -- env -i HOME="$home" PATH=/usr/bin:/bin)

start=$(date +%s.%N)
DEBIAN_FRONTEND=noninteractive apt-get install -y -qq --no-install-recommends "$deb" > "$home/apt.log" 2>&1 ||
  fail "apt-get install refused the package: $(tail -5 "$home/apt.log")"
installed=$(command -v geardyn)
[ "$installed" = /usr/bin/geardyn ] || fail "geardyn is not at /usr/bin/geardyn but at '$installed'"
cd "$home"
"${as_user[@]}" geardyn --version | grep -q '^geardyn 0' || fail "the installed geardyn has no version"

# The window first, timed from apt-get install, with ld.so recording what it loads.
as_user+=(LD_DEBUG=files LD_DEBUG_OUTPUT="$home/ld")
check_window geardyn "$home/window.png"
first_window=$(awk -v a="$start" -v b="$(date +%s.%N)" 'BEGIN { print b - a }')
unset 'as_user[-1]' 'as_user[-1]'

# Every library the window loaded (the record of geardyn's process, not Xvfb's) comes from a
# package that the Depends bring in.
window_log=$(grep -l 'needed by geardyn\|needed by /usr/bin/geardyn' "$home"/ld.*) ||
  fail "ld.so kept no record of the window's process"
owners=$(grep -ho 'calling init: /[^ ]*' $window_log | cut -d' ' -f3 | sort -u | while read -r lib; do
  for path in "$lib" "$(readlink -f "$lib")" "${lib#/usr}" "/usr$lib"; do
    dpkg-query -S "$path" 2>/dev/null | cut -d: -f1 && break
  done
done | sort -u)
[ -n "$owners" ] || fail "ld.so recorded no library of the window"
closure=$(apt-cache depends --recurse --no-recommends --no-suggests --no-conflicts --no-breaks \
  --no-replaces --no-enhances geardyn | grep -v '^ ' | tr -d '<>' | sort -u)
missing=$(comm -23 <(echo "$owners") <(echo "$closure"))
[ -z "$missing" ] || fail "the window loads libraries of packages the .deb does not bring in: $(echo $missing)"

check_study geardyn "$home/fig4"
check_python /usr/share/geardyn "$home/venv" "$home/fig4"
check_gearboxes geardyn /usr/share/geardyn/gearbox
check_man
check_completion /usr/share/bash-completion/completions/geardyn
check_desktop /usr/share/applications/geardyn.desktop /usr/share/metainfo/io.github.geardyn.geardyn.metainfo.xml
check_mime /usr/share/mime /usr/share/applications
for doc in README.md copyright LICENSE-MIT LICENSE-APACHE; do
  [ -f "/usr/share/doc/geardyn/$doc" ] || fail "no /usr/share/doc/geardyn/$doc"
done
for shell in /usr/share/zsh/vendor-completions/_geardyn /usr/share/fish/vendor_completions.d/geardyn.fish; do
  [ -f "$shell" ] || fail "no $shell"
done

# Removal: none of its files left.
files=$(dpkg-query -L geardyn)
purge
dpkg-query -W -f='${Status}' geardyn 2>/dev/null | grep -q "install ok installed" && fail "apt-get purge left geardyn installed"
left=$(echo "$files" | while read -r f; do [ -f "$f" ] || [ -L "$f" ] && echo "$f"; done || true)
[ -z "$left" ] || fail "apt-get purge left: $(echo $left | head -c 300)"
for dir in /usr/share/doc/geardyn; do [ ! -e "$dir" ] || fail "apt-get purge left $dir"; done
size=$(du -h "$deb" | cut -f1)
installed_kb=$(dpkg-deb -f "$deb" Installed-Size)
printf 'test-deb: %s (%s, %s MB installed) installs with apt, runs as nobody, opens (%.1f s from apt-get install to the window'"'"'s screenshot), loads only libraries its Depends bring in (%s packages), and purges clean\n' \
  "$(basename "$deb")" "$size" "$((installed_kb / 1024))" "$first_window" "$(echo "$owners" | wc -l)"
