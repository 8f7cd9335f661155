#!/usr/bin/env bash
# Instrumented runs of the real window under Xvfb (the numbers in the README's Performance).
# Needs a release build (cargo build --release; `fill` also cargo build --release --example
# empty_window), Xvfb and xdotool. The window's instrumentation (GEARDYN_PERF=1) only
# observes: each measurement sets the window up from outside, with a settings file
# (`geardyn gui --settings FILE`) and key presses.
#
#   benches/window.sh fill            empty-window baseline, then both models filling the
#                                     whole-buffer view, then the full view paused (Space)
#   benches/window.sh drag [PRESET]   drag the speed slider, then click along it; latencies
#   benches/window.sh live [SECONDS] [default]
#                                     both models streaming into the whole-buffer view (or, with
#                                     `default`, the default view: one run, 16 periods); frame times
#   benches/window.sh soak [MINUTES]  both models streaming; RSS every 10 s to target/soak-rss.csv
set -euo pipefail
cd "$(dirname "$0")/.."
bin=target/release/geardyn
export XDG_RUNTIME_DIR="${XDG_RUNTIME_DIR:-/tmp/geardyn-xdg}"
mkdir -p "$XDG_RUNTIME_DIR" && chmod 700 "$XDG_RUNTIME_DIR"
work=$(mktemp -d)
display=:$((90 + RANDOM % 100))
Xvfb "$display" -screen 0 1600x1000x24 >/dev/null 2>&1 &
xvfb=$!
trap 'kill $xvfb 2>/dev/null || true' EXIT
export DISPLAY=$display
sleep 1.5

# A settings file: the default layout, with both models overlaid and the whole buffer in view
# (`full`; `fill` also at full pace instead of 5000 mesh periods/s), or the defaults.
settings() {
  case "$1" in
    fill) echo '{"overlay": true, "pace": null, "views": {"time_history": {"whole_buffer": true}}}' ;;
    full) echo '{"overlay": true, "views": {"time_history": {"whole_buffer": true}}}' ;;
    *) echo '{}' ;;
  esac >"$work/settings.json"
  echo "$work/settings.json"
}

case "${1:-fill}" in
  fill)
    echo "baseline (an empty window, crates/geardyn-gui/examples/empty_window.rs):"
    GEARDYN_PERF=1 timeout 12 target/release/examples/empty_window 2>&1 | grep "geardyn perf" | tail -1 || true
    GEARDYN_PERF=1 "$bin" gui --preset paper-fig4 --settings "$(settings fill)" >"$work/perf.log" 2>&1 &
    app=$!
    sleep 20 # both models fill their buffers (2 × 2^18 samples) at full pace
    # Pause (Space) with the keyboard focus on the window (Xvfb has no window manager).
    xdotool search --name "geardyn: gear transmission explorer" windowfocus --sync key space
    sleep 1
    before=$(grep -c "geardyn perf" "$work/perf.log" || true)
    # A paused window draws only when something happens: a key that does nothing (Shift), with
    # the pointer outside the window, gives the frames (300 of them make a report line).
    xdotool mousemove 1590 990
    for i in $(seq 0 400); do xdotool key shift; sleep 0.02; done
    kill "$app"
    echo "full view, worker paused:"
    grep "geardyn perf" "$work/perf.log" | tail -n +$((before + 1)) | tail -1
    ;;
  drag)
    GEARDYN_PERF=1 "$bin" gui --preset "${2:-paper-fig4}" --settings "$(settings default)" >"$work/perf.log" 2>&1 &
    app=$!
    sleep 4
    # Speed slider of the default layout: y = 209, x from 110.
    xdotool mousemove 110 209 mousedown 1
    for i in $(seq 0 60); do xdotool mousemove $((110 + i)) 209; sleep 0.05; done
    xdotool mouseup 1
    sleep 1
    for x in 150 120 170 130 160 140; do xdotool mousemove "$x" 209 click 1; sleep 0.6; done
    sleep 8
    kill "$app"
    grep "geardyn perf" "$work/perf.log" | tail -1
    ;;
  live | soak)
    view=full
    [ "${3:-full}" = default ] && view=default
    GEARDYN_PERF=1 "$bin" gui --preset paper-fig4 --settings "$(settings "$view")" >"$work/perf.log" 2>&1 &
    app=$!
    ;;&
  live)
    sleep "${2:-30}"
    kill "$app"
    grep "geardyn perf" "$work/perf.log"
    ;;
  soak)
    minutes=${2:-60}
    echo "seconds,rss_kib" >target/soak-rss.csv
    start=$(date +%s)
    while kill -0 "$app" 2>/dev/null && [ $(($(date +%s) - start)) -lt $((minutes * 60)) ]; do
      echo "$(($(date +%s) - start)),$(awk '/VmRSS/{print $2}' "/proc/$app/status")" >>target/soak-rss.csv
      sleep 10
    done
    kill "$app"
    awk -F, 'NR > 2 { if (min == "" || $2 < min) min = $2; if ($2 > max) max = $2 }
             END { print "RSS from 10 s on: min " min " KiB, max " max " KiB (" NR - 1 " samples)" }' target/soak-rss.csv
    ;;
  *)
    echo "usage: benches/window.sh fill | drag [PRESET] | live [SECONDS] [default] | soak [MINUTES]" >&2
    exit 2
    ;;
esac
