"""The stability-map cell: where each viscous term fails (docs/sweeps.md).

Runs the built-in ``stability`` sweep's cases in-process
(:mod:`sphref.sweep.plans`; quick: the ``report`` subset, two cuts
through the Lamb–Oseen vortex at dx = 0.2 — start density offset
``delta_rho`` = -0.05, -0.02, 0 and CFL = 0.5, 1, 2 — for the four terms; full:
the quick sweep's three planes) and reports the maps, the counts and the
boundary sentences of :mod:`sphref.sweep.charts`.

Cost: quick, a minute or two on two cores (24 runs of 4761 particles to
t = 3, several stopping early); full: the quick sweep run serially, some ten
minutes. The estimate is the cost model's
(:func:`sphref.study.work_precision.sweep_seconds`); measured times are in
benchmarks/SWEEP_RESULTS.md.
"""

from __future__ import annotations

from ..sweep import charts
from ..sweep import plans as sweep_plans
from ..sweep.cases import machine, run_serially
from .cell import Cell, Context
from .result import CellResult
from .work_precision import SECTION, json_rows, plan, sweep_seconds


def stability_cell(ctx: Context) -> CellResult:
    sweep = sweep_plans.stability(plan(ctx.mode))
    rows = run_serially(sweep, ctx.dir, backend=ctx.backend)
    meta = {"backend": ctx.backend, "machine": machine()}
    _paths, blocks = charts.stability_report(rows, meta, ctx.dir)
    reduced = (
        "two one-dimensional cuts (delta_rho = -0.05, -0.02, 0; CFL = 0.5, 1, 2) at dx = 0.2, "
        "one process; the three planes are `sphref sweep stability --quick`"
        if ctx.mode == "quick"
        else None
    )
    return CellResult(tuple(blocks), reduced=reduced, data={"meta": meta, "rows": json_rows(rows)})


def cells() -> list[Cell]:
    return [
        Cell(
            "stability-map",
            SECTION,
            stability_cell,
            estimate=lambda mode, backend: sweep_seconds(sweep_plans.stability(plan(mode)), backend),
        )
    ]
