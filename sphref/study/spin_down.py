"""Spin-down cells: the radial profile at t = 1.14 against Batchelor's series
for each term (Figs 6–7) and its change with nr, and the sensitivity to the
two parameters the scan does not give (nu and the start time t0).

Cost (2 cores): nr = 22 to t = 1.14 is about 1400 steps, ~25 s per run;
quick: profiles at nr = 22 and 44 for three terms and seven sensitivity
runs (Morris), about 3 minutes; full adds nr = 88 and every term in the
sensitivity.
Command: ``sphref reproduce --only spin-down-profiles --out DIR``.
"""
from __future__ import annotations

import sys
from pathlib import Path

from .. import report
from ..reproduce import Cell
from ..scenes import spin_down

SECTION = "Vortex spin-down (Figs 6–7)"
TERMS = ("monaghan", "morris", "takeda")
#: rings of the profile comparison per mode, and of the sensitivity runs
RINGS = {"quick": (22, 44), "full": (22, 44, 88)}
UNKNOWNS_RINGS = 22
#: extra Params overrides for every run of these cells (the tests shrink runs with it)
OVERRIDES: dict = {}


def profiles_cell(cell_dir: Path, mode: str) -> dict:
    rings = RINGS[mode]
    results = spin_down.run_comparison(cell_dir, models=TERMS, n_rings=rings, progress=sys.stderr.isatty(),
                                       **OVERRIDES)
    markdown = (spin_down.comparison_markdown(results)
                + f"\n![spin-down profiles](cells/{cell_dir.name}/spin_down_profiles.png)\n")
    reduced = "spin-down profiles at nr = 22 and 44 (full adds 88)" if mode == "quick" else None
    return {"markdown": markdown, "reduced": reduced,
            "runs": [result.as_dict() for result in results]}


def unknowns_cell(cell_dir: Path, mode: str) -> dict:
    terms = ("morris",) if mode == "quick" else TERMS
    rows = []
    for term in terms:
        for label, overrides in (
            ("nu", {"viscosity": 0.02}), ("nu", {"viscosity": spin_down.DEFAULT_NU}),
            ("nu", {"viscosity": 0.1}),
            ("t0", {"start_time": 0.05}), ("t0", {"start_time": 0.2}),
            ("wall", {"wall_offset": 0.0}), ("wall", {"wall_offset": 1.0}),
        ):
            name = "-".join(f"{k}{v:g}" for k, v in overrides.items())
            params = spin_down.Params(**{"viscous_term": term, "n_rings": UNKNOWNS_RINGS,
                                         **overrides, **OVERRIDES})
            result = spin_down.run(params, cell_dir / f"{term}-{name}", progress=sys.stderr.isatty())
            rows.append({"term": term, "varied": label, "nu": params.viscosity,
                         "t0": params.start_time, "wall": params.wall_offset, "status": result.run.status,
                         "rms": result.rms_error, "max": result.max_error})
    columns = [report.Column("term", "term"), report.Column("varied", "varied"),
               report.Column("nu", "nu"), report.Column("t0", "t0"),
               report.Column("wall offset / dr", "wall"), report.Column("run", "status"),
               report.Column("RMS error / (Omega R)", "rms"), report.Column("max error", "max")]
    markdown = (
        "### Sensitivity to the unknowns (nu, t0, where the wall is)\n\n"
        f"Defaults: nu = {spin_down.DEFAULT_NU:g} (the wall layer sqrt(nu t) = 0.24 at t = 1.14 spans "
        f"5 ring spacings at nr = 22, so the particles resolve it), t0 = {spin_down.DEFAULT_START_TIME:g} "
        "(the exact start's wall layer is then about one smoothing length thick), no-slip wall half a "
        "spacing beyond the last fluid ring (each boundary particle stands for the area from half a "
        "spacing inside it). nr = 22, t = 1.14.\n\n"
        + report.markdown_table(columns, rows)
        + "\n" + _spread_sentence(rows) + "\n"
    )
    reduced = "unknowns: Morris only (full: all three terms)" if mode == "quick" else None
    return {"markdown": markdown, "reduced": reduced, "rows": rows}


def _spread_sentence(rows: list[dict]) -> str:
    """How far the RMS error moves when each unknown is varied, per term (from the rows)."""
    parts = []
    for term in dict.fromkeys(row["term"] for row in rows):
        mine = [row for row in rows if row["term"] == term]
        default_row = [row["rms"] for row in mine if row["varied"] == "nu"
                       and row["nu"] == spin_down.DEFAULT_NU and row["rms"] is not None]
        for varied in ("nu", "t0", "wall"):
            values = [row["rms"] for row in mine if row["varied"] == varied and row["rms"] is not None]
            if varied != "nu":  # the run with every default is the default-nu row
                values += default_row
            if values:
                parts.append(f"{term}, varying {varied}: RMS error {report.format_number(min(values))} "
                             f"to {report.format_number(max(values))}")
    return ("Measured: " + "; ".join(parts) + ".") if parts else "Every sensitivity run stopped early."


def cells() -> list[Cell]:
    return [
        Cell("spin-down-profiles", SECTION, profiles_cell, estimate_s={"quick": 75, "full": 3 * 3600}),
        Cell("spin-down-unknowns", SECTION, unknowns_cell, estimate_s={"quick": 120, "full": 400}),
    ]
