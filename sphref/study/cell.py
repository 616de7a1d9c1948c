"""A cell: one table or figure of the paper, reproduced.

A cell is a function of a :class:`Context` — its own output folder, the
resolution mode (``quick`` or ``full``) and the backend its runs use — that
returns a :class:`sphref.study.result.CellResult` (its tables, figures and
verdicts as data). Its ``estimate`` gives the cell's wall time for a mode
and a backend from the one cost model (:mod:`sphref.guards`).
:mod:`sphref.reproduce` runs cells; :mod:`sphref.study.render` writes the report.

Cost: none (a record).
"""

from __future__ import annotations

from dataclasses import dataclass
from pathlib import Path
from typing import TYPE_CHECKING, Callable

if TYPE_CHECKING:
    from .result import CellResult

MODES = ("quick", "full")


@dataclass(frozen=True)
class Context:
    """What a cell runs with: its folder, the mode, the backend of its runs."""

    dir: Path
    mode: str
    backend: str

    def __post_init__(self) -> None:
        if self.mode not in MODES:
            raise ValueError(f"mode must be one of {', '.join(MODES)}, got {self.mode!r}")


@dataclass(frozen=True)
class Cell:
    """One reproducible piece of the study."""

    name: str
    section: str
    run: Callable[[Context], CellResult]
    #: runs only when asked for by name with --only (the nr = 526 vortex pair, 870857 particles)
    opt_in: bool = False
    #: estimated wall seconds of the cell for ``(mode, backend)`` (None: a few seconds)
    estimate: Callable[[str, str], float] | None = None

    def estimated_seconds(self, mode: str, backend: str) -> float:
        """The cell's estimated wall seconds (0 when it gives no estimate)."""
        return 0.0 if self.estimate is None else float(self.estimate(mode, backend))
