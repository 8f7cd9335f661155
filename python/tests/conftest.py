"""What the tests share: the `geardyn` command line they compare the package with (the
binary the Rust build made; `GEARDYN_CLI` names another), and a runner for it."""

import os
import pathlib
import subprocess

import pytest

ROOT = pathlib.Path(__file__).resolve().parents[2]


@pytest.fixture(scope="session")
def cli() -> pathlib.Path:
    path = pathlib.Path(os.environ.get("GEARDYN_CLI", ROOT / "target" / "release" / "geardyn"))
    if not path.is_file():
        pytest.fail(f"no geardyn binary at {path}: build it (cargo build --release) or set GEARDYN_CLI")
    return path


@pytest.fixture(scope="session")
def geardyn_cli(cli):
    """Runs the command line with `args`; returns the completed process."""

    def run(*args: str, check: bool = True) -> subprocess.CompletedProcess:
        done = subprocess.run([str(cli), *args], capture_output=True, text=True,
                              env={**os.environ, "DISPLAY": "", "WAYLAND_DISPLAY": ""})
        if check and done.returncode != 0:
            raise AssertionError(f"geardyn {' '.join(args)}: exit {done.returncode}: {done.stderr}")
        return done

    return run
