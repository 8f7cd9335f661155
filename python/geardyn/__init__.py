"""geardyn: nonlinear dynamics of gear transmissions, from Python.

The engine of the ``geardyn`` program (an automated mechanical transmission's two gear pairs
on two shafts, docs/model.md) as a package: the same numbers as the command line's files, as
NumPy arrays.

A scenario is given as the command line takes it: ``preset="paper-fig4"`` (see
:func:`presets`), or ``params=`` a TOML file's path or TOML text, then keys set by
``set={"speed": 0.7}`` or as keyword arguments (``speed=0.7``), the names of ``--set``
(see :func:`keys`). Values are in the keys' SI units (metres, N/m, ...).

Bad input raises :class:`InputError` (a ``ValueError``) with the command line's one-line
message, naming the key, the value and what it takes. A run that diverges is a result whose
``classification`` is ``"diverged"``.

Long calls release the GIL and stop on Ctrl-C (``KeyboardInterrupt``); ``progress=`` takes a
callable ``progress(stage, fraction)``, or ``True`` for a tqdm bar when tqdm is installed.
"""

from __future__ import annotations

import json
import math
from collections.abc import Callable, Iterator, Mapping
from typing import Any, Optional, Union

import numpy as np

from . import _geardyn
from ._geardyn import InputError, __version__

__all__ = [
    "InputError",
    "Run",
    "Table",
    "__version__",
    "info",
    "keys",
    "presets",
    "run",
]

#: A progress callback, ``progress(stage, fraction)``, or ``True`` for a tqdm bar.
Progress = Union[None, bool, Callable[[str, float], Any]]


class Table(Mapping[str, np.ndarray]):
    """One table of a result: column name → NumPy array, as the command line's CSV file of
    the same table holds it (the CSV writes these numbers to 11 significant digits).

    ``units`` maps each column to its unit (``b_c``, ``um``, ``N``, ``s``, ``Hz``, ``-``;
    ``""`` for a count or the dimensionless time τ); ``headers`` are the CSV's headers.
    """

    def __init__(self, headers: list[str], columns: list[np.ndarray]) -> None:
        self.headers: list[str] = list(headers)
        names, units = zip(*(_split_header(h) for h in self.headers)) if headers else ((), ())
        self._data: dict[str, np.ndarray] = dict(zip(names, columns))
        self.units: dict[str, str] = dict(zip(names, units))

    def __getitem__(self, name: str) -> np.ndarray:
        return self._data[name]

    def __iter__(self) -> Iterator[str]:
        return iter(self._data)

    def __len__(self) -> int:
        return len(self._data)

    @property
    def rows(self) -> int:
        """Number of rows."""
        return len(next(iter(self._data.values()))) if self._data else 0

    def to_pandas(self) -> Any:
        """The table as a ``pandas.DataFrame`` (columns named by their headers, units
        included). Needs pandas, which geardyn does not require."""
        try:
            import pandas
        except ImportError as e:
            raise ImportError("Table.to_pandas() needs pandas: pip install pandas") from e
        return pandas.DataFrame(dict(zip(self.headers, self._data.values())))

    def __repr__(self) -> str:
        return f"Table({self.rows} rows: {', '.join(self.headers)})"


def _split_header(header: str) -> tuple[str, str]:
    """``"y1g [b_c]"`` → ``("y1g", "b_c")``; ``"tau"`` → ``("tau", "")``."""
    if header.endswith("]") and " [" in header:
        name, unit = header[:-1].rsplit(" [", 1)
        return name, unit
    return header, ""


class Run:
    """What :func:`run` computed.

    ``history`` (τ or t and every observable at every recorded sample), ``poincare`` (every
    observable at each strobe) and ``spectrum`` (the analysed observable's amplitude
    spectrum) are :class:`Table` s; ``summary`` is the dict of ``summary.json``
    (``classification``, ``period``, ``lyapunov_per_period``, ``contact``, ``amplitude``, …);
    ``scenario`` the TOML text that makes the run again (``params=run.scenario``).
    """

    def __init__(self, raw: dict[str, Any]) -> None:
        self.history = Table(*raw["history"])
        self.poincare = Table(*raw["poincare"])
        self.spectrum = Table(*raw["spectrum"])
        self.summary: dict[str, Any] = json.loads(raw["summary"])
        self.scenario: str = raw["scenario"]
        #: Whether the run was stopped before its end.
        self.cancelled: bool = raw["cancelled"]

    @property
    def classification(self) -> str:
        """``periodic``, ``quasi-periodic``, ``chaotic``, ``aperiodic`` (λ not computed) or
        ``diverged``."""
        return str(self.summary["classification"])

    def __repr__(self) -> str:
        s = self.summary
        return (
            f"Run({s['model']}: {s['classification']}, period {s['period']}, "
            f"λ = {s['lyapunov_per_period']} per strobe period)"
        )


