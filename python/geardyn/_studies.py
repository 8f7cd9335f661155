"""The studies: a sweep, a continuation of periodic orbits, curves of special points, a regime
map and a basin picture, each with the command line's options as keyword arguments and the
numbers of its files as NumPy arrays. Every one goes through the engine's one study function,
its request's fields given by name."""

from __future__ import annotations

import json
from collections.abc import Mapping
from typing import Any, Optional

import numpy as np

from . import _geardyn
from ._args import Progress, assignments, fields, progress_of, typed
from ._table import Table


class Sweep:
    """What :func:`sweep` computed: ``table``, a row per Poincaré point (one, with NaN, for a
    value that has none): the key's value, ``direction`` (``up`` / ``down``), ``point`` (its
    number at that value), the observable there, ``dte_rms``, ``dte_peak_to_peak`` and
    ``diverged``, the columns of ``geardyn sweep``'s CSV; ``scenario`` (TOML)."""

    def __init__(self, raw: Mapping[str, Any]) -> None:
        self.table = Table(*raw["table"])
        self.scenario: str = raw["scenario"]

    def __getitem__(self, name: str) -> np.ndarray:
        return self.table[name]

    def __repr__(self) -> str:
        return f"Sweep({self.table!r})"


class Continuation:
    """What :func:`continue_orbits` computed: ``points``, a row per branch point (the key's
    value, ``branch``, ``period``, ``stable``, ``max_multiplier``, every multiplier
    ``mu1_re``, ``mu1_im``, …, the Poincaré state, the DTE, the contact regimes and
    ``bifurcation``: the columns of ``geardyn continue``'s CSV); ``branches``, a dict per
    branch (``period``, ``points``, ``end``, ``special_points``: each with ``kind`` — fold,
    period-doubling, neimark-sacker, grazing — ``value``, ``stable``, ``multipliers`` as
    ``[re, im]`` and ``state``), the JSON file's; ``scenario`` (TOML)."""

    def __init__(self, raw: Mapping[str, Any]) -> None:
        self.points = Table(*raw["table"])
        summary = json.loads(raw["summary"])
        self.key: str = summary["key"]
        self.branches: list[dict[str, Any]] = summary["branches"]
        self.scenario: str = raw["scenario"]

    @property
    def special_points(self) -> list[dict[str, Any]]:
        """Every branch's special points, each with its ``branch`` number."""
        return [{"branch": b, **p} for b, branch in enumerate(self.branches)
                for p in branch["special_points"]]

    def branch(self, number: int) -> Table:
        """The points of branch ``number`` alone."""
        return self.points.rows_where(self.points["branch"] == number)

    def __repr__(self) -> str:
        kinds = ", ".join(f"{p['kind']} at {p['value']:.4g}" for p in self.special_points)
        return (f"Continuation({len(self.branches)} branches of {self.key}, "
                f"{self.points.rows} points; {kinds or 'no special points'})")


class Curves:
    """What :func:`curves` computed: ``points``, a row per curve point (the x key's value, the
    y key's, ``curve``, ``period``, ``stable``, the multipliers, the Poincaré state, the DTE,
    the contact regimes and ``kind``: the columns of ``geardyn curves``' CSV); ``curves``, a
    dict per curve (``kind`` — fold, period-doubling, neimark-sacker, grazing — ``period``,
    ``points``, ``ends``: where each end is and why it ended there, ``codim2``: its
    codimension-two points, each with ``kind``, ``at`` and ``point``), the JSON file's;
    ``x`` and ``y``, the keys; ``scenario`` (TOML)."""

    def __init__(self, raw: Mapping[str, Any]) -> None:
        self.points = Table(*raw["table"])
        summary = json.loads(raw["summary"])
        self.x: str = summary["x"]
        self.y: str = summary["y"]
        self.curves: list[dict[str, Any]] = summary["curves"]
        self.scenario: str = raw["scenario"]

    @property
    def codim2(self) -> list[dict[str, Any]]:
        """Every curve's codimension-two points (cusps, fold-flips, …), each with its
        ``curve`` number."""
        return [{"curve": c, **p} for c, curve in enumerate(self.curves) for p in curve["codim2"]]

    def curve(self, number: int) -> Table:
        """The points of curve ``number`` alone."""
        return self.points.rows_where(self.points["curve"] == number)

    def __repr__(self) -> str:
        kinds = ", ".join(sorted({c["kind"] for c in self.curves}))
        return (f"Curves({len(self.curves)} curves of {self.x} × {self.y}, "
                f"{self.points.rows} points; {kinds or 'none'})")


