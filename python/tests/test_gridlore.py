"""The Python package against the command line, on the repository's shipped examples.

The command line is the reference: ``GRIDLORE_BIN`` or ``target/release/gridlore`` of the
repository (``cargo build --release`` makes it; ``.ci/run`` builds it before these tests).
"""

import json
import os
from pathlib import Path
import subprocess

import numpy as np
import pytest

import gridlore

REPO = Path(__file__).resolve().parents[2]
BIN = os.environ.get("GRIDLORE_BIN", str(REPO / "target" / "release" / "gridlore"))


def cli(*args, check=True):
    out = subprocess.run([BIN, *args], cwd=REPO, capture_output=True, text=True)
    if check:
        assert out.returncode == 0, out.stderr
    return out


def example(name):
    return str(REPO / "examples" / name)


def without_seconds(report):
    return {k: v for k, v in report.items() if k != "seconds"}


@pytest.mark.parametrize("name", ["office.map", "fig1/fig1d.map", "fig1/fused.npy", "ros/office_scale.yaml"])
def test_derive_equals_solve(tmp_path, name):
    out = tmp_path / "derived.map"
    report = json.loads(cli("solve", example(name), "--json", "-o", str(out)).stdout)
    derived, py_report = gridlore.derive(gridlore.read_map(example(name)))
    assert derived.dtype == np.uint8
    np.testing.assert_array_equal(derived, gridlore.read_map(out))
    assert without_seconds(py_report) == without_seconds(report)
    assert set(py_report["seconds"]) == {"ground", "lower", "solve", "write"}


def test_params_and_rules_as_set_and_rules_files(tmp_path):
    out = tmp_path / "d.map"
    rules = (REPO / "rules" / "office.rules").read_text()
    report = json.loads(
        cli("solve", example("office.map"), "--set", "wall_len=7", "--set", "wall_ratio=60%", "--json", "-o", str(out)).stdout
    )
    derived, py_report = gridlore.derive(
        gridlore.read_map(example("office.map")), rules=rules, params={"wall_len": 7, "wall_ratio": "60%"}
    )
    np.testing.assert_array_equal(derived, gridlore.read_map(out))
    assert py_report["falsified_weight"] == report["falsified_weight"]
    # And the default differs, so the parameters did reach the solver.
    default, _ = gridlore.derive(gridlore.read_map(example("office.map")))
    assert (default != derived).any()


def test_masses_and_codes_of_the_same_map_derive_alike():
    codes = gridlore.read_map(example("office.map"))
    one_hot = np.eye(4)[codes]  # code k -> mass 1 on channel k
    assert one_hot.shape == codes.shape + (4,)
    assert codes.dtype == np.uint8
    a, ra = gridlore.derive(codes)
    # Codes of any integer or float type give the same map.
    for other in (codes.astype(np.int64), codes.astype(np.float64)):
        np.testing.assert_array_equal(gridlore.derive(other)[0], a)
    b, rb = gridlore.derive(one_hot.astype(np.float32))  # float32 masses are accepted as in .npy
    np.testing.assert_array_equal(a, b)
    assert ra["falsified_weight"] == rb["falsified_weight"]


def test_check_lists_what_check_json_lists(tmp_path):
    source = "param w: weight = 3\nrule r weight w {\n  then cell(here) is fusd(here)\n}\n"
    path = tmp_path / "bad.rules"
    path.write_text(source)
    out = cli("check", str(path), "--format", "json", check=False)
    assert out.returncode == 1
    want = json.loads(out.stdout)["diagnostics"]
    got = gridlore.check(source, name=str(path))
    assert got == want
    assert got and got[0]["severity"] == "error" and got[0]["line"] == 3
    assert gridlore.check(gridlore.OFFICE_RULES) == []


def test_rule_errors_raise_with_the_rendered_diagnostic():
    with pytest.raises(gridlore.RulesError) as e:
        gridlore.derive(np.full((3, 3), gridlore.UNKNOWN), rules="param w: weight = 3\nrule r weight ww { then cell(here) is empty }")
    text = str(e.value)
    assert "ww" in text and "help" in text and "gridlore::check::" in text, text
    assert isinstance(e.value, gridlore.GridloreError)
    with pytest.raises(gridlore.RulesError):
        gridlore.derive(np.full((3, 3), gridlore.UNKNOWN), params={"wall_len": "long"})


def test_bad_maps_raise_map_errors_naming_the_cell():
    bad = np.zeros((2, 3, 4))
    bad[..., 3] = 1.0
    bad[0, 1] = [0.5, 0.5, 0.5, 0.0]  # top row, x = 1: y = 1
    with pytest.raises(gridlore.MapError, match=r"cell \(1,1\)"):
        gridlore.derive(bad)
    with pytest.raises(gridlore.MapError, match="state code 7"):
        gridlore.derive(np.array([[1, 7]]))
    # 259 would be 3 after a cast to uint8: it must be refused, not wrapped.
    with pytest.raises(gridlore.MapError, match=r"cell \(0,0\).*state code 259"):
        gridlore.derive(np.array([[259, 1]], dtype=np.int64))
    with pytest.raises(gridlore.MapError):
        gridlore.derive(np.zeros((2, 2, 3)))
    with pytest.raises(gridlore.MapError, match="missing.map"):
        gridlore.read_map("missing.map")


def test_explain_equals_explain_json():
    want = json.loads(cli("explain", example("fig1/fig1d.map"), "--cell", "2,1", "--json").stdout)
    got = gridlore.explain(gridlore.read_map(example("fig1/fig1d.map")), (2, 1))
    assert got == want
    with pytest.raises(ValueError):
        gridlore.explain(gridlore.read_map(example("fig1/fig1d.map")), (99, 0))


