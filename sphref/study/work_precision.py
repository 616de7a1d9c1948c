"""The work-precision cell: accuracy against cost for each viscous term (docs/sweeps.md).

Runs the built-in ``work-precision`` sweep's cases in-process
(:mod:`sphref.sweep.plans`; quick: the ``report`` subset, the
Lamb–Oseen vortex at three resolutions to t = 1 for the four terms; full: the quick
sweep of all four flows) and reports the chart, the fitted orders, the CPU
seconds to 1 % error and the sentences of :mod:`sphref.sweep.charts`.

Cost: quick, a few minutes on two cores (12 Lamb–Oseen runs to t = 1, up to
64009 particles; the four dx = 0.1 runs take most of it); full: the quick
sweep run serially, tens of minutes. The estimate is the cost model's
(:func:`sweep_seconds`); measured times are in benchmarks/SWEEP_RESULTS.md.
"""

from __future__ import annotations

import math
from typing import Any

from ..scenes import get
from ..sweep import charts
from ..sweep import plans as sweep_plans
from ..sweep.cases import Sweep, expand, machine, run_serially
from .cell import Cell, Context
from .result import CellResult
from .runs import estimated_seconds

SECTION = "Work precision and stability (sweeps)"


def plan(mode: str) -> str:
    """The sweep mode a cell runs in study ``mode``: quick runs the ``report``
    subset, full the sweep's ``quick`` mode."""
    return "report" if mode == "quick" else "quick"


def sweep_seconds(sweep: Sweep, backend: str) -> float:
    """Estimated wall seconds of every case of ``sweep`` run serially with
    ``backend``: the sum of each case's :func:`sphref.study.runs.estimated_seconds`."""
    return sum(estimated_seconds(get(case.scene), case.params(), backend) for case in expand(sweep))


def json_rows(rows: list[dict[str, Any]]) -> list[dict[str, Any]]:
    """The sweep's rows with every non-finite number as ``None`` (strict JSON)."""
    return [
        {k: None if isinstance(v, float) and not math.isfinite(v) else v for k, v in row.items()}
        for row in rows
    ]


def work_precision_cell(ctx: Context) -> CellResult:
    sweep = sweep_plans.work_precision(plan(ctx.mode))
    rows = run_serially(sweep, ctx.dir, backend=ctx.backend)
    meta = {"backend": ctx.backend, "machine": machine()}
    _paths, blocks = charts.work_precision_report(rows, meta, ctx.dir)
    reduced = (
        "Lamb–Oseen only (square D = 24.8, dx = 0.4, 0.2, 0.1, to t = 1), one process; "
        "the four flows are `sphref sweep work-precision --quick`"
        if ctx.mode == "quick"
        else None
    )
    return CellResult(tuple(blocks), reduced=reduced, data={"meta": meta, "rows": json_rows(rows)})


def cells() -> list[Cell]:
    return [
        Cell(
            "work-precision",
            SECTION,
            work_precision_cell,
            estimate=lambda mode, backend: sweep_seconds(sweep_plans.work_precision(plan(mode)), backend),
        )
    ]
