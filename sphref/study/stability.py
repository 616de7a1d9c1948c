"""The stability-map cell: where each viscous term fails (docs/sweeps.md).

Runs the built-in ``stability`` sweep's cases in-process
(:mod:`sphref.study.sweep_plans`; quick: the ``report`` subset, two cuts
through the Lamb–Oseen vortex at dx = 0.2 — start density offset
``delta_rho`` = -0.05, -0.02, 0 and CFL = 0.5, 1, 2 — for the four terms; full:
the quick sweep's three planes) and reports the maps, the counts and the
boundary sentences of :mod:`sphref.study.charts`.

Cost: quick 87 s measured (24 runs of 4761 particles to t = 3, several
stopping early); full: the quick sweep run serially, about 10 minutes.
"""

from __future__ import annotations

from pathlib import Path
from typing import Any

from ..sweep import charts
from ..sweep import plans as sweep_plans
from ..sweep.cases import machine, run_serially
from .cell import Cell
from .runs import figure_markdown, runs_backend
from .work_precision import SECTION


def stability_cell(cell_dir: Path, mode: str) -> dict[str, Any]:
    sweep = sweep_plans.stability("report" if mode == "quick" else "quick")
    rows = run_serially(sweep, cell_dir, backend=runs_backend())  # the study's backend, as its other runs
    meta = {"backend": rows[0].get("backend") if rows else "?", "machine": machine()}
    paths, markdown = charts.stability_report(rows, meta, cell_dir)
    figures = [
        figure_markdown(p, f"stability map: {p.stem.removeprefix('stability-')}", cell_dir) for p in paths
    ]
    reduced = (
        "two one-dimensional cuts (delta_rho = -0.05, -0.02, 0; CFL = 0.5, 1, 2) at dx = 0.2, "
        "one process; the three planes are `sphref sweep stability --quick`"
        if mode == "quick"
        else None
    )
    return {"markdown": markdown + "\n" + "\n\n".join(figures) + "\n", "reduced": reduced, "rows": len(rows)}


def cells() -> list[Cell]:
    return [Cell("stability-map", SECTION, stability_cell, estimate_s={"quick": 90.0, "full": 600.0})]
