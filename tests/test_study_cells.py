"""The rigid-rotation, spin-down and static study cells run end to end at a
tiny size and put the paper's numbers beside ours in their markdown."""

from __future__ import annotations

import json
from pathlib import Path

import pytest

from sphref import reproduce
from sphref.study import render, static
from sphref.study import rigid_rotation as rigid_cells
from sphref.study import spin_down as spin_cells
from sphref.study.cell import Context


@pytest.fixture
def tiny(monkeypatch):
    # nr = 6 rings and a few dozen steps: the cells' plumbing, not their physics
    monkeypatch.setattr(rigid_cells, "QUICK_RINGS", 6)
    monkeypatch.setattr(rigid_cells, "QUICK_SENSITIVITY_END", 0.05)
    monkeypatch.setattr(rigid_cells, "FIGS_RINGS", {"quick": (6,), "full": (6, 8)})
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
    constant = results["constant-velocity"].result
    # a uniform velocity has v_ab = 0.0 exactly in floating point: every |Pi| is 0
    assert all(row["max_abs"] == 0.0 for row in constant.data["rows"])
    assert [v.verdict for v in constant.verdicts()] == ["agrees"]
    markdown = render.cell_markdown("initial-force", results["initial-force"].result)
    assert "0.366" in markdown and "0.671" in markdown  # the paper's Table I beside ours
    assert (tmp_path / "cells" / "initial-force" / "initial_force_profile.png").exists()
    assert (tmp_path / "cells" / "initial-force" / "initial_force_profile.json").exists()
    report = (tmp_path / "REPORT.md").read_text()
    assert (
        "(its data: [initial_force_profile.json](cells/initial-force/initial_force_profile.json))" in report
    )


def _backends_of_runs(folder: Path) -> set[str]:
    """The backend each run below ``folder`` recorded in its config.json."""
    return {json.loads(config.read_text())["backend"] for config in folder.rglob("config.json")}


def test_rigid_rotation_table_cell_runs_and_cites_the_paper(tmp_path: Path, tiny) -> None:
    cell = next(c for c in rigid_cells.cells() if c.name == "rigid-rotation-table-II")
    # the cell's runs take the context's backend (reference: not the library's default)
    result = cell.run(Context(tmp_path, "quick", "reference"))
    runs = result.data["runs"]
    assert len(runs) == 3 and {run["model"] for run in runs} == {"monaghan", "morris", "takeda"}
    assert all(run["n_rings"] == 6 and run["boundary_kind"] == "fixed" for run in runs)
    assert _backends_of_runs(tmp_path) == {"reference"}
    assert result.reduced is not None and "fixed wall only" in result.reduced
    # the table has the paper's column beside ours (nr = 6 has no printed value: shown as —)
    text = render.cell_markdown(cell.name, result)
    assert text.startswith("### Table II analogue\n") and "max RE (paper)" in text and "—" in text
    assert "#### L(0): which reading of the ring layout gives the paper's level" in text
    (image,) = result.figures()
    assert image.image == "rotation_table_II.png" and image.caption == "v_theta, L and K, Table II"
    assert f"![v_theta, L and K, Table II](cells/{cell.name}/rotation_table_II.png)" in text
    assert (tmp_path / image.image).exists()
    saved = json.loads((tmp_path / image.data).read_text())
    assert [run["label"].split(",")[0] for run in saved["data"]["runs"]] == [
        "MCGVT nr=6 fb",
        "MVT nr=6 fb",
        "TVT nr=6 fb",
    ]
    # Fig. 3's level of L, judged on the two layout readings at nr = 44
    assert [v.claim.split(", ")[-1] for v in result.verdicts()][-2:] == [
        "the default reading",
        "the centre-is-ring reading",
    ]


def test_rigid_rotation_viscosity_cell_measures_each_nu(tmp_path: Path, tiny) -> None:
    result = rigid_cells.viscosity_sensitivity_cell(Context(tmp_path, "quick", "reference"))
    assert [row["nu"] for row in result.data["rows"]] == [
        nu for nu in rigid_cells.SENSITIVITY_NUS for _ in ("monaghan", "morris")
    ]
    assert _backends_of_runs(tmp_path) == {"reference"}
    assert result.verdicts() == [] and result.reduced is not None
    text = render.cell_markdown("rigid-rotation-viscosity", result)
    assert "Measured:" in text and "| term | nu (m^2/s) | run |" in text
    assert (tmp_path / "morris-nu0.01" / "rotation.json").exists()  # each run's figure has its data


