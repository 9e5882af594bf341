"""Type stubs of the native module; use the wrappers in ``gridlore`` (they document every argument)."""

from typing import List, Optional, Tuple, Union
import os
import pathlib

import numpy as np
import numpy.typing as npt

VERSION: str
OFFICE_RULES: str

class GridloreError(Exception): ...
class RulesError(GridloreError): ...
class MapError(GridloreError): ...
class DeriveError(GridloreError): ...

def check_json(source: str, name: str, params: List[Tuple[str, str]]) -> str: ...
def derive_codes(
    array: Union[npt.NDArray[np.uint8], npt.NDArray[np.float64]],
    rules: Optional[str],
    params: List[Tuple[str, str]],
    timeout: Optional[float],
    threads: int,
) -> Tuple[npt.NDArray[np.uint8], str]: ...
def explain_json(
    array: Union[npt.NDArray[np.uint8], npt.NDArray[np.float64]],
    x: int,
    y: int,
    rules: Optional[str],
    params: List[Tuple[str, str]],
    timeout: Optional[float],
    threads: int,
    mass_scale: int,
) -> str: ...
def read_map(
    path: "str | os.PathLike[str]", ambiguous_unknown: bool
) -> Tuple[Union[npt.NDArray[np.uint8], npt.NDArray[np.float64]], List[int], Optional[Tuple[float, float, float, float]]]: ...
def write_map(
    path: "str | os.PathLike[str]",
    array: Union[npt.NDArray[np.uint8], npt.NDArray[np.float64]],
    frame: Optional[Tuple[float, float, float, float]],
) -> List[str]: ...
def read_bag_maps(
    path: "str | os.PathLike[str]", topic: str, ambiguous_unknown: bool
) -> List[Tuple[int, int, str, int, Union[npt.NDArray[np.uint8], npt.NDArray[np.float64]], List[int], Tuple[float, float, float, float]]]: ...
def bag_topics_json(path: "str | os.PathLike[str]") -> str: ...
def derive_bag_json(
    path: "str | os.PathLike[str]",
    output: Optional[str],
    topic: str,
    output_topic: str,
    rules: Optional[str],
    params: List[Tuple[str, str]],
    at: Optional[float],
    every: Optional[int],
    threads: int,
    ambiguous_unknown: bool,
) -> str: ...
def tile_plan(
    map: "str | os.PathLike[str]",
    rules: Optional[str],
    params: List[Tuple[str, str]],
    tile: int,
    encoding: str,
    sat: str,
    threads: int,
    deadline: Optional[float],
) -> str: ...
def tile_solve(spec: str, k: int) -> bytes: ...
def tile_solve_clusters(spec: str, clusters: List[List[int]]) -> bytes: ...

class TileAssembly:
    def __init__(self, spec: str, output: "str | os.PathLike[str]") -> None: ...
    @property
    def tiles(self) -> int: ...
    def add_tile(self, result: bytes) -> None: ...
    def clusters(self) -> List[List[int]]: ...
    def add_border(self, result: bytes) -> None: ...
    def finish(self, seconds: float) -> Tuple[pathlib.Path, str]: ...
    def close(self) -> None: ...
