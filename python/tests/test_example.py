"""The example of the README's "Python" section runs and writes its figure (when matplotlib,
which geardyn does not need, is installed)."""

import pathlib
import subprocess
import sys

import pytest

EXAMPLE = pathlib.Path(__file__).resolve().parents[2] / "examples" / "python" / "frequency_response.py"


def test_the_frequency_response_example_writes_its_png(tmp_path):
    pytest.importorskip("matplotlib")
    out = tmp_path / "figure.png"
    done = subprocess.run([sys.executable, str(EXAMPLE), "--out", str(out), "--cells", "12", "8"],
                          capture_output=True, text=True, timeout=300)
    assert done.returncode == 0, done.stderr
    assert out.read_bytes()[:8] == b"\x89PNG\r\n\x1a\n"
    assert "written to" in done.stdout
