"""The tile jobs of gridlore.tiles called one after the other in this process, as any scheduler
would ship them: the result of ``gridlore solve --tile N``, and clear errors for misuse."""

import json
import pickle

import numpy as np
import pytest

import gridlore
import gridlore.tiles as tiles

from test_gridlore import cli, without_seconds


@pytest.fixture(scope="module")
def small_map(tmp_path_factory):
    path = tmp_path_factory.mktemp("small") / "g.npy"
    cli("generate", "--size", "200x150", "--seed", "5", "-o", str(path))
    return path


def run_jobs(spec, out, tile_order):
    a = tiles.Assembly(spec, str(out))
    for k in tile_order(a.tiles):
        # Through pickle, as a scheduler ships results between processes.
        a.add_tile(pickle.loads(pickle.dumps(tiles.solve_tile(spec, k))))
    clusters = a.clusters()
    assert all(c == sorted(set(c)) for c in clusters)
    a.add_border(tiles.solve_clusters(spec, clusters[:3]))
    a.add_border(tiles.solve_clusters(spec, clusters[3:]))
    path, report = a.finish(0.0)
    assert path == out  # a pathlib.Path
    return json.loads(report)


def test_jobs_in_any_tile_order_give_solve_tiles_result(small_map, tmp_path):
    theirs = json.loads(cli("solve", str(small_map), "--tile", "40", "-o", str(tmp_path / "theirs.npy"), "--json").stdout)
    spec = tiles.plan(small_map, tile=40)
    for name, order in [("forward", range), ("backward", lambda n: reversed(range(n)))]:
        ours = run_jobs(spec, tmp_path / f"{name}.npy", order)
        assert without_seconds(ours) == without_seconds(theirs), name
        assert (tmp_path / f"{name}.npy").read_bytes() == (tmp_path / "theirs.npy").read_bytes(), name


def test_misuse_is_a_clear_error_and_leaves_no_output(small_map, tmp_path):
    spec = tiles.plan(small_map, tile=100)
    out = tmp_path / "out" / "d.npy"
    out.parent.mkdir()
    with pytest.raises(ValueError, match="not a tile job spec"):
        tiles.solve_tile("{}", 0)
    other = json.loads(spec)
    other["version"] = "0.0.0"
    with pytest.raises(ValueError, match="planned by gridlore 0.0.0"):
        tiles.solve_tile(json.dumps(other), 0)
    with pytest.raises(ValueError, match="tile 9 of a plan of 4 tiles"):
        tiles.solve_tile(spec, 9)
    with pytest.raises(ValueError, match="non-empty ascending"):
        tiles.solve_clusters(spec, [[5, 3]])
    with pytest.raises(gridlore.MapError, match=r"\.npy file"):
        tiles.Assembly(spec, str(tmp_path / "d.map"))
    with pytest.raises(gridlore.MapError, match="the map itself"):
        tiles.Assembly(spec, str(small_map))
    a = tiles.Assembly(spec, str(out))
    with pytest.raises(ValueError, match="not a tile result"):
        a.add_tile(b"gltile1\n" + b"\xff" * 20)
    with pytest.raises(ValueError, match="not a tile result"):
        a.add_tile(tiles.solve_tile(spec, 0)[:-1])
    a.add_tile(tiles.solve_tile(spec, 0))
    with pytest.raises(ValueError, match="tile 0 was added before"):
        a.add_tile(tiles.solve_tile(spec, 0))
    with pytest.raises(ValueError, match="border results come after"):
        a.add_border(b"[]")
    with pytest.raises(ValueError, match="tile 1 of 4 is missing"):
        a.clusters()
    with pytest.raises(ValueError, match="tile result of another plan"):
        a.add_tile(tiles.solve_tile(tiles.plan(small_map, tile=50), 1))
    a.close()
    assert list(out.parent.iterdir()) == []
    # A map that changed since the plan is refused, not read with the old plan.
    np.save(tmp_path / "moved.npy", np.load(small_map)[:, :120])
    moved = tiles.plan(tmp_path / "moved.npy", tile=100)
    np.save(tmp_path / "moved.npy", np.load(small_map))
    with pytest.raises(gridlore.MapError, match="since the job was planned"):
        tiles.solve_tile(moved, 0)
    with pytest.raises(ValueError, match="tile must be"):
        tiles.plan(small_map, tile=0)
    with pytest.raises(ValueError, match="encoding must be"):
        tiles.plan(small_map, encoding="unary")


def test_exceptions_pickle_as_the_packages_classes():
    # A worker's exception reaches the client through pickle.
    for cls in (gridlore.GridloreError, gridlore.RulesError, gridlore.MapError, gridlore.DeriveError):
        e = pickle.loads(pickle.dumps(cls("why")))
        assert type(e) is cls and str(e) == "why"
