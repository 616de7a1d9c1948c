"""The study: every table and figure of the paper as a reproducible cell.

Each module here (one per scene of SPEC §8) exposes ``cells() ->
list[sphref.reproduce.Cell]``; :func:`cells` concatenates them in report
order. ``sphref reproduce`` runs them (see :mod:`sphref.reproduce`).
"""
from __future__ import annotations

import importlib

#: report order: the scenes of SPEC §8
MODULES = ("static", "rigid_rotation", "spin_down", "lamb_oseen", "vortex_pair")


def cells() -> list:
    """All cells of the study, in report order."""
    gathered = []
    for name in MODULES:
        gathered.extend(importlib.import_module(f"{__name__}.{name}").cells())
    return gathered