class Plane:
    """A study over a plane of cells (:func:`map`, :func:`basins`): ``table``, a row per cell
    row by row (x fastest), the columns of the CSV; ``picture[name]`` or ``result[name]``,
    the column as a 2-D array of shape ``(ny, nx)`` (``[j, i]`` is the cell at the j-th y and
    the i-th x value); ``x`` and ``y``, the axes' values; ``summary``, the JSON file's dict;
    ``scenario`` (TOML)."""

    def __init__(self, raw: Mapping[str, Any]) -> None:
        self.table = Table(*raw["table"])
        self.shape: tuple[int, int] = tuple(raw["shape"])
        self.summary: dict[str, Any] = json.loads(raw["summary"])
        self.scenario: str = raw["scenario"]
        names = list(self.table)
        self.x_name, self.y_name = names[0], names[1]
        self.x: np.ndarray = self[self.x_name][0, :]
        self.y: np.ndarray = self[self.y_name][:, 0]

    def __getitem__(self, name: str) -> np.ndarray:
        return self.table[name].reshape(self.shape)

    def __repr__(self) -> str:
        ny, nx = self.shape
        return f"{type(self).__name__}({nx} × {ny} cells of {self.x_name} × {self.y_name})"


class Map(Plane):
    """What :func:`map` computed (a :class:`Plane`): per cell ``classification`` (periodic,
    quasi-periodic, chaotic, aperiodic, diverged), ``period`` (NaN where not periodic),
    ``lyapunov_per_period``, ``lyapunov_error``, ``contact1`` (and ``contact2``),
    ``dte_rms``, ``dte_peak_to_peak``, ``diverged``; ``summary["classifications"]``, the
    cells per label, largest first."""

    @property
    def labels(self) -> np.ndarray:
        """Each cell's label, ``period-2``, ``chaotic``, …, as a 2-D array."""
        period = self["period"]
        kind = self["classification"]
        with np.errstate(invalid="ignore"):
            periodic = np.char.add("period-", np.nan_to_num(period).astype(int).astype(str))
        return np.where(kind == "periodic", periodic, kind)


class Basins(Plane):
    """What :func:`basins` computed (a :class:`Plane`): per cell ``attractor`` (its number as
    text, ``diverged`` or ``unsettled``), ``classification`` and ``period`` of that
    attractor; ``attractors``, a dict each (``id``, ``classification``, ``period``,
    ``point``, ``points``, ``basin_fraction``)."""

    @property
    def attractors(self) -> list[dict[str, Any]]:
        """The attractors found, numbered from 1."""
        return list(self.summary["attractors"])

    @property
    def entropy(self) -> Optional[dict[str, Any]]:
        """Its basin entropy (docs/model.md (B1)): ``basin_entropy`` S_b and
        ``boundary_basin_entropy`` S_bb in nats, ``box_cells`` ε, ``boxes`` N,
        ``boundary_boxes`` N_b, ``fractal_boundary`` (S_bb > ln 2); None when no whole box
        fits."""
        return self.summary.get("entropy")

    @property
    def ids(self) -> np.ndarray:
        """Each cell's attractor number as a 2-D integer array: 0 unsettled, -1 diverged."""
        words = self["attractor"]
        ids = np.zeros(words.shape, dtype=np.int64)
        numbered = np.char.isdigit(words)
        ids[numbered] = words[numbered].astype(np.int64)
        ids[words == "diverged"] = -1
        return ids


def _study(kind: str, arguments: Mapping[str, Any]) -> Mapping[str, Any]:
    """Runs the engine's study ``kind`` with a study function's ``arguments`` (its
    ``locals()``): the scenario's (``preset``, ``params``, ``set`` and the other keyword
    arguments, keys), ``progress``, and the request's fields (the keyword-only ones; those
    left at None keep the engine's defaults)."""
    arguments = dict(arguments)
    scenario = {name: arguments.pop(name) for name in ("preset", "params", "set", "keys")}
    progress = arguments.pop("progress")
    with progress_of(progress) as callback:
        return _geardyn.study(kind, scenario["preset"], scenario["params"],
                              assignments(scenario["set"], scenario["keys"]), fields(**arguments),
                              callback)


@typed
def sweep(
    preset: Optional[str] = None,
    params: Optional[str] = None,
    set: Optional[Mapping[str, Any]] = None,
    *,
    param: Optional[str] = None,
    from_: Optional[float] = None,
    to: Optional[float] = None,
    steps: Optional[int] = None,
    transient: Optional[int] = None,
    record: Optional[int] = None,
    direction: Optional[str] = None,
    start: Optional[str] = None,
    progress: Progress = None,
    **keys: Any,
) -> Sweep:
    """Sweeps one real key as ``geardyn sweep`` does and returns its :class:`Sweep`.

    ``param`` is the key (default: the scenario's ``study_key``), ``from_`` and ``to`` the
    range in its SI unit (default: ``study_from``, ``study_to``); ``steps`` values (200);
    ``transient`` and ``record`` mesh periods per value (the scenario's);
    ``direction`` ``up`` (default), ``down`` or ``both`` (the two passes in parallel, each
    from the equilibrium at its first value); ``start`` ``continuation`` (default: each
    value from the previous one's end state) or ``equilibrium`` (each from the static
    equilibrium, in parallel)."""
    return Sweep(_study("sweep", locals()))


