#!/usr/bin/env bash
# The Python package against the command line for the same work, in turn (issue 19): a
# 100 × 100 regime map of the paper's Fig. 4 case (the README's map), N pairs, each pair's
# ratio Python / CLI; and the call overhead of `geardyn.run` on a 1-period scenario.
#
#   bash benches/python.sh [PAIRS] [PYTHON]
#
# PYTHON is an interpreter with the package installed (default: the test venv that
# scripts/test-python.sh makes); the CLI is target/release/geardyn.
set -euo pipefail
cd "$(dirname "$0")/.."
pairs=${1:-5}
python=${2:-target/python-test-venv/bin/python}
cli=target/release/geardyn
out=$(mktemp -d)
trap 'rm -rf "$out"' EXIT
plane=(--x paper_speed --x-from 2 --x-to 8 --y backlash --y-from 20e-6 --y-to 100e-6)
py_map="import geardyn; geardyn.map(preset='paper-fig4', x='paper_speed', x_from=2, x_to=8,
y='backlash', y_from=20e-6, y_to=100e-6)"
seconds() { local t0 t1; t0=$(date +%s.%N); "$@" >/dev/null; t1=$(date +%s.%N); echo "$t1 - $t0" | bc -l; }
printf '%-5s %10s %10s %8s\n' pair 'CLI [s]' 'Python [s]' ratio
for k in $(seq 1 "$pairs"); do
  c=$(seconds "$cli" map --preset paper-fig4 "${plane[@]}" --out "$out/map.csv")
  p=$(seconds "$python" -c "$py_map")
  printf '%-5s %10.3f %10.3f %8.3f\n' "$k" "$c" "$p" "$(echo "$p / $c" | bc -l)"
done
"$python" - <<'PY'
import statistics, time
import geardyn
one = dict(preset="paper-fig3", transient_periods=0, record_periods=1, lyapunov_periods=0)
geardyn.run(**one)
calls, engine = [], []
for _ in range(200):
    t0 = time.perf_counter()
    run = geardyn.run(**one)
    calls.append(time.perf_counter() - t0)
    engine.append(run.summary["elapsed_s"])
call, inside = 1e3 * statistics.median(calls), 1e3 * statistics.median(engine)
print(f"geardyn.run of 1 mesh period: median {call:.3f} ms a call, of which the engine's run "
      f"{inside:.3f} ms: {call - inside:.3f} ms of call overhead (200 calls)")
PY
