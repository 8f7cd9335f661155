"""Type stubs of the compiled engine module (``geardyn._geardyn``); the package's API is
``geardyn`` (``__init__.py``), which wraps these."""

from typing import Any, Callable, Optional, Union

import numpy as np

__version__: str

class InputError(ValueError):
    """Bad input: a key, a value, a file (the command line's one-line message)."""

def presets() -> list[tuple[str, str]]: ...
def keys() -> list[dict[str, Any]]: ...
def info(
    preset: Optional[str] = None,
    params: Optional[str] = None,
    assignments: list[str] = ...,
) -> dict[str, Any]: ...
def run(
    preset: Optional[str] = None,
    params: Optional[str] = None,
    assignments: list[str] = ...,
    progress: Optional[Callable[[str, float], Any]] = None,
) -> dict[str, Any]: ...

#: A table as the engine hands it: headers, and a column each (an array, or a list of str).
RawTable = tuple[list[str], list[Union[np.ndarray, list[str]]]]

def sweep(
    preset: Optional[str] = None,
    params: Optional[str] = None,
    assignments: list[str] = ...,
    request_json: str = "{}",
    progress: Optional[Callable[[str, float], Any]] = None,
) -> dict[str, Any]: ...
def continue_orbits(
    preset: Optional[str] = None,
    params: Optional[str] = None,
    assignments: list[str] = ...,
    request_json: str = "{}",
    progress: Optional[Callable[[str, float], Any]] = None,
) -> dict[str, Any]: ...
def map(
    preset: Optional[str] = None,
    params: Optional[str] = None,
    assignments: list[str] = ...,
    request_json: str = "{}",
    progress: Optional[Callable[[str, float], Any]] = None,
) -> dict[str, Any]: ...
def basins(
    preset: Optional[str] = None,
    params: Optional[str] = None,
    assignments: list[str] = ...,
    request_json: str = "{}",
    progress: Optional[Callable[[str, float], Any]] = None,
) -> dict[str, Any]: ...
