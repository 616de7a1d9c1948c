"""The work-precision cell: accuracy against cost for each viscous term (docs/sweeps.md).

Runs the built-in ``work-precision`` sweep's cases in-process
(:mod:`sphref.study.sweep_plans`; quick: the ``report`` subset, the
Lamb–Oseen vortex at three resolutions to t = 1 for the four terms; full: the quick
sweep of all four flows) and reports the chart, the fitted orders, the CPU
seconds to 1 % error and the sentences of :mod:`sphref.study.charts`.

Cost: quick 4.4 minutes measured (12 Lamb–Oseen runs to t = 1, up to 64009
particles and 376 steps; the four dx = 0.1 runs are 70-90 CPU s each); full:
the quick sweep run serially, about 25 minutes.
"""

from __future__ import annotations

from pathlib import Path
from typing import Any

from ..sweep import charts
from ..sweep import plans as sweep_plans
from ..sweep.cases import machine, run_serially
from .cell import Cell
from .runs import figure_markdown, runs_backend

SECTION = "Work precision and stability (sweeps)"


def work_precision_cell(cell_dir: Path, mode: str) -> dict[str, Any]:
    sweep = sweep_plans.work_precision("report" if mode == "quick" else "quick")
    rows = run_serially(sweep, cell_dir, backend=runs_backend())  # the study's backend, as its other runs
    meta = {"backend": rows[0].get("backend") if rows else "?", "machine": machine()}
    paths, markdown = charts.work_precision_report(rows, meta, cell_dir)
    figures = [
        figure_markdown(p, f"work precision: {p.stem.removeprefix('work-precision-')}", cell_dir)
        for p in paths
    ]
    reduced = (
        "Lamb–Oseen only (square D = 24.8, dx = 0.4, 0.2, 0.1, to t = 1), one process; "
        "the four flows are `sphref sweep work-precision --quick`"
        if mode == "quick"
        else None
    )
    return {"markdown": markdown + "\n" + "\n\n".join(figures) + "\n", "reduced": reduced, "rows": len(rows)}


def cells() -> list[Cell]:
    return [
        Cell(
            "work-precision",
            SECTION,
            work_precision_cell,
            estimate_s={"quick": 270.0, "full": 900.0},
        )
    ]
