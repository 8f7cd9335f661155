# The checks an installed geardyn passes, however it was installed (sourced by
# scripts/test-package.sh for the archive and scripts/test-deb.sh for the Debian package).
# Each runs the installed program the way its user would: through "${as_user[@]}" (a command
# prefix the caller sets: a clean environment, the user's home, maybe another user), from the
# current directory (outside the source tree). Each calls `fail` (the caller's) with what
# failed.

lib_dir=$(cd "$(dirname "${BASH_SOURCE[0]}")" && pwd)

# check_study GEARDYN OUT: a short paper-fig4 run writes its summary into OUT.
check_study() {
  "${as_user[@]}" "$1" run --preset paper-fig4 --set transient_periods=50 --set record_periods=32 \
    --set lyapunov_periods=50 --out "$2" > run.log || fail "the installed run failed: $(tail -3 run.log)"
  grep -q '"classification"' "$2/summary.json" || fail "the installed run wrote no summary"
}

# check_gearboxes GEARDYN DIR: every gearbox file installed in DIR is one `geardyn info
# --gearbox` reads, with its meshes and natural frequencies.
check_gearboxes() {
  local file found=0
  for file in "$2"/*.toml; do
    [ -f "$file" ] || continue
    found=1
    "${as_user[@]}" "$1" info --gearbox "$file" > gearbox.log 2>&1 \
      || fail "the installed info --gearbox $file failed: $(tail -2 gearbox.log)"
    grep -q '^mesh 0: ' gearbox.log && grep -q '^natural frequencies' gearbox.log \
      || fail "info --gearbox $file says no mesh or no natural frequency: $(head -3 gearbox.log)"
  done
  [ "$found" = 1 ] || fail "no gearbox file installed in $2"
}

# check_window GEARDYN PNG [ARG...]: the installed window under Xvfb takes a screenshot (after
# 30 frames) that is not blank. Without xvfb-run (not in CI) it says so and passes.
check_window() {
  local bin=$1 png=$2
  shift 2
  if ! command -v xvfb-run > /dev/null; then
    [ -z "${CI:-}" ] || fail "CI must provide xvfb-run (see .ci/run)"
    echo "no xvfb-run here: the installed window is not opened" >&2
    return
  fi
  "${as_user[@]}" xvfb-run -a -s "-screen 0 1280x820x24" "$bin" gui "$@" --screenshot "$png" \
    --frames 30 > gui.log 2>&1 || fail "the installed window did not take its screenshot: $(tail -3 gui.log)"
  python3 "$lib_dir/not_blank.py" "$png" || fail "the installed window's screenshot is blank"
}

# check_man [MANPATH]: `man geardyn` and `man geardyn-run` render (without MANPATH: from the
# system's manual pages).
check_man() {
  command -v man > /dev/null || { [ -z "${CI:-}" ] || fail "CI must provide man (man-db)"; return; }
  local path=()
  [ $# -eq 0 ] || path=(MANPATH="$1")
  "${as_user[@]}" "${path[@]}" man -P cat geardyn 2>/dev/null | grep -q 'geardyn-run' ||
    fail "man geardyn does not render"
  "${as_user[@]}" "${path[@]}" man -P cat geardyn-run 2>/dev/null | grep -q -- '--preset' ||
    fail "man geardyn-run does not render"
}

# check_completion FILE: bash's completion from FILE completes a subcommand and a preset name.
check_completion() {
  local completion=$1
  completes() { # completes WORD... : what bash's completion offers for the last word
    bash -c "source '$completion'; COMP_WORDS=($*); COMP_CWORD=$(($# - 1)); COMP_LINE='$*'; \
      COMP_POINT=\${#COMP_LINE}; _geardyn geardyn '${!#}' '${*: -2:1}'; printf '%s\n' \"\${COMPREPLY[@]}\""
  }
  [ "$(completes geardyn ru)" = run ] || fail "bash does not complete 'geardyn ru' to run"
  completes geardyn map --preset regime | grep -qx regime-map || fail "bash does not complete a preset name"
}

# check_desktop ENTRY METAINFO: desktop-file-validate and appstreamcli accept them, and the
# entry opens a scenario file.
check_desktop() {
  [ -f "$1" ] || fail "no desktop entry at $1"
  [ -f "$2" ] || fail "no AppStream metainfo at $2"
  grep -q '^Exec=geardyn gui %f$' "$1" || fail "the desktop entry does not open a file"
  if command -v desktop-file-validate > /dev/null; then
    desktop-file-validate "$1" || fail "desktop-file-validate refuses the desktop entry"
  elif [ -n "${CI:-}" ]; then
    fail "CI must provide desktop-file-validate (desktop-file-utils, see .ci/run)"
  fi
  if command -v appstreamcli > /dev/null; then
    appstreamcli validate --no-net "$2" > appstream.log || fail "appstreamcli refuses the metainfo: $(cat appstream.log)"
  elif [ -n "${CI:-}" ]; then
    fail "CI must provide appstreamcli (appstream, see .ci/run)"
  fi
}

# check_mime MIME_DIR APPLICATIONS_DIR: the shared MIME database knows the scenario file type
# and the desktop database opens it with geardyn (a double-click on a saved scenario).
check_mime() {
  if command -v update-mime-database > /dev/null; then
    [ -f "$1/application/x-geardyn-scenario.xml" ] || fail "the MIME database in $1 has no application/x-geardyn-scenario"
  elif [ -n "${CI:-}" ]; then
    fail "CI must provide update-mime-database (shared-mime-info, see .ci/run)"
  fi
  if command -v update-desktop-database > /dev/null; then
    grep -q 'application/x-geardyn-scenario=geardyn.desktop' "$2/mimeinfo.cache" ||
      fail "the desktop database in $2 does not open scenarios with geardyn"
  fi
}

# check_python WHEELS ENV STUDY: the Python package's wheel that the install put in WHEELS,
# pip-installed into a fresh virtual environment ENV of the system's python3 with no cargo on
# the PATH (numpy from PyPI), integrates check_study's scenario and gets the installed command
# line's classification and DTE (STUDY/summary.json).
check_python() {
  local wheels=$1 env=$2 study=$3 wheel
  wheel=$(ls "$wheels"/geardyn-*-abi3-*.whl 2>/dev/null | head -1)
  [ -n "$wheel" ] || fail "no Python wheel (geardyn-*-abi3-*.whl) in $wheels"
  if "${as_user[@]}" sh -c 'command -v cargo' > /dev/null; then
    fail "cargo is on the user's PATH: the test would not show that the wheel needs no Rust"
  fi
  "${as_user[@]}" python3 -m venv "$env" > venv.log 2>&1 ||
    fail "python3 -m venv failed: $(tail -3 venv.log)"
  "${as_user[@]}" "$env/bin/pip" install --quiet "$wheel" > pip.log 2>&1 ||
    fail "pip install $wheel failed: $(tail -3 pip.log)"
  "${as_user[@]}" "$env/bin/python" -c '
import json, sys
import geardyn
assert geardyn.__file__.startswith(sys.prefix), geardyn.__file__
cli = json.load(open(sys.argv[1]))
run = geardyn.run("paper-fig4", transient_periods=50, record_periods=32, lyapunov_periods=50)
assert run.classification == cli["classification"], (run.classification, cli["classification"])
dte = run.summary["dte_rms"]
assert abs(dte - cli["dte_rms"]) <= 1e-12 * abs(cli["dte_rms"]), (dte, cli["dte_rms"])
print(run.classification, dte)
' "$study/summary.json" > python.log 2>&1 ||
    fail "the installed Python package did not match the command line: $(tail -3 python.log)"
}
