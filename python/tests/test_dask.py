"""gridlore.dask on a LocalCluster of two worker processes against ``gridlore solve --tile N``.

Every test compares the derived ``.npy`` byte for byte and the report but its seconds with the
command line's single-machine run (``GRIDLORE_BIN``, as test_gridlore.py finds it).
"""

import json
import os

import numpy as np
import pytest

import gridlore
import gridlore.dask

distributed = pytest.importorskip("distributed", reason="gridlore.dask needs dask[distributed]")

from test_gridlore import REPO, cli, example, without_seconds  # noqa: E402

REGIONS = "rule pocket weight 2 * size(r) {\n  for each r in regions(uncertain, vonneumann, max 4)\n  then all(n in r: cell(n) is empty)\n}\n"
# Two priority levels: the plan job sums every tile's weights before any tile is solved.
PRIORITIES = (
    "include office\n"
    "rule walls_first weight 1 @ 1 {\n  when count(n in moore(1): fused(n) is occupied) >= 3\n  then cell(here) is occupied\n}\n"
)


@pytest.fixture(scope="module")
def client():
    with distributed.LocalCluster(
        n_workers=2, threads_per_worker=1, processes=True, dashboard_address=None
    ) as cluster, distributed.Client(cluster) as c:
        yield c


@pytest.fixture(scope="module")
def small_map(tmp_path_factory):
    path = tmp_path_factory.mktemp("small") / "g.npy"
    cli("generate", "--size", "300x220", "--seed", "3", "-o", str(path))
    return path


def solve_tiled(map_path, out, tile, *extra):
    """``gridlore solve MAP --tile N -o OUT --json``'s report."""
    return json.loads(cli("solve", str(map_path), "--tile", str(tile), "-o", str(out), "--json", *extra).stdout)


def assert_same_run(ours, theirs, our_report, their_report):
    assert our_report["optimal"] == their_report["optimal"]
    assert without_seconds(our_report) == without_seconds(their_report)
    assert ours.read_bytes() == theirs.read_bytes()


def test_a_map_thousands_of_cells_a_side_derives_as_on_one_machine(client, tmp_path):
    fused = tmp_path / "office.npy"
    cli("generate", "--size", "3000x2000", "-o", str(fused))
    theirs = solve_tiled(fused, tmp_path / "theirs.npy", 512)
    ours = gridlore.dask.derive(client, fused, tmp_path / "ours.npy", tile=512)
    assert_same_run(tmp_path / "ours.npy", tmp_path / "theirs.npy", ours, theirs)
    assert ours["changed_cells"] > 0 and set(ours["seconds"]) == {"ground", "lower", "solve", "write"}


# Border clusters one a task, all in one task, and the default four tasks a worker thread.
@pytest.mark.parametrize("tile, border_tasks", [(16, 100_000), (64, 1), (1000, None)])
def test_every_tile_size_gives_the_whole_maps_result(client, small_map, tmp_path, tile, border_tasks):
    ours = gridlore.dask.derive(client, small_map, tmp_path / "ours.npy", tile=tile, border_tasks=border_tasks)
    theirs = solve_tiled(small_map, tmp_path / "theirs.npy", tile)
    assert_same_run(tmp_path / "ours.npy", tmp_path / "theirs.npy", ours, theirs)
    # And the whole map derived at once, in memory.
    whole, report = gridlore.derive(np.load(small_map))
    np.testing.assert_array_equal(np.load(tmp_path / "ours.npy"), whole)
    assert without_seconds(ours) == without_seconds(report)


def test_graded_masses_keep_their_evidence_and_frame(client, small_map, tmp_path):
    codes = np.load(small_map)
    rng = np.random.default_rng(7)
    masses = np.eye(4)[codes]
    lean = rng.random(codes.shape) * 0.5
    unknown = codes == gridlore.UNKNOWN
    masses[unknown, gridlore.EMPTY] = lean[unknown]
    masses[unknown, gridlore.UNKNOWN] = 1 - lean[unknown]
    fused = tmp_path / "masses.npy"
    gridlore.write_map(fused, masses, gridlore.Frame(0.05, -3.0, 2.0, 0.0))
    rules_path = REPO / "rules" / "office-evidence.rules"
    ours = gridlore.dask.derive(client, fused, tmp_path / "ours.npy", rules=rules_path.read_text(), tile=64)
    theirs = solve_tiled(fused, tmp_path / "theirs.npy", 64, "--rules", str(rules_path))
    assert_same_run(tmp_path / "ours.npy", tmp_path / "theirs.npy", ours, theirs)
    assert (tmp_path / "ours.frame.json").read_bytes() == (tmp_path / "theirs.frame.json").read_bytes()
    # The masses mattered: the office rules alone give another map.
    plain = gridlore.dask.derive(client, fused, tmp_path / "plain.npy", tile=64)
    assert plain["falsified_weight"] != ours["falsified_weight"]


def test_priority_levels_params_and_timeouts_as_on_one_machine(client, small_map, tmp_path):
    ours = gridlore.dask.derive(client, small_map, tmp_path / "ours.npy", rules=PRIORITIES, params={"wall_len": 7}, tile=50)
    rules = tmp_path / "priorities.rules"
    rules.write_text(PRIORITIES)
    theirs = solve_tiled(small_map, tmp_path / "theirs.npy", 50, "--rules", str(rules), "--set", "wall_len=7")
    assert len(ours["levels"]) == 2
    assert_same_run(tmp_path / "ours.npy", tmp_path / "theirs.npy", ours, theirs)
    # Past the deadline before any tile starts: every component keeps what it had, as `--timeout 0`.
    ours = gridlore.dask.derive(client, small_map, tmp_path / "late.npy", tile=64, timeout=0)
    theirs = solve_tiled(small_map, tmp_path / "late_cli.npy", 64, "--timeout", "0")
    assert not ours["optimal"]
    assert_same_run(tmp_path / "late.npy", tmp_path / "late_cli.npy", ours, theirs)


def test_errors_raise_the_packages_exceptions_and_write_nothing(client, small_map, tmp_path):
    out = tmp_path / "out" / "derived.npy"
    out.parent.mkdir()
    with pytest.raises(gridlore.RulesError, match="rule `pocket` ranges over regions"):
        gridlore.dask.derive(client, small_map, out, rules=REGIONS, tile=64)
    with pytest.raises(gridlore.MapError, match="no-such-map.npy"):
        gridlore.dask.derive(client, tmp_path / "no-such-map.npy", out, tile=64)
    with pytest.raises(gridlore.MapError, match=r"\.npy files"):
        gridlore.dask.derive(client, example("office.map"), out, tile=64)
    # Found by a tile task on a worker: the hard rules contradict each other.
    never = "rule never hard {\n  then cell(here) is empty and cell(here) is occupied\n}\n"
    with pytest.raises(gridlore.DeriveError, match="contradict each other"):
        gridlore.dask.derive(client, small_map, out, rules=never, tile=64)
    # Found by the client once every tile is in: the fused map breaks a hard rule.
    seen = "rule seen hard {\n  then fused(here) is empty\n}\n"
    with pytest.raises(gridlore.DeriveError, match="hard rule `seen` cannot hold"):
        gridlore.dask.derive(client, small_map, out, rules=seen, tile=64)
    with pytest.raises(ValueError, match="tile must be"):
        gridlore.dask.derive(client, small_map, out, tile=0)
    with pytest.raises(ValueError, match="timeout"):
        gridlore.dask.derive(client, small_map, out, tile=64, timeout=-1)
    assert os.listdir(out.parent) == [], "an output or its temporary file was left"
