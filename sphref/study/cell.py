"""A cell: one table or figure of the paper, reproduced.

A cell is a function that takes its own output folder and the resolution
mode (``quick`` or ``full``) and returns a JSON-able dict with at least
``markdown`` (its part of the report, paper values beside ours) and
optionally ``reduced`` (a sentence on what ``--quick`` reduced).
:mod:`sphref.reproduce` runs cells and assembles the report.

Cost: none (a record).
"""

from __future__ import annotations

from dataclasses import dataclass
from pathlib import Path
from typing import Any, Callable


@dataclass(frozen=True)
class Cell:
    """One reproducible piece of the study."""

    name: str
    section: str
    run: Callable[[Path, str], dict[str, Any]]
    #: runs only when asked for by name with --only (the nr = 526 vortex pair, 870857 particles)
    opt_in: bool = False
    #: rough run time in seconds per mode, printed before the cell starts
    estimate_s: dict[str, float] | None = None
