#!/usr/bin/env bash
# Builds the portable archive target/package/geardyn-VERSION-x86_64-linux.tar.gz: the release
# binary, its shell completions and manual pages (made by the binary itself), the desktop
# entry, the AppStream metainfo and the icons (packaging/), the README and the licences, and install.sh (installs under
# ~/.local, `--uninstall` removes). The version is Cargo.toml's. Prints the archive's path.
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
cp "$bin" "$stage/bin/geardyn"
strip "$stage/bin/geardyn" 2>/dev/null || true
"$bin" man --out "$stage/man" >/dev/null
"$bin" completions bash > "$stage/completions/geardyn.bash"
"$bin" completions zsh > "$stage/completions/_geardyn"
"$bin" completions fish > "$stage/completions/geardyn.fish"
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
cp packaging/install.sh "$stage/install.sh"
chmod 755 "$stage/install.sh"
tar -C target/package -czf "target/package/$name.tar.gz" "$name"
echo "target/package/$name.tar.gz"
