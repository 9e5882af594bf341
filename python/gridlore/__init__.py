"""gridlore: expert rules over evidential occupancy grid maps, solved exactly by MaxSAT.

Maps are numpy arrays with the **top row first**, as image files and ``.npy`` files store them:
row ``i`` of an ``(h, w)`` array is the map's row ``y = h - 1 - i``, so the command line's cell
``(x, y)`` is ``array[h - 1 - y, x]``. Two kinds of array are maps:

* ``(h, w)`` integer **state codes**: ``CONFLICT`` 0 (∅), ``EMPTY`` 1, ``OCCUPIED`` 2,
  ``UNKNOWN`` 3 (Θ) — the subset masks of docs/SEMANTICS.md §1.1;
* ``(h, w, 4)`` float **masses** m(∅), m(e), m(o), m(Θ) per cell, each cell summing to 1
  (float32-rounded masses are accepted as in ``.npy`` files, §2.6).

ROS ``OccupancyGrid.data`` is bottom row first: :func:`from_occupancy_grid` and
:func:`to_occupancy_grid` convert. Every error is a :class:`GridloreError` whose message is the
diagnostic the command line prints (with the rule source and a help line for rule errors).
"""

from __future__ import annotations

import json
import os
from typing import Any, Dict, List, Mapping, NamedTuple, Optional, Tuple, Union
import warnings

import numpy as np

from . import _gridlore
from ._gridlore import DeriveError, GridloreError, MapError, RulesError

__all__ = [
    "CONFLICT",
    "EMPTY",
    "OCCUPIED",
    "UNKNOWN",
    "OFFICE_RULES",
    "Frame",
    "GridloreError",
    "RulesError",
    "MapError",
    "DeriveError",
    "categorize",
    "check",
    "derive",
    "explain",
    "read_map",
    "read_map_with_frame",
    "write_map",
    "from_occupancy_grid",
    "to_occupancy_grid",
    "BagMap",
    "bag_topics",
    "read_bag",
    "derive_bag",
]

__version__ = _gridlore.VERSION

CONFLICT, EMPTY, OCCUPIED, UNKNOWN = 0, 1, 2, 3

#: The paper's four office rules, used when no ``rules`` are given.
OFFICE_RULES: str = _gridlore.OFFICE_RULES


class Frame(NamedTuple):
    """Where a map lies in the world, as map_server states it (SEMANTICS §2.7)."""

    resolution: float
    """Metres per cell."""
    x: float
    """World x of the outer corner of cell (0, 0), the bottom-left cell, in metres."""
    y: float
    """World y of that corner, in metres."""
    yaw: float
    """Rotation of the map about that corner, in radians."""


def _params(params: Optional[Mapping[str, Any]]) -> List[Tuple[str, str]]:
    # Values as `--set` takes them: 5, 2.5, "70%", True.
    return [(str(k), str(v).lower() if isinstance(v, bool) else str(v)) for k, v in (params or {}).items()]


def _as_map(map: Any) -> np.ndarray:
    a = np.asarray(map)
    if a.ndim == 3 and a.shape[2] == 4:
        return np.ascontiguousarray(a, dtype=np.float64)
    if a.ndim == 2:
        if np.issubdtype(a.dtype, np.integer) and a.size and 0 <= a.min() and a.max() <= 3:
            # One byte a cell; anything else goes as float64 so that the error names the bad cell.
            return np.ascontiguousarray(a, dtype=np.uint8)
        if not (np.issubdtype(a.dtype, np.integer) or np.issubdtype(a.dtype, np.floating)):
            raise MapError(f"state codes must be integers 0..3, got dtype {a.dtype}")
        return np.ascontiguousarray(a, dtype=np.float64)
    raise MapError(f"a map is an (h, w) array of state codes or an (h, w, 4) array of masses, got shape {a.shape}")


def check(source: str, name: str = "rules", params: Optional[Mapping[str, Any]] = None) -> List[Dict[str, Any]]:
    """Every error and warning of a rule program, as ``gridlore check --format json`` lists them.

    Each diagnostic is a dict with ``severity`` (``"error"``, ``"warning"``), ``code``, ``message``,
    ``file``, ``line``, ``column``, ``end_line``, ``end_column`` (1-based; ``None`` without a place),
    ``related`` and ``help``. An empty list: the program checks cleanly. ``include office`` names the
    built-in paper rules.
    """
    return json.loads(_gridlore.check_json(source, name, _params(params)))


