#!/usr/bin/env bash
# The Debian package on a bare Debian machine (issue 20): a minimal system of this machine's
# release (debootstrap --variant=minbase) in a temporary folder, where `apt-get install
# ./geardyn_*.deb` must bring in everything the window needs; then, with Xvfb added for the
# display alone, the window opens as the user nobody and its screenshot is not blank. Prints
# what apt fetched and how long the install and the first window took. Needs root, debootstrap
# and Debian's mirror (CI installs debootstrap); elsewhere it says so and passes, in CI it fails.
# Exit 1 naming what failed.
set -euo pipefail
cd "$(dirname "$0")/.."
root=$(pwd)
fail() { echo "test-deb-bare: $*" >&2; exit 1; }
if [ "$(id -u)" -ne 0 ] || ! command -v debootstrap > /dev/null; then
  [ -z "${CI:-}" ] || fail "CI must run as root with debootstrap (see .ci/run)"
  echo "test-deb-bare: not root with debootstrap: the package is not tried on a bare system" >&2
  exit 0
fi
deb=$root/$(bash scripts/package.sh | grep '\.deb$')
release=$(. /etc/os-release && echo "$VERSION_CODENAME")
bare=$(mktemp -d /tmp/geardyn-bare.XXXXXX)
chmod 755 "$bare" # the system's root: its users (nobody, _apt) must enter it
cleanup() {
  umount -l "$bare/dev" "$bare/proc" 2>/dev/null || true
  rm -rf --one-file-system "$bare"
}
trap cleanup EXIT
seconds() { awk -v a="$1" -v b="$(date +%s.%N)" 'BEGIN { printf "%.1f", b - a }'; }
in_bare() { DEBIAN_FRONTEND=noninteractive chroot "$bare" "$@"; }

debootstrap --variant=minbase "$release" "$bare" http://deb.debian.org/debian > "$bare.log" 2>&1 ||
  fail "debootstrap $release failed: $(tail -3 "$bare.log")"
rm -f "$bare.log"
mount --bind /proc "$bare/proc"
mount --bind /dev "$bare/dev"
cp "$deb" "$bare/tmp/"
in_bare apt-get update -qq > /dev/null
before=$(in_bare dpkg-query -W -f='${Package}\n' | wc -l)

start=$(date +%s.%N)
in_bare apt-get install -y -q --no-install-recommends "/tmp/$(basename "$deb")" > "$bare/apt.log" 2>&1 ||
  fail "apt-get install on the bare system failed: $(tail -5 "$bare/apt.log")"
install_time=$(seconds "$start")
fetched=$(grep -o 'Need to get [^ ]* [kMG]B' "$bare/apt.log" | awk '{print $4, $5}' || true)
brought=$(( $(in_bare dpkg-query -W -f='${Package}\n' | wc -l) - before - 1 ))

# The display alone (not geardyn's to bring in), then the window as nobody.
in_bare apt-get install -y -qq --no-install-recommends xvfb xauth > "$bare/xvfb.log" 2>&1 ||
  fail "Xvfb would not install on the bare system: $(tail -3 "$bare/xvfb.log")"
mkdir -p "$bare/tmp/home"
in_bare chown nobody /tmp/home
start=$(date +%s.%N)
in_bare runuser -u nobody -- env -i HOME=/tmp/home PATH=/usr/bin:/bin xvfb-run -a \
  -s "-screen 0 1280x820x24" geardyn gui --screenshot /tmp/home/window.png --frames 30 > "$bare/gui.log" 2>&1 ||
  fail "the window did not open on the bare system: $(tail -3 "$bare/gui.log")"
window_time=$(seconds "$start")
python3 scripts/lib/not_blank.py "$bare/tmp/home/window.png" || fail "the window's screenshot on the bare system is blank"
echo "test-deb-bare: on a bare Debian $release, apt-get install brought in $brought packages (fetched ${fetched:-nothing}) in $install_time s; the window's screenshot after 30 frames took $window_time s"
