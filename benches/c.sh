#!/usr/bin/env bash
# geardyn's sweep against the hand-written C baseline of the same equations
# (benches/c/coupled_sweep.c: scalar RK4 on the tabulated excitation, values in parallel with
# OpenMP), the 400-value paper-fig4 sweep from the equilibrium (500 transient + 200 recorded
# mesh periods, 256 steps each), whole processes timed in turn.
#
#   benches/c.sh [PAIRS]        (default 5)
#
# Needs gcc with OpenMP, python3 and a release build (cargo build --release); builds the example that
# writes the C program's input. First checks that the two compute the same numbers: δ1's RMS
# and peak-to-peak of the first 40 values (periodic: their record windows agree to 1e-8; the
# chaotic ones beyond part with the last bits), then prints each pair's wall times and ratio.
set -euo pipefail
cd "$(dirname "$0")/.."
pairs=${1:-5}
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
cargo build --release --quiet -p geardyn --example c_sweep_input
gcc -O3 -march=native -fopenmp benches/c/coupled_sweep.c -lm -o "$work/coupled_sweep"
target/release/examples/c_sweep_input >"$work/input.txt"
sweep=(target/release/geardyn sweep --preset paper-fig4 --param paper_speed --from 0.5 --to 8
  --steps 400 --start equilibrium --out "$work/sweep.csv")
"${sweep[@]}" >/dev/null
"$work/coupled_sweep" <"$work/input.txt" >"$work/c.txt"
# geardyn's CSV: a row a Poincaré point; the value's DTE columns repeat on each.
python3 - "$work/sweep.csv" "$work/c.txt" <<'PY'
import csv, sys
rows = {}
for r in csv.DictReader(open(sys.argv[1])):
    rows.setdefault(float(r["paper_speed"]), (float(r["dte_rms [b_c]"]), float(r["dte_peak_to_peak [b_c]"])))
c = [tuple(map(float, line.split())) for line in open(sys.argv[2])]
worst = 0.0
for value, rms, p2p in c[:40]:
    want = rows[min(rows, key=lambda v: abs(v - value))]
    worst = max(worst, abs(rms - want[0]) / want[0], abs(p2p - want[1]) / want[1])
print(f"the same numbers: the first 40 values' DTE RMS and peak-to-peak within {worst:.1e} relative")
sys.exit(0 if worst < 1e-8 else 1)
PY
seconds() {
  local start end
  start=$(date +%s.%N)
  "$@" >/dev/null
  end=$(date +%s.%N)
  awk -v a="$start" -v b="$end" 'BEGIN { print b - a }'
}
field() { grep -m1 "^$1" /proc/cpuinfo | cut -d: -f2 | sed 's/^ //'; }
echo "CPU: $(field 'model name') (family $(field 'cpu family'), model $(field 'model\s')), $(nproc) cores"
for i in $(seq "$pairs"); do
  g=$(seconds "${sweep[@]}")
  c=$(seconds sh -c "exec '$work/coupled_sweep' <'$work/input.txt'")
  awk -v i="$i" -v g="$g" -v c="$c" \
    'BEGIN { printf "pair %d: geardyn %.3f s, C %.3f s, ratio %.3f\n", i, g, c, g / c }'
done
