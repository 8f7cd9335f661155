#!/usr/bin/env bash
# The README's figures for reports, made again from data alone: a paper-fig4 run, the
# regime-map preset's map (with λ), the jump-phenomenon preset's sweep and continuation and
# the coexisting-attractors preset's basins, then `geardyn plot` of each as the README shows
# them.
#
#   bash examples/figures.sh [DATA_DIR] [FIGURE_DIR]
#
# DATA_DIR (default target/figures-data) gets the data, FIGURE_DIR (default
# assets/figures) the figures. GEARDYN names the binary (default target/release/geardyn).
set -euo pipefail
cd "$(dirname "$0")/.."
geardyn=${GEARDYN:-target/release/geardyn}
data=${1:-target/figures-data}
figures=${2:-assets/figures}
mkdir -p "$data" "$figures"
"$geardyn" run --preset paper-fig4 --out "$data/fig4"
"$geardyn" map --preset regime-map --lyapunov 200 --out "$data/regime-map.csv"
"$geardyn" curves --preset regime-map --kind all --out "$data/regime-curves.csv"
"$geardyn" plot poincare --from "$data/fig4" --out "$figures/fig4-poincare.svg"
"$geardyn" plot spectrum --from "$data/fig4" --out "$figures/fig4-spectrum.svg"
"$geardyn" plot history --from "$data/fig4" --out "$figures/fig4-history.pdf" --size 170x60
"$geardyn" plot map --from "$data/regime-map.csv" --out "$figures/regime-map.svg" --size 120x85
"$geardyn" plot map --from "$data/regime-map.csv" --out "$figures/regime-map.png" --size 120x85 --dpi 150
"$geardyn" plot map --from "$data/regime-map.csv" --from "$data/regime-curves.csv" \
  --out "$figures/regime-map-curves.png" --size 120x85 --dpi 150
"$geardyn" sweep --preset jump-phenomenon --direction both --steps 120 --out "$data/jump-sweep.csv"
"$geardyn" continue --preset jump-phenomenon --out "$data/jump-continue.csv"
for format in svg png; do
  "$geardyn" plot response --from "$data/jump-sweep.csv" --from "$data/jump-continue.csv" \
    --out "$figures/jump-response.$format" --size 120x80 --dpi 150
done
"$geardyn" plot bifurcation --from "$data/jump-sweep.csv" --out "$figures/jump-bifurcation.pdf"
"$geardyn" basins --preset coexisting-attractors --out "$data/basins.csv"
"$geardyn" plot basins --from "$data/basins.csv" --out "$figures/basins.svg" --size 120x85
