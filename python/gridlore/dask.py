"""A tiled derivation on a Dask distributed cluster: the jobs of :mod:`gridlore.tiles` as tasks.

The plan runs as one task, the tiles as one task each, the border clusters as a second wave of
tasks; the client writes the derived map as tile results arrive and returns ``gridlore solve
--json``'s report. The result is ``gridlore solve MAP --tile N -o OUT.npy``'s, byte for byte.
Workers read the map, and the client reads the map and writes the output, so both paths must name
the same files on every machine (shared storage such as NFS, mounted at the same path).

Dask is imported when :func:`derive` is called: the package itself does not need it.
"""

from __future__ import annotations

import json
import os
import time
import uuid
from typing import Any, Dict, List, Mapping, Optional

from . import tiles

__all__ = ["derive"]


def derive(
    client: Any,
    map_path: tiles.PathLike,
    output_path: tiles.PathLike,
    rules: Optional[str] = None,
    params: Optional[Mapping[str, Any]] = None,
    tile: int = 2048,
    threads: int = 1,
    encoding: str = "seq-counter",
    sat: str = "cadical",
    timeout: Optional[float] = None,
    border_tasks: Optional[int] = None,
) -> Dict[str, Any]:
    """Derive the ``.npy`` map at ``map_path`` tile by tile on ``client``'s cluster into ``output_path``.

    ``client`` is a (synchronous) ``distributed.Client``; ``rules`` and ``params`` are as :func:`gridlore.derive`
    takes them; ``tile`` is the side of a tile in cells (a task holds one tile's window at a time);
    ``threads`` is each task's (1: Dask runs tasks side by side; 0: every core of the worker's
    machine); ``encoding`` and ``sat`` are ``solve``'s ``--encoding`` and ``--sat``; ``timeout`` is
    in seconds from now, on every machine's clock. The border clusters go out in ``border_tasks``
    tasks of neighbouring clusters (default: four for each worker thread).

    Returns the report of ``gridlore solve --json``. Errors are those of the package
    (:class:`gridlore.RulesError` for rules that cannot be tiled, :class:`gridlore.MapError` for a
    map that cannot be read, :class:`gridlore.DeriveError`), raised on the client whichever task
    failed; the output is then not written.
    """
    from distributed import as_completed  # here, so that the package works without Dask

    start = time.perf_counter()
    deadline = _deadline(timeout)
    # Absolute, so that workers started elsewhere find the same files.
    map_path = os.path.abspath(os.fspath(map_path))
    output_path = os.path.abspath(os.fspath(output_path))
    run = uuid.uuid4().hex[:12]
    spec = client.submit(
        tiles.plan, map_path, rules, params, tile, encoding, sat, threads, deadline, key=f"gridlore-plan-{run}"
    ).result()
    assembly = tiles.Assembly(spec, output_path)
    pending: Dict[str, Any] = {}
    try:
        n = assembly.tiles
        keys = [f"gridlore-tile-{run}-{k}" for k in range(n)]
        pending = dict(zip(keys, client.map(tiles.solve_tile, [spec] * n, range(n), key=keys)))
        # Each result leaves the cluster once its core is written: only the pending are kept.
        for future, result in as_completed(list(pending.values()), with_results=True):
            del pending[future.key]
            assembly.add_tile(result)
        clusters = assembly.clusters()
        batches = _batches(clusters, border_tasks or 4 * max(1, _threads(client)))
        keys = [f"gridlore-border-{run}-{i}" for i in range(len(batches))]
        pending = dict(zip(keys, client.map(tiles.solve_clusters, [spec] * len(batches), batches, key=keys)))
        for key in keys:  # in cluster order, as a single machine adds them
            assembly.add_border(pending.pop(key).result())
        _, report = assembly.finish(time.perf_counter() - start)
    except BaseException:
        client.cancel(list(pending.values()))
        assembly.close()  # removes the output's temporary file now, not when the traceback goes
        raise
    return json.loads(report)


def _deadline(timeout: Optional[float]) -> Optional[float]:
    if timeout is None:
        return None
    t = float(timeout)
    if not t >= 0:
        raise ValueError(f"timeout must be a number of seconds ≥ 0, not {timeout!r}")
    return None if t == float("inf") else time.time() + t


def _threads(client: Any) -> int:
    return sum(client.nthreads().values())


def _batches(clusters: List[List[int]], tasks: int) -> List[List[List[int]]]:
    """Neighbouring clusters in at most ``tasks`` batches of about the same number of cells."""
    if not clusters:
        return []
    total = sum(len(c) for c in clusters)
    per_task = max(1, -(-total // max(1, tasks)))
    batches: List[List[List[int]]] = [[]]
    size = 0
    for c in clusters:
        if size >= per_task:
            batches.append([])
            size = 0
        batches[-1].append(c)
        size += len(c)
    return batches