def presets() -> dict[str, str]:
    """The shipped presets: name → what it shows."""
    return dict(_geardyn.presets())


def keys() -> list[dict[str, Any]]:
    """Every scenario key, as ``geardyn info --keys`` lists them: a dict per key with
    ``name``, ``type`` (``real``, ``integer``, ``bool``, ``choice``, ``list``, ``text``,
    ``name``), ``choices``, ``range`` (``(min, max)`` or None), ``open`` (whether each bound
    is excluded), ``unit`` (SI), ``symbol``, ``meaning``, ``optional`` and ``expected``."""
    return list(_geardyn.keys())


def info(
    preset: Optional[str] = None,
    params: Optional[str] = None,
    set: Optional[Mapping[str, Any]] = None,
    **keys: Any,
) -> dict[str, Any]:
    """The derived quantities of a scenario: ``model``, ``coefficients`` (the dimensionless
    coefficients of ``geardyn info --json``), ``omega_n`` (rad/s), ``coordinates``,
    ``natural_frequencies`` (over ω_n, with b = 0 and ε = 0) and ``mode_shapes``."""
    raw = dict(_geardyn.info(preset, params, _assignments(set, keys)))
    raw["coefficients"] = json.loads(raw["coefficients"])
    return raw


def run(
    preset: Optional[str] = None,
    params: Optional[str] = None,
    set: Optional[Mapping[str, Any]] = None,
    *,
    progress: Progress = None,
    **keys: Any,
) -> Run:
    """Integrates one scenario as ``geardyn run`` does (transient, record, Lyapunov
    stretch; spectrum and classification) and returns its :class:`Run`: the numbers of
    ``history.csv``, ``poincare.csv``, ``spectrum.csv`` and ``summary.json``."""
    with _progress(progress) as callback:
        raw = _geardyn.run(preset, params, _assignments(set, keys), callback)
    return Run(raw)


def _assignments(set: Optional[Mapping[str, Any]], keys: Mapping[str, Any]) -> list[str]:
    """``KEY=VALUE`` texts, as ``--set`` takes them, of ``set`` then the keyword arguments."""
    merged = dict(set or {})
    merged.update(keys)
    return [f"{key}={_value_text(key, value)}" for key, value in merged.items()]


def _value_text(key: str, value: Any) -> str:
    """A Python value as ``--set`` writes it (numbers exactly: the shortest text that reads
    back to the same float)."""
    if value is None:
        return "unset"
    if isinstance(value, (bool, np.bool_)):
        return "true" if value else "false"
    if isinstance(value, (int, np.integer)):
        return str(int(value))
    if isinstance(value, (float, np.floating)):
        return _number(float(value))
    if isinstance(value, str):
        return value
    if isinstance(value, (list, tuple, np.ndarray)):
        try:
            return "[" + ", ".join(_number(float(v)) for v in value) + "]"
        except (TypeError, ValueError):
            pass
    raise InputError(f"{key} = {value!r}: not a value a scenario key takes (a number, a word, "
                     "true or false, a list of numbers, or None to unset)")


def _number(x: float) -> str:
    if math.isnan(x):
        return "nan"
    if math.isinf(x):
        return "inf" if x > 0 else "-inf"
    return repr(x)


class _progress:
    """The callback of ``progress=``: the caller's, a tqdm bar (``True``), or none."""

    def __init__(self, progress: Progress) -> None:
        self._given = progress
        self._bar: Any = None

    def __enter__(self) -> Optional[Callable[[str, float], Any]]:
        if self._given is None or self._given is False:
            return None
        if self._given is True:
            try:
                from tqdm.auto import tqdm
            except ImportError:
                return None
            self._bar = tqdm(total=1000, unit="‰", leave=False)
            return self._show
        if not callable(self._given):
            raise InputError("progress: expected a callable progress(stage, fraction), True or None")
        return self._given

    def _show(self, stage: str, fraction: float) -> None:
        self._bar.set_description(stage, refresh=False)
        self._bar.update(round(fraction * 1000) - self._bar.n)

    def __exit__(self, *exc: Any) -> None:
        if self._bar is not None:
            self._bar.close()
