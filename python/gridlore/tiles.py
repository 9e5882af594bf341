"""Tiled derivation as separate jobs, for a scheduler to run on other machines.

``gridlore solve MAP --tile N`` cuts the map into tiles of ``N × N`` cells, solves each tile's
components on its own, then the components that cross tile borders; the result equals the
whole-map derivation bit for bit. Here the same passes are plain functions whose inputs and outputs
are strings, bytes and lists of integers, so any scheduler can ship them (:mod:`gridlore.dask` runs
them on a Dask cluster):

1. :func:`plan` — the tiles and the priority levels, as a spec string every other job takes;
2. :func:`solve_tile` — one tile, for each ``k`` in ``range(Assembly(spec, out).tiles)``;
3. :meth:`Assembly.clusters` — once every tile is in, the clusters of crossing pieces;
4. :func:`solve_clusters` — the border components of some of those clusters;
5. :meth:`Assembly.finish` — the derived map renamed into place, and the report.

Jobs read the map, a ``.npy`` file (uint8 state codes or float masses), a window at a time, so the
map's path must name the same file on every machine that runs one. The :class:`Assembly` writes
the derived map (uint8 state codes) as results arrive, a tile's core at a time.
"""

from __future__ import annotations

import os
from typing import Any, List, Mapping, Optional, Union

from . import _gridlore, _params

__all__ = ["Assembly", "plan", "solve_tile", "solve_clusters"]

#: The client's half of a tiled derivation: ``Assembly(spec, output)`` creates the output's temporary
#: file beside ``output`` (a ``.npy``); ``add_tile(result)`` takes tile results in any order,
#: ``clusters()`` the second wave's clusters, ``add_border(result)`` their results in that order,
#: and ``finish(seconds)`` returns ``(output, report_json)``.
Assembly = _gridlore.TileAssembly

PathLike = Union[str, "os.PathLike[str]"]


def plan(
    map_path: PathLike,
    rules: Optional[str] = None,
    params: Optional[Mapping[str, Any]] = None,
    tile: int = 2048,
    encoding: str = "seq-counter",
    sat: str = "cadical",
    threads: int = 1,
    deadline: Optional[float] = None,
) -> str:
    """The plan job: the spec of a tiled derivation of the ``.npy`` map at ``map_path``.

    ``rules`` and ``params`` are as :func:`gridlore.derive` takes them (rules over ``regions(...)``
    cannot be tiled: :class:`gridlore.RulesError`); ``tile`` is the side of a tile in cells;
    ``encoding`` (``"seq-counter"``, ``"totalizer"``) and ``sat`` are ``solve``'s ``--encoding`` and
    ``--sat``; ``threads`` is each later job's (0: every core of its machine); ``deadline``, in
    seconds since the epoch (``time.time() + timeout``), is when solving stops (components cut off
    keep the best model found). For rules at two priorities or more the levels take a grounding
    pass over the whole map, with every core of the machine the plan job runs on.
    """
    if isinstance(tile, bool) or not isinstance(tile, int) or tile < 1:
        raise ValueError(f"tile must be a number of cells ≥ 1, not {tile!r}")
    if isinstance(threads, bool) or not isinstance(threads, int) or threads < 0:
        raise ValueError(f"threads must be an integer ≥ 0, not {threads!r}")
    path = os.fspath(map_path)
    return _gridlore.tile_plan(path, rules, _params(params), tile, encoding, sat, threads, deadline)


def solve_tile(spec: str, k: int) -> bytes:
    """The tile job: tile ``k`` of the spec's plan ground and solved; the bytes
    :meth:`Assembly.add_tile` takes."""
    return _gridlore.tile_solve(spec, k)


def solve_clusters(spec: str, clusters: List[List[int]]) -> bytes:
    """The cluster job: the border components of some of :meth:`Assembly.clusters`; the bytes
    :meth:`Assembly.add_border` takes."""
    return _gridlore.tile_solve_clusters(spec, clusters)
