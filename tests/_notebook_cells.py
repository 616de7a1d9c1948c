"""Run a teaching notebook's first code cells in the test's own process.

The lesson tests (``tests/test_lesson_*.py``) check a notebook's formulas and
helper functions without running its simulations: they execute its code
cells, as jupytext reads them, in one namespace, up to a cell each test
names.
"""

from __future__ import annotations

from pathlib import Path
from typing import Any, Callable

from _extras import need

NOTEBOOKS = Path(__file__).resolve().parents[1] / "notebooks"


def namespace_of(notebook: Path, cell_code: Callable[[str], tuple[str, bool]]) -> dict[str, Any]:
    """The namespace after executing ``notebook``'s code cells in order,
    headless (Matplotlib's Agg backend, every figure closed at the end).
    ``cell_code(source)`` gives for each cell the code to execute (its
    source, a part of it, or ``""``) and whether to stop after it."""
    jupytext = need("jupytext")
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    namespace: dict[str, Any] = {}
    try:
        for cell in jupytext.read(notebook).cells:
            if cell.cell_type != "code":
                continue
            code, last = cell_code(cell.source)
            exec(compile(code, str(notebook), "exec"), namespace)
            if last:
                break
    finally:
        plt.close("all")
    return namespace