def test_rigid_rotation_figs_cell_runs_without_wall_viscosity(tmp_path: Path, tiny) -> None:
    cell = next(c for c in rigid_cells.cells() if c.name == "rigid-rotation-figs-3-5")
    result = cell.run(Context(tmp_path, "quick", "reference"))
    runs = result.data["runs"]
    assert [run["model"] for run in runs] == ["monaghan", "morris", "takeda"]
    assert all(run["wall_viscosity"] == "off" and run["n_rings"] == 6 for run in runs)
    configs = [json.loads(c.read_text()) for c in sorted(tmp_path.rglob("config.json"))]
    assert len(configs) == 3 and {c["wall_viscosity"] for c in configs} == {"off"}
    assert _backends_of_runs(tmp_path) == {"reference"}
    text = render.cell_markdown(cell.name, result)
    assert text.startswith("### Figs 3 and 5 analogue: L(t) and K(t) without wall viscosity\n")
    assert "| term | nr | bc | wall viscosity |" in text and "| MCGVT | 6 | fb | off |" in text
    assert "the pressure force is the only reaction coming from the boundary" in text  # the quote
    assert [v.claim.split(" (")[0] for v in result.verdicts()] == ["Fig. 3", "Fig. 5"]
    (image,) = result.figures()
    assert image.image == "rotation_figs_3_5.png" and (tmp_path / image.image).exists()
    saved = json.loads((tmp_path / image.data).read_text())
    assert all("no wall viscosity" in run["label"] for run in saved["data"]["runs"])
    assert result.reduced is not None and "nr = 6 only" in result.reduced


def test_the_figs_cell_estimate_is_the_cost_model_of_its_runs() -> None:
    from sphref.scenes import rigid_rotation as scene_module
    from sphref.study.runs import estimated_seconds

    cell = next(c for c in rigid_cells.cells() if c.name == "rigid-rotation-figs-3-5")
    scene = scene_module.RigidRotation()
    for mode in ("quick", "full"):
        expected = sum(estimated_seconds(scene, p, "numpy") for p in rigid_cells.figs_runs(mode))
        assert cell.estimated_seconds(mode, "numpy") == pytest.approx(expected)
    assert cell.estimated_seconds("full", "numpy") > 2 * cell.estimated_seconds("quick", "numpy")


def test_spin_down_cells_run_and_vary_the_unknowns(tmp_path: Path, tiny) -> None:
    profiles = spin_cells.profiles_cell(Context(tmp_path / "profiles", "quick", "reference"))
    assert len(profiles.data["runs"]) == 3
    (image,) = profiles.figures()
    assert image.image == "spin_down_profiles.png" and image.caption == "spin-down profiles"
    assert (tmp_path / "profiles" / "spin_down_profiles.png").exists()
    saved = json.loads((tmp_path / "profiles" / image.data).read_text())
    assert set(saved["data"]) == {"monaghan nr=6", "morris nr=6", "takeda nr=6"}
    # nr = 6 only: Fig. 6's two claims, no trend with nr
    assert [v.claim.split(":")[0] for v in profiles.verdicts()] == ["Fig. 6 (nr = 6)", "Fig. 6 (nr = 6)"]
    unknowns = spin_cells.unknowns_cell(Context(tmp_path / "unknowns", "quick", "reference"))
    varied = [(row["varied"], row["nu"], row["t0"]) for row in unknowns.data["rows"]]
    assert ("t0", spin_cells.spin_down.DEFAULT_NU, 0.05) in varied
    assert ("nu", 0.02, spin_cells.spin_down.DEFAULT_START_TIME) in varied
    assert "varying nu" in render.cell_markdown("spin-down-unknowns", unknowns)
    assert _backends_of_runs(tmp_path) == {"reference"}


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

    from sphref.study import work_precision
    from sphref.study.cell import Context

    (made,) = importlib.import_module(f"sphref.study.{cell}").cells()
    asked: list[tuple[str, object]] = []

    def run_serially(sweep, out, *, backend):
        asked.append((backend, out))
        raise RuntimeError("stop: the backend was asked for")

    monkeypatch.setattr(work_precision, "run_serially", run_serially)  # both sweep cells run through it
    for backend in ("reference", "numpy"):
        with pytest.raises(RuntimeError, match="stop"):
            made.run(Context(tmp_path, "quick", backend))
    assert asked == [("reference", tmp_path), ("numpy", tmp_path)]
