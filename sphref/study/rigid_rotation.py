"""Rigid-rotation cells: the Tables II–IV analogues, Figs 2, 3 and 5, and
the sensitivity to the viscosity, which the scan does not give.

Each table cell runs (term, nr, wall) combinations with that table's
equation of state (:data:`sphref.scenes.rigid_rotation.EOS_SETTINGS`) to
``t = 4 pi`` and sets max RE (eq. 23) and its radius beside the paper's
where it printed one. ``--quick`` keeps nr = 22 with the fixed wall (fb)
for the three terms; ``--full`` runs every term x nr 22/44/88 x fixed and
moving wall (18 runs per table; nr = 88 takes hours per run).

Cost (2 cores): one nr = 22 run to 4 pi is ~16600 steps, about 40-60 s;
quick: 9 such runs plus three short ones, about 8 minutes.
Command: ``sphref reproduce --only rigid-rotation-table-II --out DIR``.
"""
from __future__ import annotations

import math
import sys
from pathlib import Path

from .. import report
from ..reproduce import Cell
from ..scenes import rigid_rotation

SECTION = "Rigid rotation (Tables II–IV, Figs 2, 3, 5)"
QUICK_TERMS = ("monaghan", "morris", "takeda")
QUICK_RINGS = 22
FULL_RINGS = (22, 44, 88)
WALLS = ("fixed", "moving")
#: viscosities for the sensitivity cell (the default, 0.01, in the middle)
SENSITIVITY_NUS = (0.005, 0.01, 0.02)
#: the sensitivity runs stop after half a turn in --quick
QUICK_SENSITIVITY_END = math.pi
#: extra Params overrides for every run of these cells (the tests shrink runs with it)
OVERRIDES: dict = {}


def _table_cell(table: str):
    def run(cell_dir: Path, mode: str) -> dict:
        if mode == "quick":
            cells = [(term, QUICK_RINGS, "fixed") for term in QUICK_TERMS]
            reduced = (f"Table {table}: nr = {QUICK_RINGS}, fixed wall only (the paper also has "
                       "nr = 44, 88 and moving walls; `--full` runs them)")
        else:
            cells = [(term, rings, wall) for term in QUICK_TERMS for rings in FULL_RINGS for wall in WALLS]
            reduced = None
        results = rigid_rotation.run_table(table, cell_dir, cells=cells, progress=sys.stderr.isatty(),
                                           **OVERRIDES)
        figure = cell_dir / f"rotation_table_{table}.png"
        rigid_rotation.plot_runs(results, figure, title=f"Table {table} setting")
        markdown = (f"### Table {table} analogue\n\n" + rigid_rotation.table_markdown(table, results)
                    + f"\n![v_theta, L and K, Table {table}](cells/{cell_dir.name}/{figure.name})\n"
                    "Continuum values: L = pi/2 = 1.5708, K = pi/4 = 0.7854. Paper (Figs 3 and 5): "
                    "only MCGVT keeps both constant; ours: the last column gives each run's largest "
                    "relative change of L (the rotating wall exerts torques on every term, so even "
                    "MCGVT's L is not exactly constant here).\n")
        return {"markdown": markdown, "reduced": reduced,
                "runs": [result.as_dict() for result in results]}

    return run


def viscosity_sensitivity_cell(cell_dir: Path, mode: str) -> dict:
    end = QUICK_SENSITIVITY_END if mode == "quick" else 4.0 * math.pi
    rows = []
    for nu in SENSITIVITY_NUS:
        for term in ("monaghan", "morris"):
            params = rigid_rotation.Params(**{"viscous_term": term, "n_rings": QUICK_RINGS,
                                              "viscosity": nu, "end_time": end, **OVERRIDES})
            result = rigid_rotation.run(params, cell_dir / f"{term}-nu{nu:g}", progress=sys.stderr.isatty())
            rows.append({"term": term, "nu": nu, "status": result.status,
                         "re": result.max_relative_error, "r": result.max_relative_error_r,
                         "l_drift": rigid_rotation.angular_momentum_drift(result)})
    columns = [report.Column("term", "term"), report.Column("nu", "nu"), report.Column("run", "status"),
               report.Column("max RE at the end", "re"), report.Column("r of max RE", "r"),
               report.Column("max rel. change of L", "l_drift")]
    sentences = []
    for term in ("monaghan", "morris"):
        values = [row["re"] for row in rows if row["term"] == term]
        if len(values) == len(SENSITIVITY_NUS) and all(v is not None and v > 0 for v in values):
            exponent = math.log(values[-1] / values[0]) / math.log(SENSITIVITY_NUS[-1] / SENSITIVITY_NUS[0])
            sentences.append(
                f"{term}: max RE {report.format_number(values[0])} to {report.format_number(values[-1])} "
                f"over nu = {SENSITIVITY_NUS[0]:g}..{SENSITIVITY_NUS[-1]:g}, i.e. RE ~ nu^{exponent:.2f}.")
        else:
            sentences.append(f"{term}: some runs stopped early or gave no error (see the table).")
    markdown = (
        "### Sensitivity to the viscosity (not in the scan)\n\n"
        f"Default nu = {rigid_rotation.DEFAULT_NU:g}; nr = {QUICK_RINGS}, Table II setting (Tait, "
        f"delta_rho = 0.02), fixed wall, to t = {end:.4g}.\n\n"
        + report.markdown_table(columns, rows)
        + "\nFor an exact rigid rotation every viscous stress vanishes, so nu can only scale the "
        "spurious viscous force (zero for MCGVT, whose error is then the pressure and layout error "
        "alone). Measured: " + " ".join(sentences) + "\n"
    )
    reduced = ("viscosity sensitivity runs stop at t = pi instead of 4 pi" if mode == "quick" else None)
    return {"markdown": markdown, "reduced": reduced, "rows": rows}


def cells() -> list[Cell]:
    return [
        Cell("rigid-rotation-table-II", SECTION, _table_cell("II"), estimate_s={"quick": 150, "full": 4 * 3600}),
        Cell("rigid-rotation-table-III", SECTION, _table_cell("III"), estimate_s={"quick": 150, "full": 4 * 3600}),
        Cell("rigid-rotation-table-IV", SECTION, _table_cell("IV"), estimate_s={"quick": 150, "full": 3 * 3600}),
        Cell("rigid-rotation-viscosity", SECTION, viscosity_sensitivity_cell,
             estimate_s={"quick": 60, "full": 400}),
    ]
