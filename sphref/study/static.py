"""Cells that need no time stepping (SPEC §8 scenes 1 and the start of 2).

- ``constant-velocity``: ``|Pi|`` of every term for a large uniform velocity
  (exactly zero; the paper's §5.2 states it without numbers);
- ``initial-force``: the Table I analogue, the viscous force of a rigid
  rotation at ``t = 0`` on nr = 10, 20, 30 rings, with the readings tested
  that might explain the paper's very fast fall.

Cost: about 5 s on 2 cores together (same in quick and full: nothing to reduce).
Command: ``sphref reproduce --only constant-velocity initial-force --out DIR``.
"""
from __future__ import annotations

from pathlib import Path

from ..reproduce import Cell
from ..scenes import constant_velocity, rigid_rotation

SECTION_CONSTANT = "Constant velocity (SPEC §8.1, the paper's §5.2)"
SECTION_TABLE_I = "Rigid rotation: initial viscous force (Table I)"


def constant_velocity_cell(cell_dir: Path, mode: str) -> dict:
    rows = constant_velocity.constant_velocity_forces()
    return {
        "markdown": constant_velocity.constant_velocity_markdown(rows),
        "rows": [row.__dict__ for row in rows],
    }


def initial_force_cell(cell_dir: Path, mode: str) -> dict:
    rows = rigid_rotation.initial_force_table(out_dir=cell_dir)
    hypotheses = rigid_rotation.initial_force_hypotheses()
    markdown = rigid_rotation.initial_force_markdown(rows, hypotheses)
    markdown += "\n![initial force profile](cells/initial-force/initial_force_profile.png)\n"
    return {"markdown": markdown, "rows": [row.__dict__ for row in rows]}


def cells() -> list[Cell]:
    return [
        Cell("constant-velocity", SECTION_CONSTANT, constant_velocity_cell, estimate_s={"quick": 2, "full": 2}),
        Cell("initial-force", SECTION_TABLE_I, initial_force_cell, estimate_s={"quick": 3, "full": 3}),
    ]
