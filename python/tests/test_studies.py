"""The studies against the command line's: for the same scenario and options, the same rows
as its CSV files (the 11 digits of a sweep's and a continuation's numbers; a map's and a
basin picture's exactly, as their files write the shortest exact form) and the same JSON."""

import csv
import json
import pathlib

import numpy as np
import pytest

import geardyn


def read_csv(path: pathlib.Path) -> tuple[list[str], list[list[str]]]:
    with open(path, newline="") as f:
        rows = list(csv.reader(f))
    return rows[0], rows[1:]


def field_text(value, exact: bool) -> str:
    """A value as the CSV writes it: numbers in 11 digits or, `exact`, as they read back."""
    if isinstance(value, (bool, np.bool_)):
        return "true" if value else "false"
    if isinstance(value, (int, np.integer)):
        return str(int(value))
    if isinstance(value, (float, np.floating)):
        if np.isnan(value):
            return ""
        return repr(float(value)) if exact else f"{value:.10e}"
    return str(value)


def assert_table_is_the_file(table: geardyn.Table, path: pathlib.Path, exact: bool) -> None:
    headers, rows = read_csv(path)
    assert table.headers == headers
    assert table.rows == len(rows)
    for j, name in enumerate(table):
        column = table[name]
        for k, row in enumerate(rows):
            mine = field_text(column[k], exact)
            if exact and mine and row[j] and column.dtype.kind == "f":
                assert float(row[j]) == column[k], f"{path.name} {name} row {k}"
            else:
                written = row[j]
                if not exact and column.dtype.kind == "f" and written:
                    written = f"{float(written):.10e}"
                assert mine == written, f"{path.name} {name} row {k}: {mine!r} vs {written!r}"


def without(d: dict, *names: str) -> dict:
    return {k: v for k, v in d.items() if k not in names}


def test_a_sweep_is_the_command_lines(tmp_path, geardyn_cli):
    mine = geardyn.sweep(preset="jump-phenomenon", from_=0.7, to=1.2, steps=24, direction="both",
                         transient=100, record=40)
    out = tmp_path / "sweep.csv"
    geardyn_cli("sweep", "--preset", "jump-phenomenon", "--from", "0.7", "--to", "1.2", "--steps",
                "24", "--direction", "both", "--transient", "100", "--record", "40",
                "--out", str(out))
    assert_table_is_the_file(mine.table, out, exact=False)
    assert set(mine["direction"]) == {"up", "down"}
    assert mine.table.units["speed"] == "" and mine.table.units["delta1"] == "b_c"
    assert mine["speed"].dtype == np.float64 and mine["point"].dtype == np.int64


def test_a_sweep_from_the_equilibrium_in_physical_units_is_the_command_lines(tmp_path, geardyn_cli):
    mine = geardyn.sweep(preset="paper-fig4", param="paper_speed", from_=2.0, to=6.0, steps=8,
                         start="equilibrium", transient=60, record=30, units="physical")
    out = tmp_path / "sweep.csv"
    geardyn_cli("sweep", "--preset", "paper-fig4", "--param", "paper_speed", "--from", "2",
                "--to", "6", "--steps", "8", "--start", "equilibrium", "--transient", "60",
                "--record", "30", "--set", "units=physical", "--out", str(out))
    assert_table_is_the_file(mine.table, out, exact=False)
    assert mine.table.units["dte_rms"] == "um"


def test_a_continuation_is_the_command_lines_with_its_special_points(tmp_path, geardyn_cli):
    # The preset's study range: 0.6 to 1.3 of ω_n, the fold and the period doubling inside.
    mine = geardyn.continue_orbits(preset="jump-phenomenon", max_points=80)
    out = tmp_path / "branches.csv"
    geardyn_cli("continue", "--preset", "jump-phenomenon", "--max-points", "80", "--out", str(out))
    assert_table_is_the_file(mine.points, out, exact=False)
    written = json.loads(out.with_suffix(".json").read_text())
    assert mine.branches == written["branches"]
    assert mine.key == "speed"
    kinds = {p["kind"] for p in mine.special_points}
    assert {"fold", "period-doubling"} <= kinds, "the jump phenomenon's branch folds and doubles"
    fold = next(p for p in mine.special_points if p["kind"] == "fold")
    on_branch = mine.branch(fold["branch"])
    assert fold["value"] in on_branch["speed"]
    assert mine.points["stable"].dtype == np.bool_


