"""The package's functions against the command line's: the same presets, keys, coefficients
and, for a run, the same numbers as its files (bit for bit for what the CSV holds)."""

import csv
import json
import pathlib

import numpy as np
import pytest

import geardyn

SHORT = {"transient_periods": 40, "record_periods": 24, "lyapunov_periods": 40}


def test_presets_are_the_command_lines(geardyn_cli):
    listed = [line.split()[0] for line in geardyn_cli("presets").stdout.splitlines()]
    presets = geardyn.presets()
    assert list(presets) == listed
    assert all(presets.values()), "every preset says what it shows"


def test_keys_are_the_command_lines_with_their_schema(geardyn_cli):
    lines = geardyn_cli("info", "--keys").stdout.splitlines()
    listed = [line.split()[0] for line in lines if line and not line.startswith(" ")]
    keys = geardyn.keys()
    assert [k["name"] for k in keys] == listed
    backlash = next(k for k in keys if k["name"] == "backlash")
    assert backlash["type"] == "real" and backlash["unit"] == "m"
    assert backlash["range"][0] == 0.0 and backlash["meaning"]
    supports = next(k for k in keys if k["name"] == "supports")
    assert supports["choices"] == ["elastic", "rigid"]


def test_info_gives_the_coefficients_of_info_json(geardyn_cli):
    info = geardyn.info(preset="paper-fig4", backlash=4e-5)
    cli = json.loads(geardyn_cli("info", "--preset", "paper-fig4", "--set", "backlash=4e-5",
                                 "--json").stdout)
    assert info["coefficients"] == cli
    assert info["model"] == "coupled (Lagrange), elastic supports"
    assert len(info["natural_frequencies"]) == len(info["coordinates"]) == 4
    assert all(f > 0 for f in info["natural_frequencies"])


def read_csv(path: pathlib.Path) -> tuple[list[str], list[list[str]]]:
    with open(path, newline="") as f:
        rows = list(csv.reader(f))
    return rows[0], rows[1:]


def assert_table_is_the_files(table: geardyn.Table, path: pathlib.Path) -> None:
    headers, rows = read_csv(path)
    assert table.headers == headers
    assert table.rows == len(rows)
    for j, name in enumerate(table):
        written = np.array([float(r[j]) for r in rows])
        # The file writes each number with 11 significant digits: the array holds the very
        # numbers it wrote.
        mine = np.array([float(f"{x:.10e}") for x in table[name]])
        assert np.array_equal(mine, written, equal_nan=True), f"{path.name}: {name}"


def cli_value(value) -> str:
    """A keyword's value as the command line spells it (true, not True)."""
    return str(value).lower() if isinstance(value, bool) else str(value)


@pytest.mark.parametrize(
    "preset, extra",
    [
        ("paper-fig4", {}),
        ("jump-phenomenon", {"units": "physical", "observable": "delta1"}),
        ("idle-rattle", {"strobe": "mesh"}),
        ("paper-fig4", {"lyapunov_spectrum": True}),
    ],
)
def test_a_run_is_the_command_lines_run_number_for_number(tmp_path, geardyn_cli, preset, extra):
    keys = {**SHORT, **extra}
    mine = geardyn.run(preset=preset, **keys)
    out = tmp_path / "run"
    printed = geardyn_cli("run", "--preset", preset,
                          *sum((["--set", f"{k}={cli_value(v)}"] for k, v in keys.items()), []),
                          "--out", str(out)).stdout
    # The same line as the command line's, λ in the same words.
    assert printed.startswith(mine.headline + "; files in "), (printed, mine.headline)
    assert repr(mine) == f"Run({mine.headline})"
    assert_table_is_the_files(mine.history, out / "history.csv")
    assert_table_is_the_files(mine.poincare, out / "poincare.csv")
    assert_table_is_the_files(mine.spectrum, out / "spectrum.csv")
    summary = json.loads((out / "summary.json").read_text())
    for s in (summary, mine.summary):
        s.pop("elapsed_s")
    assert mine.summary == summary
    assert mine.scenario == (out / "scenario.toml").read_text()
    assert mine.classification == summary["classification"]


def test_the_lyapunov_spectrum_sums_to_the_trace_and_gives_its_dimension():
    run = geardyn.run(preset="paper-fig4", lyapunov_spectrum=True, **SHORT)
    spectrum = run.summary["lyapunov_spectrum"]
    lam = np.array(spectrum["per_period"])
    assert len(lam) == len(spectrum["errors"]) == 8 and np.all(np.diff(lam) <= 0)
    # Liouville: the exponents sum to the Jacobian's trace (per strobe period).
    assert abs(lam.sum() / spectrum["trace_per_period"] - 1) < 1e-4
    assert abs(lam.sum() - spectrum["sum_per_period"]) < 1e-12
    # The largest is λ within their errors.
    assert abs(lam[0] - run.summary["lyapunov_per_period"]) < 3 * (
        spectrum["errors"][0] + run.summary["lyapunov_error"])
    # Kaplan–Yorke by hand: j the exponents whose partial sums stay >= 0.
    partial = np.cumsum(lam)
    j = int(np.sum(partial >= 0))
    by_hand = float(j) if j == len(lam) else j + (partial[j - 1] if j else 0.0) / abs(lam[j])
    assert abs(spectrum["kaplan_yorke_dimension"] - by_hand) < 1e-12
    assert "lyapunov_spectrum" in run.summary and geardyn.run(
        preset="paper-fig4", **SHORT).summary["lyapunov_spectrum"] is None