def derive(
    map: Any,
    rules: Optional[str] = None,
    params: Optional[Mapping[str, Any]] = None,
    timeout: Optional[float] = None,
    threads: int = 0,
) -> Tuple[np.ndarray, Dict[str, Any]]:
    """Derive a map: the exact MaxSAT optimum of the rules over the fused map.

    ``map`` is an ``(h, w)`` array of state codes or an ``(h, w, 4)`` array of masses, top row first
    (a mass map is categorized, its masses kept for ``mass(...)`` tests). ``rules`` is the text of a
    ``.rules`` program (default: :data:`OFFICE_RULES`), ``params`` overrides its parameters like
    ``--set`` (``{"wall_len": 7, "wall_ratio": "60%"}``), ``timeout`` bounds the whole job in seconds
    (past it while solving, the best model found is returned with ``report["optimal"]`` False; past
    it before any model, :class:`DeriveError`), ``threads`` 0 uses every core.

    Returns ``(derived, report)``: the derived ``(h, w)`` uint8 state codes and the report of
    ``gridlore solve --json`` (``falsified_weight``, ``optimal``, ``changed_cells``, ``per_rule``, ...).
    The GIL is released while solving.
    """
    a = _as_map(map)
    codes, report = _gridlore.derive_codes(a, rules, _params(params), timeout, threads)
    return codes.reshape(a.shape[:2]), json.loads(report)


def explain(
    map: Any,
    cell: Tuple[int, int],
    rules: Optional[str] = None,
    params: Optional[Mapping[str, Any]] = None,
    timeout: Optional[float] = None,
    threads: int = 0,
    mass_scale: int = 10,
) -> Dict[str, Any]:
    """Why cell ``(x, y)`` (x to the right, y up from the bottom row) has its derived state.

    The object of ``gridlore explain MAP --cell X,Y --json``: fused and derived state, the rule
    instances that read the cell with their verdicts, and the cost of forcing each other state.
    """
    x, y = cell
    return json.loads(
        _gridlore.explain_json(_as_map(map), int(x), int(y), rules, _params(params), timeout, threads, mass_scale)
    )


def categorize(masses: Any) -> np.ndarray:
    """The ``(h, w)`` state codes of ``(h, w, 4)`` masses: each cell's subset of largest mass, a tie
    going to the first of ∅, o, e, Θ (SEMANTICS §1.5), as every gridlore command categorizes."""
    m = np.asarray(masses, dtype=np.float64)
    if m.ndim != 3 or m.shape[2] != 4:
        raise MapError(f"expected (h, w, 4) masses, got shape {m.shape}")
    order = np.array([CONFLICT, OCCUPIED, EMPTY, UNKNOWN], dtype=np.uint8)
    # argmax keeps the first of equal maxima: scanning the channels in tie order gives the rule.
    return order[np.argmax(m[..., order], axis=-1)]


def _ambiguous(ambiguous: str) -> bool:
    if ambiguous not in ("conflict", "unknown"):
        raise ValueError(f"ambiguous must be 'conflict' or 'unknown', not {ambiguous!r}")
    return ambiguous == "unknown"


def read_map_with_frame(path: Union[str, "os.PathLike[str]"], ambiguous: str = "conflict") -> Tuple[np.ndarray, Optional[Frame]]:
    """Read any map file (``.map``, ``.png``, ROS ``.yaml``, ``.npy``) and its frame.

    A categorical file gives ``(h, w)`` uint8 state codes, a mass map (``.npy``, a graded ROS map)
    ``(h, w, 4)`` float64 masses; top row first. ``ambiguous`` is what a ROS map's cells observed
    between the thresholds become (``"conflict"`` or ``"unknown"``, like ``--ambiguous``). The frame
    is the ROS YAML's resolution and origin, or a ``.npy``'s sidecar; ``None`` otherwise.
    """
    values, shape, frame = _gridlore.read_map(path, _ambiguous(ambiguous))
    a = values.reshape(shape)
    return a, (Frame(*frame) if frame is not None else None)


def read_map(path: Union[str, "os.PathLike[str]"], ambiguous: str = "conflict") -> np.ndarray:
    """Read any map file as an array (see :func:`read_map_with_frame`)."""
    return read_map_with_frame(path, ambiguous)[0]


def write_map(path: Union[str, "os.PathLike[str]"], map: Any, frame: Optional[Frame] = None) -> None:
    """Write a map in the format of ``path``'s extension, atomically (as every gridlore output).

    ``.npy`` keeps masses (state codes become one-hot masses); ``.map``, ``.png`` and ``.yaml`` take
    the categorical map (masses are categorized). ``frame`` goes into a ROS YAML or a ``.npy``
    sidecar. A conflict cell written to a ROS map becomes unknown, with a :class:`UserWarning`.
    """
    f = None if frame is None else tuple(float(v) for v in frame)
    for message in _gridlore.write_map(path, _as_map(map), f):
        warnings.warn(message, UserWarning, stacklevel=2)


