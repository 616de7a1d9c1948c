"""Cells that need no time stepping (docs/scenes.md#constant-velocity and the
start of #rigid-rotation).

- ``constant-velocity``: ``|Pi|`` of every term for a large uniform velocity
  (exactly zero; the paper's §5.2 states it without numbers), measured by
  :func:`sphref.scenes.constant_velocity.constant_velocity_forces` and set
  in the report by :func:`constant_velocity_blocks`;
- ``initial-force``: the Table I analogue (:mod:`sphref.study.initial_force`),
  the viscous force of a rigid rotation at ``t = 0`` on nr = 10, 20, 30
  rings, with the readings tested that might explain the paper's very fast fall.

Cost: seconds together (same in quick and full: nothing to reduce).
Command: ``sphref reproduce --only constant-velocity initial-force --out DIR``.
"""

from __future__ import annotations

import math
from collections.abc import Sequence
from dataclasses import asdict

from ..scenes import constant_velocity
from ..scenes.constant_velocity import ConstantVelocityRow
from . import initial_force, tables, verdicts
from .cell import Cell, Context
from .result import Block, CellResult, Table, Verdicts, figure

SECTION_CONSTANT = "Constant velocity (the paper's §5.2)"
SECTION_TABLE_I = "Rigid rotation: initial viscous force (Table I)"


def constant_velocity_blocks(rows: Sequence[ConstantVelocityRow]) -> list[Block]:
    """Report blocks: the table and its verdict (the paper has no numbers, only
    the statement that every term vanishes)."""
    columns = [
        tables.Column("layout", "layout"),
        tables.Column("term", "model"),
        tables.Column("particles", "n_particles"),
        tables.Column("max |Pi|", "max_abs", units="m/s^2"),
        tables.Column("max |Pi| / (mu |U| / (rho h^2))", "max_relative"),
        tables.Column("paper", "paper"),
    ]
    return [
        Table(tuple(columns), tuple({**asdict(r), "paper": "0 (stated)"} for r in rows)),
        Verdicts(tuple(constant_velocity_verdicts([r.max_relative for r in rows]))),
    ]


def constant_velocity_verdicts(max_relative: Sequence[float]) -> list[verdicts.Verdict]:
    """The paper's §5.2 (no numbers): every term vanishes for a uniform velocity."""
    worst = max(max_relative, default=0.0)
    return [
        verdicts.effect(
            "§5.2: every viscous term vanishes for a uniform velocity",
            present=worst <= verdicts.ROUNDOFF,
            expected=True,
            evidence=f"largest max |Pi| / (mu |U| / (rho h^2)) over the layouts and terms: "
            f"{tables.format_number(worst)} (zero below {verdicts.ROUNDOFF:g}; each term is built on "
            "v_a - v_b, exactly 0.0 in floating point)",
        )
    ]


def table_i_verdicts(
    rows: Sequence[tuple[int, str, float, float | None]], falls: dict[str, tuple[float, float]]
) -> list[verdicts.Verdict]:
    """Table I: ``rows`` of ``(nr, model, our max, paper)`` and ``falls`` of
    ``model -> (our decades per ten rings, the paper's)``."""
    found = []
    zero = [value for _, model, value, _ in rows if model in ("monaghan", "cleary")]
    if zero:
        found.append(
            verdicts.effect(
                "§5.3: MCGVT and Cleary give no viscous force for a rigid rotation",
                present=max(zero) <= verdicts.ROUNDOFF,
                expected=True,
                evidence=f"largest interior value {tables.format_number(max(zero))} (zero below "
                f"{verdicts.ROUNDOFF:g})",
            )
        )
    printed = [(f"{model} nr={n}", value, ref) for n, model, value, ref in rows if ref is not None]
    if printed:
        found.append(verdicts.printed_values("Table I: the initial force of MVT and TVT as printed", printed))
    for model, (ours, theirs) in sorted(falls.items()):
        found.append(
            verdicts.effect(
                f"Table I: the {model} force falls by about {theirs:.1f} decades per ten rings",
                present=math.isfinite(ours) and ours * verdicts.FACTOR >= theirs,
                expected=True,
                evidence=f"ours falls by {ours:.2f} decades per ten rings (nr = 10 to 30) against the "
                f"paper's {theirs:.2f}; the fall is reproduced when ours is within a factor "
                f"{verdicts.FACTOR:g} of it",
            )
        )
    return found


def constant_velocity_cell(ctx: Context) -> CellResult:
    rows = constant_velocity.constant_velocity_forces()
    return CellResult(tuple(constant_velocity_blocks(rows)), data={"rows": [asdict(row) for row in rows]})


def initial_force_cell(ctx: Context) -> CellResult:
    rows = initial_force.initial_force_table(out_dir=ctx.dir)
    hypotheses = initial_force.initial_force_hypotheses()
    baseline = next(h for h in hypotheses if h.name == "rings")
    falls = {
        model: (baseline.decades_per_ten_rings(model), initial_force.paper_decades_per_ten_rings(model))
        for model in ("morris", "takeda")
    }
    image = ctx.dir / "initial_force_profile.png"
    blocks = [
        *initial_force.initial_force_blocks(rows, hypotheses),
        Verdicts(
            tuple(table_i_verdicts([(r.n_rings, r.model, r.max, r.paper) for r in rows], falls)),
            investigated="docs/investigations.md#table-i",
        ),
        figure(image, "initial force profile", image.with_suffix(".json"), cell_dir=ctx.dir),
    ]
    return CellResult(tuple(blocks), data={"rows": [asdict(row) for row in rows]})


def cells() -> list[Cell]:
    return [
        Cell("constant-velocity", SECTION_CONSTANT, constant_velocity_cell),
        Cell("initial-force", SECTION_TABLE_I, initial_force_cell),
    ]