@typed
def continue_orbits(
    preset: Optional[str] = None,
    params: Optional[str] = None,
    set: Optional[Mapping[str, Any]] = None,
    *,
    param: Optional[str] = None,
    from_: Optional[float] = None,
    to: Optional[float] = None,
    period: Optional[int] = None,
    max_points: Optional[int] = None,
    step: Optional[float] = None,
    progress: Progress = None,
    **keys: Any,
) -> Continuation:
    """Follows periodic orbits in one real key as ``geardyn continue`` does (pseudo-arclength
    continuation of the orbits a run settles on at either end, through folds, with their
    Floquet multipliers; the period-2n branch of each period doubling) and returns its
    :class:`Continuation`.

    ``param``, ``from_``, ``to`` as for :func:`sweep`; ``period`` of the start orbit in
    excitation periods (1); ``max_points`` per branch (300); ``step``, the first step in the
    key's unit (1/100 of the range)."""
    return Continuation(_study("continue", locals()))


@typed
def curves(
    preset: Optional[str] = None,
    params: Optional[str] = None,
    set: Optional[Mapping[str, Any]] = None,
    *,
    x: Optional[str] = None,
    x_from: Optional[float] = None,
    x_to: Optional[float] = None,
    y: Optional[str] = None,
    y_from: Optional[float] = None,
    y_to: Optional[float] = None,
    kind: Optional[str] = None,
    seeds: Optional[int] = None,
    period: Optional[int] = None,
    max_points: Optional[int] = None,
    step: Optional[float] = None,
    progress: Progress = None,
    **keys: Any,
) -> Curves:
    """Curves of special points in a plane of two real keys as ``geardyn curves`` follows
    them, and returns its :class:`Curves`: the special points that continuations in ``x``
    find at ``seeds`` values of ``y`` (5), each followed through the plane by an extended
    shooting system, with the codimension-two points where curves meet (cusps, fold-flips).

    ``x`` and ``y`` are the keys (default: the scenario's ``plane_x``, ``plane_y``) with their
    ranges in SI units (``plane_x_from``, …); ``kind`` ``fold`` (default),
    ``period-doubling``, ``neimark-sacker``, ``grazing`` or ``all``; ``period`` of the seeds'
    start orbits (1); ``max_points`` per curve (400); ``step``, the largest step along a curve
    as a fraction of each key's range (0.025)."""
    return Curves(_study("curves", locals()))


@typed
def map(
    preset: Optional[str] = None,
    params: Optional[str] = None,
    set: Optional[Mapping[str, Any]] = None,
    *,
    x: Optional[str] = None,
    x_from: Optional[float] = None,
    x_to: Optional[float] = None,
    x_steps: Optional[int] = None,
    y: Optional[str] = None,
    y_from: Optional[float] = None,
    y_to: Optional[float] = None,
    y_steps: Optional[int] = None,
    transient: Optional[int] = None,
    record: Optional[int] = None,
    lyapunov: Optional[int] = None,
    start: Optional[str] = None,
    progress: Progress = None,
    **keys: Any,
) -> Map:
    """A regime map over two real keys as ``geardyn map`` makes it; returns its :class:`Map`.

    ``x`` and ``y`` are the keys (default: the scenario's ``plane_x``, ``plane_y``), with
    their ranges in SI units (``plane_x_from``, …) and ``x_steps``, ``y_steps`` values (100
    each); ``transient``, ``record`` mesh periods per cell (the scenario's), ``lyapunov``
    mesh periods of the Lyapunov stretch (0: not computed; a cell that is not periodic is then
    ``aperiodic``); ``start`` ``equilibrium`` (default, cells in parallel) or
    ``continuation`` (each row from left to right, so hysteresis shows)."""
    return Map(_study("map", locals()))


@typed
def basins(
    preset: Optional[str] = None,
    params: Optional[str] = None,
    set: Optional[Mapping[str, Any]] = None,
    *,
    x: Optional[str] = None,
    x_from: Optional[float] = None,
    x_to: Optional[float] = None,
    x_steps: Optional[int] = None,
    y: Optional[str] = None,
    y_from: Optional[float] = None,
    y_to: Optional[float] = None,
    y_steps: Optional[int] = None,
    transient: Optional[int] = None,
    record: Optional[int] = None,
    lyapunov: Optional[int] = None,
    entropy_box: Optional[int] = None,
    progress: Progress = None,
    **keys: Any,
) -> Basins:
    """Basins of attraction as ``geardyn basins`` makes them: a grid of initial conditions on
    the Poincaré section over two state coordinates (``x``, ``y``: e.g. ``z1`` and
    ``z1_dot``, dimensionless, b_c and b_c per unit τ; the others at the static
    equilibrium), the attractor each settles on; returns its :class:`Basins`. The stage
    lengths as for :func:`map`; ``entropy_box``, the side in cells of the boxes of its basin
    entropy (default 5, docs/model.md (B1))."""
    return Basins(_study("basins", locals()))