def from_occupancy_grid(
    data: Any,
    width: int,
    height: int,
    free_thresh: float = 0.196,
    occupied_thresh: float = 0.65,
    ambiguous: str = "conflict",
) -> np.ndarray:
    """State codes (top row first) from ROS ``OccupancyGrid.data`` (bottom row first, -1..100).

    -1 is unknown; a value v is empty when v/100 < ``free_thresh``, occupied when v/100 >
    ``occupied_thresh``, and between them an observed but ambiguous cell: conflict, or unknown with
    ``ambiguous="unknown"`` (SEMANTICS §2.5). So 0 is empty and 100 occupied.
    """
    v = np.asarray(data, dtype=np.int64).reshape(int(height), int(width))[::-1]
    if ((v < -1) | (v > 100)).any():
        raise MapError("OccupancyGrid values are -1 (unknown) or 0..100")
    between = UNKNOWN if _ambiguous(ambiguous) else CONFLICT
    p = v / 100.0
    codes = np.full(v.shape, between, dtype=np.uint8)
    codes[p < free_thresh] = EMPTY
    codes[p > occupied_thresh] = OCCUPIED
    codes[v == -1] = UNKNOWN
    return np.ascontiguousarray(codes)


def to_occupancy_grid(codes: Any) -> np.ndarray:
    """ROS ``OccupancyGrid.data`` (int8, bottom row first) from ``(h, w)`` state codes.

    Empty is 0, occupied 100; unknown and conflict are -1 (ROS has no value for a conflict).
    """
    c = np.asarray(codes)
    if c.ndim != 2:
        raise MapError(f"expected (h, w) state codes, got shape {c.shape}")
    out = np.full(c.shape, -1, dtype=np.int8)
    out[c == EMPTY] = 0
    out[c == OCCUPIED] = 100
    return out[::-1].reshape(-1).copy()


class BagMap(NamedTuple):
    """One ``nav_msgs/OccupancyGrid`` message of a bag, as :func:`read_bag` gives it."""

    log_time: int
    """When it was recorded, nanoseconds."""
    stamp: int
    """Its header stamp, nanoseconds."""
    frame_id: str
    """Its header frame."""
    index: int
    """Its number on the topic, from 1."""
    map: np.ndarray
    """State codes ``(h, w)``, or masses ``(h, w, 4)`` when a cell is graded (1..99); top row first."""
    frame: Frame
    """Its resolution and origin."""


def bag_topics(path: Union[str, "os.PathLike[str]"]) -> List[Dict[str, Any]]:
    """The topics of a bag (ROS 2 ``.mcap``, ``.db3`` or bag folder, ROS 1 ``.bag``), as ``gridlore info --json``
    lists them: ``name``, ``type``, ``count``, and ``start`` / ``end`` in seconds."""
    return json.loads(_gridlore.bag_topics_json(path))


def read_bag(path: Union[str, "os.PathLike[str]"], topic: str = "/map", ambiguous: str = "conflict") -> List[BagMap]:
    """The OccupancyGrid messages on ``topic`` of a bag, as ``gridlore solve BAG --topic`` reads them.

    -1 is unknown, 0 empty, 100 occupied; a value 1..99 (map_server's ``scale`` grades) is an observed
    cell between the thresholds, kept as masses like a graded ROS map (SEMANTICS §2.5), whose state is
    ``ambiguous`` (``"conflict"`` or ``"unknown"``). A corrupt or cut bag is a :class:`MapError` naming
    the byte.
    """
    out = []
    for log_time, stamp, frame_id, index, values, shape, frame in _gridlore.read_bag_maps(path, topic, _ambiguous(ambiguous)):
        out.append(BagMap(log_time, stamp, frame_id, index, values.reshape(shape), Frame(*frame)))
    return out


def derive_bag(
    path: Union[str, "os.PathLike[str]"],
    output: Optional[Union[str, "os.PathLike[str]"]] = None,
    topic: str = "/map",
    output_topic: str = "/map_derived",
    rules: Optional[str] = None,
    params: Optional[Mapping[str, Any]] = None,
    at: Optional[float] = None,
    every: Optional[int] = None,
    threads: int = 0,
    ambiguous: str = "conflict",
) -> List[Dict[str, Any]]:
    """Derive the OccupancyGrid messages of a bag, as ``gridlore solve BAG --topic T -o X.mcap``.

    Each message on ``topic`` (or the last one stamped at or before ``at`` seconds, or every
    ``every``-th and the last) is derived with the rules, a live session carried between messages of
    the same geometry; with ``output`` the derived maps go to an MCAP bag on ``output_topic`` with the
    input's stamps, frame, resolution and origin (-1 / 0 / 100). Returns one report a message (``index``,
    ``stamp``, ``changed``, ``whole``, ...), the ``messages`` of ``gridlore solve BAG --json``.
    """
    out = None if output is None else os.fspath(output)
    report = _gridlore.derive_bag_json(
        path, out, topic, output_topic, rules, _params(params), at, every, threads, _ambiguous(ambiguous)
    )
    return json.loads(report)
