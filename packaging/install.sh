#!/bin/sh
# Installs geardyn from this unpacked archive under ~/.local (or PREFIX): the binary, the shell
# completions, the manual pages, the desktop entry, the AppStream metainfo and the icons, the
# README and the licences; `install.sh --uninstall` removes exactly what it installed (the list
# it kept).
set -eu
here=$(cd "$(dirname "$0")" && pwd)
prefix=${PREFIX:-$HOME/.local}
manifest=$prefix/share/geardyn/installed-files

uninstall() {
  if [ ! -f "$manifest" ]; then
    echo "geardyn is not installed under $prefix (no $manifest)" >&2
    exit 2
  fi
  list=$(mktemp)
  { cat "$manifest"; echo share/geardyn/installed-files; } > "$list"
  while IFS= read -r file; do
    rm -f "$prefix/$file"
    # Its directories, up to the prefix, where they are now empty.
    dir=$(dirname "$file")
    while [ "$dir" != . ] && rmdir "$prefix/$dir" 2>/dev/null; do
      dir=$(dirname "$dir")
    done
  done < "$list"
  rm -f "$list"
  echo "geardyn removed from $prefix"
}

case "${1:-}" in
  --uninstall) uninstall; exit 0 ;;
  "") ;;
  *) echo "usage: install.sh [--uninstall]   (PREFIX=$prefix)" >&2; exit 2 ;;
esac

mkdir -p "$prefix/share/geardyn"
: > "$manifest.new"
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
put share/metainfo/io.github.geardyn.geardyn.metainfo.xml share/metainfo/io.github.geardyn.geardyn.metainfo.xml 644
put share/icons/hicolor/scalable/apps/geardyn.svg share/icons/hicolor/scalable/apps/geardyn.svg 644
for icon in "$here"/share/icons/hicolor/*x*/apps/geardyn.png; do
  size=$(basename "$(dirname "$(dirname "$icon")")")
  put "share/icons/hicolor/$size/apps/geardyn.png" "share/icons/hicolor/$size/apps/geardyn.png" 644
done
for doc in README.md LICENSE-MIT LICENSE-APACHE; do
  put "doc/$doc" "share/doc/geardyn/$doc" 644
done
mv "$manifest.new" "$manifest"
echo "geardyn $("$prefix/bin/geardyn" --version | cut -d' ' -f2-) installed under $prefix"
case ":$PATH:" in
  *":$prefix/bin:"*) ;;
  *) echo "add $prefix/bin to your PATH to run geardyn" ;;
esac