@pytest.mark.parametrize("ext", ["map", "png", "yaml"])
def test_write_map_writes_what_convert_writes(tmp_path, ext):
    ours, theirs = tmp_path / f"ours.{ext}", tmp_path / f"theirs.{ext}"
    frame = gridlore.Frame(0.05, -6.0, -4.5, 0.0)
    m, f = gridlore.read_map_with_frame(example("ros/office_scale.yaml"))
    assert f == frame
    if ext == "yaml":
        with pytest.warns(UserWarning, match="734 conflict cell"):
            gridlore.write_map(ours, m, frame)
    else:
        gridlore.write_map(ours, m)
    cli("convert", example("ros/office_scale.yaml"), "-o", str(theirs))
    if ext == "yaml":
        assert ours.with_suffix(".pgm").read_bytes() == theirs.with_suffix(".pgm").read_bytes()
        assert ours.read_text().replace("ours", "theirs") == theirs.read_text()
    else:
        assert ours.read_bytes() == theirs.read_bytes()
    np.testing.assert_array_equal(gridlore.read_map(ours), gridlore.read_map(theirs))


def test_write_map_keeps_masses_and_frame_as_fuse_does(tmp_path):
    ours, theirs = tmp_path / "ours.npy", tmp_path / "theirs.npy"
    m, frame = gridlore.read_map_with_frame(example("ros/office_scale.yaml"))
    gridlore.write_map(ours, m, frame)
    cli("fuse", example("ros/office_scale.yaml"), "-o", str(theirs))
    assert ours.read_bytes() == theirs.read_bytes()
    back, back_frame = gridlore.read_map_with_frame(ours)
    np.testing.assert_array_equal(back, m)
    assert back_frame == frame


def test_graded_ros_cells_are_conflict_or_unknown():
    graded = gridlore.read_map(example("ros/office_scale.yaml"))
    assert graded.shape == (180, 240, 4)
    codes = gridlore.read_map(example("office.map"))
    conflict = codes == gridlore.CONFLICT
    np.testing.assert_array_equal(graded[conflict][:, 0], 0.5)  # half the mass on ∅, the grade in e/o
    unknown = gridlore.read_map(example("ros/office_scale.yaml"), ambiguous="unknown")
    np.testing.assert_array_equal(unknown[conflict][:, 3], 0.5)


def test_occupancy_grid_helpers_turn_rows_around():
    # A 3 x 2 OccupancyGrid, bottom row first: row y=0 is [0, 100, -1], row y=1 is [50, 10, 90].
    data = [0, 100, -1, 50, 10, 90]
    codes = gridlore.from_occupancy_grid(data, width=3, height=2)
    E, O, U, C = gridlore.EMPTY, gridlore.OCCUPIED, gridlore.UNKNOWN, gridlore.CONFLICT
    np.testing.assert_array_equal(codes, [[C, E, O], [E, O, U]])
    np.testing.assert_array_equal(
        gridlore.from_occupancy_grid(data, 3, 2, ambiguous="unknown"), [[U, E, O], [E, O, U]]
    )
    assert gridlore.to_occupancy_grid(codes).tolist() == [0, 100, -1, -1, 0, 100]
    assert gridlore.to_occupancy_grid(codes).dtype == np.int8
    with pytest.raises(gridlore.MapError):
        gridlore.from_occupancy_grid([0, 101], 2, 1)


def test_a_timeout_is_an_error_before_a_model_and_generous_ones_change_nothing():
    codes = gridlore.read_map(example("office.map"))
    with pytest.raises(gridlore.DeriveError, match="timeout"):
        gridlore.derive(codes, timeout=0.0)
    derived, report = gridlore.derive(codes, timeout=600.0)
    assert report["optimal"] and report["lower_bound"] == report["falsified_weight"]
    np.testing.assert_array_equal(derived, gridlore.derive(codes)[0])
    with pytest.raises(ValueError):
        gridlore.derive(codes, timeout=-1)


def test_categorize_follows_the_tie_rule_and_the_cli(tmp_path):
    m = np.array([[[0.25, 0.25, 0.25, 0.25], [0.0, 0.5, 0.5, 0.0], [0.0, 0.5, 0.0, 0.5], [0.1, 0.2, 0.3, 0.4]]])
    np.testing.assert_array_equal(gridlore.categorize(m), [[gridlore.CONFLICT, gridlore.OCCUPIED, gridlore.EMPTY, gridlore.UNKNOWN]])
    out = tmp_path / "fused.map"
    cli("convert", example("fig1/fused.npy"), "-o", str(out))
    np.testing.assert_array_equal(gridlore.categorize(gridlore.read_map(example("fig1/fused.npy"))), gridlore.read_map(out))


def test_the_readme_notebook_runs_on_the_intel_log(tmp_path):
    # python/README.md's example, step by step, with the repository's CLI.
    npy = tmp_path / "intel.npy"
    cli("map-log", "data/logs/intel.gfs.log", "-o", str(npy))
    masses = np.load(npy)
    assert masses.shape == (581, 585, 4)
    derived, report = gridlore.derive(masses)
    assert report["optimal"] and report["changed_cells"] > 1000
    fused = gridlore.categorize(masses)
    assert (derived != fused).sum() == report["changed_cells"]
    row, col = np.argwhere(derived != fused)[0]
    why = gridlore.explain(masses, (int(col), int(derived.shape[0] - 1 - row)))
    assert why["fused"] != why["derived"]
    solved = tmp_path / "solved.map"
    cli("solve", str(npy), "-o", str(solved))
    np.testing.assert_array_equal(derived, gridlore.read_map(solved))
