"""Type stubs for pmo (the extension module pmo._pmo)."""

import os
from typing import Any, Optional, Sequence, Tuple, Union

import numpy as np
import numpy.typing as npt

__version__: str

class ScriptError(Exception):
    """A script with errors: the first error's fields, and all of them in `diagnostics`."""

    code: str
    message: str
    line: int
    column: int
    help: Optional[str]
    diagnostics: list[dict[str, Any]]

class Report:
    """How the simulated card, servos and arm executed a program."""

    outcome: str
    completed: bool
    cycles_run: int
    max_following_error: int
    summary: str
    following_error: npt.NDArray[np.int32]
    """Error counters per cycle, cycles × 3 (card axes 1–3), pulses."""
    joint_angles: npt.NDArray[np.float64]
    """Simulated θ1–θ3 at the end of each cycle, cycles × 3, rad."""
    def json(self) -> str: ...

class Program:
    """A compiled DDA pulse program."""

    duration_s: float
    cycles: int
    axes: list[Tuple[int, int]]
    """(card axis, joint) of each column of `pulses`."""
    pulses: npt.NDArray[np.int32]
    """Pulses per cycle, cycles × axes."""
    net_pulses: list[int]
    trajectory: Tuple[npt.NDArray[np.float64], npt.NDArray[np.float64], npt.NDArray[np.float64]]
    """(t, q, λ): times (n), joint angles (n × 3, rad), arc length (n, m; NaN outside paths)."""
    def simulate(self) -> Report: ...
    def json(self) -> str: ...

class Session:
    """Statements one at a time; variables, functions, paths and the pose carry over."""

    def __init__(self) -> None: ...
    def run(self, statements: str) -> Optional[str]:
        """Runs statements; returns the last value's text (None for none); raises ScriptError."""
    def program(self) -> Program:
        """Every motion run so far."""

def compile(script: Union[str, os.PathLike[str]]) -> Program:
    """Compiles a script given as text, or as a path to a `.pmo` file."""