def test_curves_are_the_command_lines_with_their_cusp(tmp_path, geardyn_cli):
    # The jump's plane: the two folds of the speed sweep meet in a cusp as damping grows.
    plane = dict(x="speed", x_from=0.55, x_to=0.85, y="mesh_damping", y_from=1500.0,
                 y_to=9000.0, seeds=3)
    mine = geardyn.curves(preset="jump-phenomenon", **plane)
    out = tmp_path / "folds.csv"
    geardyn_cli("curves", "--preset", "jump-phenomenon", "--x", "speed", "--x-from", "0.55",
                "--x-to", "0.85", "--y", "mesh_damping", "--y-from", "1500", "--y-to", "9000",
                "--seeds", "3", "--out", str(out))
    assert_table_is_the_file(mine.points, out, exact=False)
    written = json.loads(out.with_suffix(".json").read_text())
    assert mine.curves == written["curves"]
    assert (mine.x, mine.y) == ("speed", "mesh_damping")
    assert [p["kind"] for p in mine.codim2] == ["cusp"]
    assert mine.curve(0).rows == written["curves"][0]["points"]
    assert mine.points["kind"][0] == "fold"


def test_a_map_is_the_command_lines_cell_for_cell(tmp_path, geardyn_cli):
    options = dict(x_steps=8, y_steps=5, transient=100, record=50, lyapunov=100)
    mine = geardyn.map(preset="regime-map", **options)
    out = tmp_path / "map.csv"
    geardyn_cli("map", "--preset", "regime-map", "--x-steps", "8", "--y-steps", "5",
                "--transient", "100", "--record", "50", "--lyapunov", "100", "--out", str(out))
    assert_table_is_the_file(mine.table, out, exact=True)
    written = json.loads(out.with_suffix(".json").read_text())
    assert mine.summary == written
    assert mine.shape == (5, 8)
    assert mine["classification"].shape == (5, 8)
    assert np.array_equal(mine.x, np.unique(mine.table["speed"]))
    assert np.array_equal(mine.y, np.unique(mine.table["input_torque"]))
    # [j, i] is the cell at the j-th y and the i-th x value.
    assert np.all(mine["speed"] == mine.x[None, :]) and np.all(mine["input_torque"] == mine.y[:, None])
    labels, counts = np.unique(mine.labels, return_counts=True)
    assert sorted(zip(labels, counts)) == sorted((l, n) for l, n in written["classifications"])


def test_basins_are_the_command_lines_with_their_attractors(tmp_path, geardyn_cli):
    mine = geardyn.basins(preset="coexisting-attractors", x_steps=16, y_steps=16)
    out = tmp_path / "basins.csv"
    geardyn_cli("basins", "--preset", "coexisting-attractors", "--x-steps", "16", "--y-steps",
                "16", "--out", str(out))
    assert_table_is_the_file(mine.table, out, exact=True)
    written = json.loads(out.with_suffix(".json").read_text())
    assert mine.summary == written
    assert len(mine.attractors) >= 2, "the preset has coexisting attractors"
    for a in mine.attractors:
        assert np.mean(mine.ids == a["id"]) == pytest.approx(a["basin_fraction"])


