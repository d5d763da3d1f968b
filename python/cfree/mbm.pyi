from os import PathLike

import numpy as np

from . import Environment, Robot

__all__ = ["load"]

def load(scene: str | PathLike[str], request: str | PathLike[str], robot: Robot) -> tuple[Environment, np.ndarray, np.ndarray]: ...