def test_the_zero_one_test_reads_chaos_one_and_a_periodic_orbit_zero():
    chaotic = geardyn.run(preset="paper-fig4").summary["zero_one"]
    periodic = geardyn.run(preset="period-doubling").summary["zero_one"]
    assert chaotic["k"] > 0.9 and chaotic["verdict"] == "chaotic" and chaotic["samples"] == 1200
    assert periodic["k"] < 0.1 and periodic["verdict"] == "regular"
    assert chaotic["agrees_with_lambda"] and periodic["agrees_with_lambda"]
    assert geardyn.run(preset="paper-fig4", **SHORT).summary["zero_one"] is None


def test_keys_by_dict_or_keyword_and_params_by_text_or_path_are_the_same_run(tmp_path):
    by_keyword = geardyn.run(preset="jump-phenomenon", speed=0.8, **SHORT)
    by_dict = geardyn.run(preset="jump-phenomenon", set={"speed": 0.8, **SHORT})
    file = tmp_path / "scenario.toml"
    file.write_text(by_keyword.scenario)
    by_text = geardyn.run(params=by_keyword.scenario)
    by_path = geardyn.run(params=str(file))
    for other in (by_dict, by_text, by_path):
        for name in by_keyword.poincare:
            assert np.array_equal(other.poincare[name], by_keyword.poincare[name])
        assert other.summary["classification"] == by_keyword.summary["classification"]
    assert by_keyword.history.units["delta1"] == "b_c"


def test_every_value_type_a_key_takes_reads_as_on_the_command_line():
    run = geardyn.run(preset="paper-fig4", coupled=False, supports="rigid",
                      stiffness_harmonics=[1e6, 2e6], alpha=None, teeth_1p=np.int64(17),
                      backlash=np.float64(5e-5), observable="delta1", **SHORT)
    assert run.summary["model"] == "uncoupled (eq. 2), rigid supports"


@pytest.mark.parametrize(
    "kwargs, words",
    [
        ({"preset": "paper-fig5"}, ["unknown preset", "paper-fig5", "paper-fig4"]),
        ({"backlsh": 1e-5}, ["unknown key", "backlsh", "backlash"]),
        ({"backlash": -1.0}, ["backlash", "-1", "outside the allowed range"]),
        ({"supports": "wobbly"}, ["supports", "wobbly", "elastic, rigid"]),
        ({"observable": "dleta1"}, ["observable", "dleta1", "delta1"]),
        ({"coupled": False, "observable": "delta2"}, ["observable = delta2", "it has"]),
        ({"preset": "paper-fig4", "params": "speed = 1"}, ["either preset or params"]),
        ({"params": "/no/such/file.toml"}, ["/no/such/file.toml"]),
        ({"speed": object()}, ["speed", "not a value"]),
        ({"backlash": float("nan")}, ["backlash", "NaN", "outside the allowed range"]),
    ],
)
def test_bad_input_is_an_input_error_with_the_command_lines_line(kwargs, words):
    with pytest.raises(geardyn.InputError) as raised:
        geardyn.run(**kwargs)
    message = str(raised.value)
    assert isinstance(raised.value, ValueError)
    assert "\n" not in message
    for word in words:
        assert word in message, f"{word!r} not in {message!r}"


def test_a_diverging_run_is_a_result_not_an_error():
    run = geardyn.run(preset="jump-phenomenon", divergence_bound=2.0, **SHORT)
    assert run.classification == "diverged"
    assert run.summary["diverged"]


def test_progress_goes_through_the_stages_to_the_end():
    seen = []
    geardyn.run(preset="paper-fig3", progress=lambda stage, fraction: seen.append((stage, fraction)),
                transient_periods=2000, record_periods=400, lyapunov_periods=2000)
    assert seen, "progress was reported"
    assert {stage for stage, _ in seen} <= {"transient", "record", "lyapunov"}
    assert all(0.0 <= f <= 1.0 for _, f in seen)
    assert seen[-1][1] == 1.0


def test_progress_true_shows_a_tqdm_bar_when_tqdm_is_installed(capsys):
    pytest.importorskip("tqdm")
    run = geardyn.run(preset="paper-fig3", progress=True, transient_periods=2000,
                      record_periods=400, lyapunov_periods=0)
    assert run.classification
    shown = capsys.readouterr().err
    assert "transient" in shown or "record" in shown, shown
    assert "‰" in shown, shown


def test_a_progress_that_is_not_callable_is_an_input_error():
    with pytest.raises(geardyn.InputError, match="progress"):
        geardyn.run(preset="paper-fig3", progress="yes", **SHORT)


def test_a_progress_callback_that_raises_stops_the_run_with_its_exception():
    def fail(stage, fraction):
        raise RuntimeError("stop here")

    with pytest.raises(RuntimeError, match="stop here"):
        geardyn.run(preset="paper-fig3", progress=fail, transient_periods=20000)


def test_tables_convert_to_pandas_when_it_is_installed():
    pandas = pytest.importorskip("pandas")
    run = geardyn.run(preset="paper-fig4", **SHORT)
    frame = run.history.to_pandas()
    assert isinstance(frame, pandas.DataFrame)
    assert list(frame.columns) == run.history.headers
    assert np.array_equal(frame["y1g [b_c]"].to_numpy(), run.history["y1g"])


def test_a_fraction_is_the_key_s_value_on_every_python():
    """A float is read as a float (CPython 3.9 would read it as a truncated int first)."""
    run = geardyn.run(preset="paper-fig4", backlash=3.5e-5, mesh_damping=1234.5, **SHORT)
    assert "backlash = 3.5e-5" in run.scenario, run.scenario
    assert "mesh_damping = 1234.5" in run.scenario, run.scenario