def test_a_basin_pictures_entropy_is_its_boxes_gibbs_entropy():
    """S_b and S_bb (docs/model.md (B1)) recomputed here from the picture's labels with numpy:
    boxes of ``entropy_box`` cells a side, whole boxes only."""
    mine = geardyn.basins(preset="coexisting-attractors", x_steps=20, y_steps=16, entropy_box=4)
    e = mine.entropy
    ids = mine.ids
    entropies = []
    for by in range(ids.shape[0] // 4):
        for bx in range(ids.shape[1] // 4):
            box = ids[4 * by:4 * by + 4, 4 * bx:4 * bx + 4].ravel()
            p = np.unique(box, return_counts=True)[1] / box.size
            entropies.append(float(-(p * np.log(p)).sum()))
    entropies = np.array(entropies)
    assert (e["box_cells"], e["boxes"]) == (4, 20)
    assert e["boundary_boxes"] == int(np.sum(entropies > 0)) > 0
    assert e["basin_entropy"] == pytest.approx(entropies.mean(), rel=1e-12)
    assert e["boundary_basin_entropy"] == pytest.approx(entropies[entropies > 0].mean(), rel=1e-12)
    assert e["fractal_boundary"] == (e["boundary_basin_entropy"] > np.log(2))


@pytest.mark.parametrize(
    "study, kwargs, words",
    [
        (geardyn.sweep, {"steps": 1, "from_": 0.5, "to": 1.0}, ["steps = 1", "[2, 100000]"]),
        (geardyn.sweep, {"preset": "paper-fig4", "param": "backlash", "to": 1e-4},
         ["no from_", "study_from"]),
        (geardyn.sweep, {"param": "supports", "from_": 0, "to": 1}, ["param supports", "real-valued"]),
        (geardyn.sweep, {"direction": "sideways", "from_": 0.5, "to": 1.0}, ["sideways", "up"]),
        (geardyn.continue_orbits, {"period": 0, "from_": 0.5, "to": 1.0}, ["period = 0", "[1, 64]"]),
        (geardyn.map, {"x": "coupled", "x_from": 0, "x_to": 1}, ["x coupled", "real-valued"]),
        (geardyn.map, {"x": "backlash", "x_to": 1e-4}, ["no x_from", "plane_x_from"]),
        (geardyn.map, {"x_steps": 1}, ["x"]),
        (geardyn.map, {"x_steps": -3}, ["x_steps = -3 is outside the allowed range [2, 8388608]"]),
        (geardyn.map, {"transient": -1}, ["transient_periods = -1", "[0, 1000000]"]),
        (geardyn.continue_orbits, {"max_points": -1, "from_": 0.5, "to": 1.0},
         ["max_points = -1", "[2, 100000]"]),
        (geardyn.sweep, {"steps": 2.5, "from_": 0.5, "to": 1.0},
         ["steps = 2.5: expected a whole number"]),
        (geardyn.map, {"y_steps": True}, ["y_steps = True: expected a whole number"]),
        (geardyn.map, {"x_from": "abc"}, ["x_from = 'abc': expected a number"]),
        (geardyn.basins, {"x_to": float("nan")}, ["x_to = nan: expected a finite number"]),
        (geardyn.basins, {"preset": "coexisting-attractors", "x": "delta9", "x_from": 0, "x_to": 1},
         ["x delta9", "not a state coordinate"]),
        (geardyn.map, {"backlash": -1.0}, ["backlash", "outside the allowed range"]),
        # One field of every study, in the keywords' words: missing, out of range, empty,
        # the same twice.
        (geardyn.sweep, {"steps": 100001, "from_": 0.5, "to": 1.0},
         ["steps = 100001 is outside the allowed range [2, 100000]"]),
        (geardyn.continue_orbits, {"from_": -1.0, "to": 1.0}, ["from_: speed = -1 is outside"]),
        (geardyn.curves, {"seeds": 0}, ["seeds = 0 is outside the allowed range [1, 100]"]),
        (geardyn.curves, {"x": "speed", "x_from": 0.5, "x_to": 0.7, "y": "speed", "y_from": 0.5,
                          "y_to": 0.7},
         ["x and y are both `speed`: a map needs two different ones"]),
        (geardyn.map, {"x_from": 0.5, "x_to": 0.5},
         ["x_from = 0.5 and x_to = 0.5 make an empty range"]),
        (geardyn.basins, {"preset": "coexisting-attractors", "x": "z1_dot", "x_from": 0,
                          "x_to": 1, "y": "z1", "y_to": 1},
         ["no y_from: give it, or set plane_y_from in the scenario (with plane_y = z1)"]),
        (geardyn.basins, {"preset": "coexisting-attractors", "lyapunov": -2},
         ["lyapunov: lyapunov_periods = -2 is outside"]),
        (geardyn.basins, {"preset": "coexisting-attractors", "entropy_box": 0},
         ["entropy_box = 0 is outside the allowed range [1, 1000]"]),
    ],
)
def test_a_bad_study_is_an_input_error_worded_as_keywords(study, kwargs, words):
    kwargs = {"preset": "regime-map", **kwargs}
    with pytest.raises(geardyn.InputError) as raised:
        study(**kwargs)
    message = str(raised.value)
    assert "\n" not in message and "--" not in message, message
    for word in words:
        assert word in message, f"{word!r} not in {message!r}"


def test_numpy_numbers_are_arguments_as_pythons_are():
    given = dict(preset="regime-map", transient=20, record=10, divergence_bound=2.0)
    mine = geardyn.map(x_steps=np.int64(3), y_steps=np.int32(2), x_from=np.float32(0.5),
                       **given)
    plain = geardyn.map(x_steps=3, y_steps=2, x_from=float(np.float32(0.5)), **given)
    assert mine.shape == (2, 3)
    np.testing.assert_array_equal(mine.x, plain.x)


def test_a_diverging_map_cell_is_a_cell_not_an_error():
    mine = geardyn.map(preset="regime-map", x_steps=2, y_steps=2, transient=20, record=10,
                       divergence_bound=2.0)
    assert np.all(mine["diverged"])
    assert set(mine["classification"].ravel()) == {"diverged"}
    assert mine.summary["diverged"] == 4


def test_every_study_function_takes_its_requests_fields_as_keywords():
    """The keywords of each study function are its request's fields (``from_`` for
    ``from``), so a field the engine adds cannot be missing from the Python API."""
    import inspect

    probe = {"sweep": geardyn.sweep, "continue": geardyn.continue_orbits,
             "curves": geardyn.curves, "map": geardyn.map, "basins": geardyn.basins}
    for kind, function in probe.items():
        keywords = {p.name for p in inspect.signature(function).parameters.values()
                    if p.kind == p.KEYWORD_ONLY and p.name != "progress"}
        with pytest.raises(geardyn.InputError) as raised:
            geardyn._geardyn.study(kind, None, None, None, {"no_such_field": 1}, None)
        taken = raised.value.args[0].split("it takes ")[1].rstrip(")").split(", ")
        assert keywords == {"from_" if f == "from" else f for f in taken}, kind
