"""The rigid-rotation, spin-down and static study cells run end to end at a
tiny size and put the paper's numbers beside ours in their markdown."""

from __future__ import annotations

from pathlib import Path

import pytest

from sphref import reproduce
from sphref.study import rigid_rotation as rigid_cells
from sphref.study import spin_down as spin_cells
from sphref.study import static


@pytest.fixture
def tiny(monkeypatch):
    # nr = 6 rings and a few dozen steps: the cells' plumbing, not their physics
    monkeypatch.setattr(rigid_cells, "QUICK_RINGS", 6)
    monkeypatch.setattr(rigid_cells, "QUICK_SENSITIVITY_END", 0.05)
    monkeypatch.setattr(
        rigid_cells, "OVERRIDES", {"end_time": 0.05, "output_interval": 0.025, "snapshot_interval": 0.05}
    )
    monkeypatch.setattr(spin_cells, "RINGS", {"quick": (6,), "full": (6, 8)})
    monkeypatch.setattr(spin_cells, "UNKNOWNS_RINGS", 6)
    monkeypatch.setattr(
        spin_cells, "OVERRIDES", {"end_time": 0.3, "output_interval": 0.05, "snapshot_interval": 0.1}
    )


def test_static_cells_report_exact_zeros_and_table_i(tmp_path: Path) -> None:
    cells = static.cells()
    results = reproduce.reproduce(tmp_path, "quick", cells=cells, log=lambda _: None)
    constant = results["constant-velocity"]
    # a uniform velocity has v_ab = 0.0 exactly in floating point: every |Pi| is 0
    assert all(row["max_abs"] == 0.0 for row in constant["rows"])
    markdown = results["initial-force"]["markdown"]
    assert "0.366" in markdown and "0.671" in markdown  # the paper's Table I beside ours
    assert (tmp_path / "cells" / "initial-force" / "initial_force_profile.png").exists()


def test_rigid_rotation_table_cell_runs_and_cites_the_paper(tmp_path: Path, tiny) -> None:
    cell = next(c for c in rigid_cells.cells() if c.name == "rigid-rotation-table-II")
    result = cell.run(tmp_path, "quick")
    assert len(result["runs"]) == 3 and {run["model"] for run in result["runs"]} == {
        "monaghan",
        "morris",
        "takeda",
    }
    assert all(run["n_rings"] == 6 and run["boundary_kind"] == "fixed" for run in result["runs"])
    assert "fixed wall only" in result["reduced"]
    # the table has the paper's column beside ours (nr = 6 has no printed value: shown as —)
    assert "max RE (paper)" in result["markdown"] and "—" in result["markdown"]
    assert (tmp_path / "rotation_table_II.png").exists()


def test_rigid_rotation_viscosity_cell_measures_each_nu(tmp_path: Path, tiny) -> None:
    result = rigid_cells.viscosity_sensitivity_cell(tmp_path, "quick")
    assert [row["nu"] for row in result["rows"]] == [
        nu for nu in rigid_cells.SENSITIVITY_NUS for _ in ("monaghan", "morris")
    ]
    assert "Measured:" in result["markdown"]


def test_spin_down_cells_run_and_vary_the_unknowns(tmp_path: Path, tiny) -> None:
    profiles = spin_cells.profiles_cell(tmp_path / "profiles", "quick")
    assert len(profiles["runs"]) == 3
    assert (tmp_path / "profiles" / "spin_down_profiles.png").exists()
    unknowns = spin_cells.unknowns_cell(tmp_path / "unknowns", "quick")
    varied = [(row["varied"], row["nu"], row["t0"]) for row in unknowns["rows"]]
    assert ("t0", spin_cells.spin_down.DEFAULT_NU, 0.05) in varied
    assert ("nu", 0.02, spin_cells.spin_down.DEFAULT_START_TIME) in varied
    assert "varying nu" in unknowns["markdown"]


def test_unfinished_runs_sentence_names_each_failed_run_and_is_empty_otherwise():
    from sphref.study import tables

    rows = [{"term": "morris", "status": "ok"}, {"term": "takeda", "status": "blow-up: density"}]
    assert tables.unfinished_runs_sentence(rows, lambda r: str(r["term"])) == (
        "1 run(s) did not finish: takeda: blow-up: density."
    )
    assert tables.unfinished_runs_sentence(rows[:1], lambda r: str(r["term"])) == ""


@pytest.mark.parametrize("cell", ["work_precision", "stability"])
def test_the_sweep_cells_run_with_the_studys_backend(cell, monkeypatch, tmp_path: Path) -> None:
    """``sphref reproduce --backend X`` runs every run with X: the sweep cells
    hand their context's backend to their cases (their ``config.json`` then says X)."""
    import importlib

    from sphref.study.cell import Context

    module = importlib.import_module(f"sphref.study.{cell}")
    asked: list[tuple[str, object]] = []

    def run_serially(sweep, out, *, backend):
        asked.append((backend, out))
        raise RuntimeError("stop: the backend was asked for")

    monkeypatch.setattr(module, "run_serially", run_serially)
    function = getattr(module, f"{cell}_cell")
    for backend in ("reference", "numpy"):
        with pytest.raises(RuntimeError, match="stop"):
            function(Context(tmp_path, "quick", backend))
    assert asked == [("reference", tmp_path), ("numpy", tmp_path)]
