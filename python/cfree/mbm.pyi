from os import PathLike
from pathlib import Path
from typing import Iterable, Iterator, NamedTuple

import numpy as np

from . import Environment, Robot

__all__ = ["GROUPS", "RANGES", "SETS", "Problem", "find_data", "load", "problems", "robot"]

SETS: tuple[str, ...]
GROUPS: dict[str, str]
RANGES: dict[str, float]

class Problem(NamedTuple):
    set: str
    index: int
    world: Environment
    start: np.ndarray
    goal: np.ndarray

def load(scene: str | PathLike[str], request: str | PathLike[str], robot: Robot) -> tuple[Environment, np.ndarray, np.ndarray]: ...
def find_data(start: str | PathLike[str] | None = None) -> Path | None: ...
def robot(name: str, data: str | PathLike[str] | None = None) -> Robot: ...
def problems(
    robot: Robot | str,
    name: str | None = None,
    data: str | PathLike[str] | None = None,
    sets: Iterable[str] | None = None,
    indices: Iterable[int] | None = None,
) -> Iterator[Problem]: ...
