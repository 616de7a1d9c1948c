"""``sphref reproduce --backend X`` runs every run of every cell with X: the
backend is an argument from the command line down to each scene run, the
sweep cells' cases included; no module global carries it."""

from __future__ import annotations

from pathlib import Path

import pytest

from sphref import reproduce
from sphref.study import rigid_rotation, runs, spin_down
from sphref.sweep import cases

#: the cells that run no scene (a formula evaluated at t = 0, the spectral reference)
NO_SCENE_RUN = {"constant-velocity", "initial-force", "vortex-pair-viscosity-reading"}


class _Asked(RuntimeError):
    """Raised by the stand-in run: what was asked is all this test needs."""


@pytest.mark.parametrize("backend", ["reference", "numba"])
def test_every_run_of_every_cell_is_asked_for_with_the_chosen_backend(
    backend: str, tmp_path: Path, monkeypatch: pytest.MonkeyPatch
) -> None:
    asked: list[tuple[Path, str]] = []

    def run_scene(scene, params, out_dir, *args, backend, **kwargs):
        asked.append((Path(out_dir), backend))
        raise _Asked("the run's backend was recorded")

    for module in (runs, rigid_rotation, spin_down, cases):
        monkeypatch.setattr(module, "run_scene", run_scene)
    out = tmp_path / "report"
    all_cells = reproduce.default_cells()
    # the spectral reading cell runs no scene and takes seconds: left out here
    cells = [cell for cell in all_cells if cell.name != "vortex-pair-viscosity-reading"]
    with pytest.raises(reproduce.CellsFailed):  # every run "failed": each cell is reported, not cached
        reproduce.reproduce(out, "quick", cells=cells, log=lambda _: None, backend=backend)
    assert asked, "no cell asked for a run"
    assert {b for _, b in asked} == {backend}
    cells_that_ran = {path.relative_to(out / "cells").parts[0] for path, _ in asked}
    expected = {cell.name for cell in cells if not cell.opt_in} - NO_SCENE_RUN
    assert cells_that_ran == expected
    assert {"work-precision", "stability-map"} <= cells_that_ran  # the sweep cells' cases too
