"""The arguments every call shares: the scenario's assignments (``--set``'s text), the
progress callback, and the command line's flag names in messages worded as keywords."""

from __future__ import annotations

import math
import re
from collections.abc import Callable, Mapping
from typing import Any, Optional, TypeVar, Union

import numpy as np

from ._geardyn import InputError

#: A progress callback, ``progress(stage, fraction)``, or ``True`` for a tqdm bar.
Progress = Union[None, bool, Callable[[str, float], Any]]

T = TypeVar("T")


def assignments(set: Optional[Mapping[str, Any]], keys: Mapping[str, Any]) -> list[str]:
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


def request(**fields: Any) -> dict[str, Any]:
    """The fields of an engine request that the caller gave (None: the request's default)."""
    return {name: value for name, value in fields.items() if value is not None}


def worded_as_keywords(call: Callable[[], T]) -> T:
    """``call()``, its ``InputError`` worded with the keywords' names instead of the command
    line's flags (``--x-from`` → ``x_from``, ``--from`` → ``from_``)."""
    try:
        return call()
    except InputError as e:
        raise InputError(_FLAG.sub(_keyword, str(e))) from None


_FLAG = re.compile(r"--([a-z][a-z-]*)")


def _keyword(flag: re.Match[str]) -> str:
    name = flag.group(1).replace("-", "_")
    return name + "_" if name in ("from",) else name


class progress_of:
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
