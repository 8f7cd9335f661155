#!/bin/sh
# Installs geardyn from this unpacked archive under ~/.local (or PREFIX): the binary, the shell
# completions, the manual pages, the desktop entry, the AppStream metainfo and the icons, the
# Python package's wheel (share/geardyn: `pip install` it), the README and the licences;
# `install.sh --uninstall` removes exactly what it installed (the list it kept).
set -eu
here=$(cd "$(dirname "$0")" && pwd)
prefix=${PREFIX:-$HOME/.local}
manifest=$prefix/share/geardyn/installed-files

# The desktop's caches: the scenario file type and the desktop entry's MIME type.
refresh() {
  if command -v update-mime-database > /dev/null && [ -d "$prefix/share/mime/packages" ]; then
    update-mime-database "$prefix/share/mime" 2>/dev/null || true
  fi
  if command -v update-desktop-database > /dev/null && [ -d "$prefix/share/applications" ]; then
    update-desktop-database "$prefix/share/applications" 2>/dev/null || true
  fi
}

uninstall() {
  if [ ! -f "$manifest" ]; then
    echo "geardyn is not installed under $prefix (no $manifest)" >&2
    exit 2
  fi
  made_mime=false
  [ -f "$prefix/share/geardyn/made-mime-database" ] && made_mime=true
  list=$(mktemp)
  { cat "$manifest"; echo share/geardyn/installed-files; echo share/geardyn/made-mime-database; } > "$list"
  while IFS= read -r file; do
    rm -f "$prefix/$file"
    # Its directories, up to the prefix, where they are now empty.
    dir=$(dirname "$file")
    while [ "$dir" != . ] && rmdir "$prefix/$dir" 2>/dev/null; do
      dir=$(dirname "$dir")
    done
  done < "$list"
  rm -f "$list"
  if $made_mime && [ ! -d "$prefix/share/mime/packages" ]; then
    rm -rf "$prefix/share/mime"
  fi
  refresh
  # The desktop database made for geardyn alone.
  if [ -d "$prefix/share/applications" ] && [ -z "$(ls "$prefix/share/applications" | grep -v '^mimeinfo.cache$')" ]; then
    rm -f "$prefix/share/applications/mimeinfo.cache"
    rmdir "$prefix/share/applications" 2>/dev/null || true
  fi
  rmdir "$prefix/share" "$prefix" 2>/dev/null || true
  echo "geardyn removed from $prefix"
}

case "${1:-}" in
  --uninstall) uninstall; exit 0 ;;
  "") ;;
  *) echo "usage: install.sh [--uninstall]   (PREFIX=$prefix)" >&2; exit 2 ;;
esac

mkdir -p "$prefix/share/geardyn"
: > "$manifest.new"
# The MIME database under the prefix is generated: made by this install, it goes with it.
[ -d "$prefix/share/mime" ] || touch "$prefix/share/geardyn/made-mime-database"
put() { # put SOURCE DEST (DEST relative to the prefix) MODE
  mkdir -p "$prefix/$(dirname "$2")"
  cp "$here/$1" "$prefix/$2.new.$$" && chmod "$3" "$prefix/$2.new.$$" && mv "$prefix/$2.new.$$" "$prefix/$2"
  echo "$2" >> "$manifest.new"
}
put bin/geardyn bin/geardyn 755
for page in "$here"/man/*.1; do
  put "man/$(basename "$page")" "share/man/man1/$(basename "$page")" 644
done
put completions/geardyn.bash share/bash-completion/completions/geardyn 644
put completions/_geardyn share/zsh/site-functions/_geardyn 644
put completions/geardyn.fish share/fish/vendor_completions.d/geardyn.fish 644
put share/applications/geardyn.desktop share/applications/geardyn.desktop 644
put share/mime/packages/geardyn.xml share/mime/packages/geardyn.xml 644
put share/metainfo/io.github.geardyn.geardyn.metainfo.xml share/metainfo/io.github.geardyn.geardyn.metainfo.xml 644
put share/icons/hicolor/scalable/apps/geardyn.svg share/icons/hicolor/scalable/apps/geardyn.svg 644
for icon in "$here"/share/icons/hicolor/*x*/apps/geardyn.png; do
  size=$(basename "$(dirname "$(dirname "$icon")")")
  put "share/icons/hicolor/$size/apps/geardyn.png" "share/icons/hicolor/$size/apps/geardyn.png" 644
done
for doc in README.md LICENSE-MIT LICENSE-APACHE; do
  put "doc/$doc" "share/doc/geardyn/$doc" 644
done
for wheel in "$here"/share/geardyn/geardyn-*.whl; do
  put "share/geardyn/$(basename "$wheel")" "share/geardyn/$(basename "$wheel")" 644
done
for gearbox in "$here"/share/geardyn/gearbox/*.toml; do
  put "share/geardyn/gearbox/$(basename "$gearbox")" "share/geardyn/gearbox/$(basename "$gearbox")" 644
done
mv "$manifest.new" "$manifest"
refresh
echo "geardyn $("$prefix/bin/geardyn" --version | cut -d' ' -f2-) installed under $prefix"
case ":$PATH:" in
  *":$prefix/bin:"*) ;;
  *) echo "add $prefix/bin to your PATH to run geardyn" ;;
esac
