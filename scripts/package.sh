#!/usr/bin/env bash
# Builds geardyn's two packages from one release build, with the version from Cargo.toml, and
# prints their paths:
# - the Debian package target/package/geardyn_VERSION-1_amd64.deb, by cargo-deb from
#   Cargo.toml's [package.metadata.deb] (cargo-deb is compiled from crates.io into target/tools
#   the first time, about two minutes);
# - the portable archive target/package/geardyn-VERSION-x86_64-linux.tar.gz with install.sh
#   (installs under ~/.local, `--uninstall` removes).
# Both hold the binary, its shell completions and manual pages (made by the binary itself),
# the desktop entry, the AppStream metainfo, the scenario file type and the icons (packaging/),
# the Python package's abi3 wheel (scripts/lib/wheel.sh; /usr/share/geardyn in the .deb,
# ~/.local/share/geardyn from the archive), the README and the licences.
set -euo pipefail
cd "$(dirname "$0")/.."
version=$(cargo metadata --no-deps --format-version 1 |
  python3 -c 'import json,sys; print(next(p["version"] for p in json.load(sys.stdin)["packages"] if p["name"] == "geardyn-cli"))')
cargo build --release --quiet -p geardyn-cli
name=geardyn-$version-x86_64-linux
stage=target/package/$name
rm -rf "$stage" "target/package/$name.tar.gz"
mkdir -p "$stage"/{bin,man,completions,doc,share/applications,share/metainfo,share/mime/packages,share/icons/hicolor/scalable/apps}
bin=target/release/geardyn
generated=target/package/generated
rm -rf "$generated"
mkdir -p "$generated/man" "$generated/completions"
"$bin" man --out "$generated/man" >/dev/null
"$bin" completions bash > "$generated/completions/geardyn.bash"
"$bin" completions zsh > "$generated/completions/_geardyn"
"$bin" completions fish > "$generated/completions/geardyn.fish"
# The Python package's wheel, for `pip install` without Rust.
root=$(pwd)
source scripts/lib/wheel.sh
build_wheel "$generated/wheel"

# The Debian package.
deb_tool=target/tools/bin/cargo-deb
[ -x "$deb_tool" ] || cargo install --quiet --locked --root target/tools cargo-deb@3.8.0
rm -f target/package/geardyn_*.deb
"$deb_tool" --no-build --quiet -p geardyn-cli --output target/package/ > /dev/null

# The portable archive.
cp "$bin" "$stage/bin/geardyn"
strip "$stage/bin/geardyn" 2>/dev/null || true
cp "$generated"/man/*.1 "$stage/man/"
cp "$generated"/completions/* "$stage/completions/"
cp packaging/geardyn.desktop "$stage/share/applications/"
cp packaging/geardyn-mime.xml "$stage/share/mime/packages/geardyn.xml"
cp packaging/geardyn.metainfo.xml "$stage/share/metainfo/io.github.geardyn.geardyn.metainfo.xml"
cp packaging/geardyn.svg "$stage/share/icons/hicolor/scalable/apps/"
for icon in packaging/icons/geardyn-*.png; do
  size=${icon##*-}; size=${size%.png}
  mkdir -p "$stage/share/icons/hicolor/${size}x${size}/apps"
  cp "$icon" "$stage/share/icons/hicolor/${size}x${size}/apps/geardyn.png"
done
cp README.md LICENSE-MIT LICENSE-APACHE "$stage/doc/"
mkdir -p "$stage/share/geardyn"
cp "$generated"/wheel/geardyn-*.whl "$stage/share/geardyn/"
mkdir -p "$stage/share/geardyn/gearbox"
cp presets/gearbox/*.toml "$stage/share/geardyn/gearbox/"
cp packaging/install.sh "$stage/install.sh"
chmod 755 "$stage/install.sh"
tar -C target/package -czf "target/package/$name.tar.gz" "$name"
echo "target/package/$name.tar.gz"
echo target/package/geardyn_"$version"-*_amd64.deb
