"""The jump phenomenon and a regime map, from Python: the figure of the README's "Python"
section.

Left: the frequency response of the `jump-phenomenon` preset (one backlash gear pair near its
primary resonance): the periodic orbits continued over the speed, stable solid and unstable
dashed, their folds and period doublings marked, and the sweeps up and down on top: the up
sweep jumps at the fold, the down sweep stays on the upper branch. Right: the `regime-map`
preset's regimes over speed and input torque.

    pip install ./python matplotlib
    python examples/python/frequency_response.py --out frequency-response.png
"""

from __future__ import annotations

import argparse

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402
from matplotlib.patches import Patch  # noqa: E402

import geardyn  # noqa: E402


def frequency_response(ax: plt.Axes) -> None:
    """Branches, special points and both sweeps of the jump-phenomenon preset."""
    orbits = geardyn.continue_orbits(preset="jump-phenomenon", max_points=300)
    for number in np.unique(orbits.points["branch"]):
        branch = orbits.branch(number)
        speed, rms, stable = branch["speed"], branch["dte_rms"], branch["stable"]
        period = int(branch["period"][0])
        # Stable runs solid, unstable ones dashed: masked so each run is drawn alone.
        ax.plot(speed, np.where(stable, rms, np.nan), "-", color="0.2", lw=1.6,
                label="stable orbits" if number == 0 else None)
        ax.plot(speed, np.where(~stable, rms, np.nan), "--", color="0.2", lw=1.0,
                label="unstable orbits" if number == 0 else None)
        if period > 1:
            ax.annotate(f"period {period}", (speed[-1], rms[-1]), fontsize=8)
    marks = {"fold": ("o", "tab:red"), "period-doubling": ("s", "tab:green"),
             "grazing": ("^", "tab:purple"), "neimark-sacker": ("D", "tab:brown")}
    for kind, (marker, colour) in marks.items():
        points = [p for p in orbits.special_points if p["kind"] == kind]
        if points:
            speed = [p["value"] for p in points]
            rms = [orbits.branch(p["branch"])["dte_rms"][
                np.argmin(abs(orbits.branch(p["branch"])["speed"] - p["value"]))] for p in points]
            ax.plot(speed, rms, marker, color=colour, ms=7, ls="none", label=kind)
    sweep = geardyn.sweep(preset="jump-phenomenon", steps=120, direction="both")
    first = sweep["point"] == 0
    for direction, colour, marker, size in (("up", "tab:blue", "o", 6), ("down", "tab:orange", ".", 4)):
        keep = first & (sweep["direction"] == direction)
        ax.plot(sweep["speed"][keep], sweep["dte_rms"][keep], marker, color=colour, ms=size,
                mfc="none" if marker == "o" else colour, ls="none", label=f"sweep {direction}")
    unit = sweep.table.units["dte_rms"]
    ax.set_xlabel("mesh frequency Ω / ω_n")
    ax.set_ylabel(f"RMS dynamic transmission error [{unit}]")
    ax.set_title("Frequency response: jump at the fold")
    ax.legend(fontsize=8, loc="upper left")


#: The colours of the regimes; periods above 4 share one (their number is in the map's data).
REGIMES = {
    "period-1": "#4c72b0", "period-2": "#dd8452", "period-3": "#55a868", "period-4": "#c44e52",
    "period 5 to 32": "#8172b3", "quasi-periodic": "#937860", "chaotic": "#da8bc3",
    "aperiodic": "#8c8c8c", "diverged": "#000000",
}


def regime(label: str) -> str:
    """The legend's regime of a cell's label."""
    if label.startswith("period-") and int(label[7:]) > 4:
        return "period 5 to 32"
    return label


def regime_map(ax: plt.Axes, nx: int, ny: int) -> None:
    """The regimes of the regime-map preset over speed and input torque."""
    picture = geardyn.map(preset="regime-map", x_steps=nx, y_steps=ny, lyapunov=200)
    regimes = np.vectorize(regime)(picture.labels)
    kinds = [k for k in REGIMES if np.any(regimes == k)]
    colours = np.array([matplotlib.colors.to_rgb(REGIMES[k]) for k in kinds])
    index = np.vectorize(kinds.index)(regimes)
    ax.imshow(colours[index], origin="lower", aspect="auto", interpolation="nearest",
              extent=(picture.x[0], picture.x[-1], picture.y[0], picture.y[-1]))
    ax.set_xlabel(f"{picture.x_name} (Ω / ω_n)")
    ax.set_ylabel(f"{picture.y_name} [N m]")
    ax.set_title(f"Regimes over {nx} × {ny} cells (λ over 200 mesh periods)")
    shares = {k: np.mean(regimes == k) for k in kinds}
    ax.legend(handles=[Patch(color=REGIMES[k], label=f"{k} ({100 * shares[k]:.1f} %)")
                       for k in kinds], fontsize=8, loc="upper left", bbox_to_anchor=(1.01, 1))


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--out", default="frequency-response.png", help="PNG file to write")
    parser.add_argument("--cells", type=int, nargs=2, default=(80, 60), metavar=("NX", "NY"),
                        help="cells of the regime map")
    args = parser.parse_args()
    figure, (left, right) = plt.subplots(1, 2, figsize=(14, 5), constrained_layout=True)
    frequency_response(left)
    regime_map(right, *args.cells)
    figure.savefig(args.out, dpi=110)
    print(f"written to {args.out}")


if __name__ == "__main__":
    main()
