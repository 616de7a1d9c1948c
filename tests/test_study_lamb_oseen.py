"""Lamb–Oseen study cells in a tiny test mode (their results as data, the
figures' data beside the PNGs, the runs on the cell's backend, the report
rendered from hand-made rows), and the issue's accuracy check: max speed
within 2 % of exact for all three terms at the smallest case.

Cost: about 20 s. Command: ``python -m pytest tests/test_study_lamb_oseen.py``.
"""

from __future__ import annotations

import dataclasses
import json

import numpy as np
import pytest

from analytic import lamb_oseen as exact
from sphref.output import RunRecord
from sphref.scenes import lamb_oseen
from sphref.study import lamb_oseen as study
from sphref.study import render
from sphref.study.cell import Context
from sphref.study.result import CellResult, Figure, Table, Verdicts


@pytest.mark.parametrize("term", study.TERMS)
def test_smallest_case_max_speed_within_two_percent_of_exact(tmp_path, term):
    # "Smallest case": Table V case 1 (circle D = 12.4, dx = 0.2, 3509
    # particles, the cheapest and coarsest of the matrix) to t = 1 (about 150
    # steps). Tolerance 2 % (the issue's): the particle maximum under-samples
    # the continuous one by 0.36 % at t = 0 (no ring sits exactly at r = 1.12),
    # and the measured errors to t = 1 are 0.5-0.9 %, rising to 1.3-2.3 % by
    # t = 10 (the boundary and sound waves); a sign or factor error in a
    # viscous term moves the decay by tens of per cent (the exact decay by
    # t = 1 is 6 %).
    params = lamb_oseen.Params(
        domain="circle", domain_size=12.4, dx=0.2, viscous_term=term, end_time=1.0, snapshot_interval=1.0
    )
    out = study.run_case(lamb_oseen.LambOseen(), params, tmp_path / term, backend="numpy")
    assert out.ok, out.status
    assert out.n_particles == 3509
    t = out.series["t"]
    assert t[-1] == pytest.approx(1.0)
    expected = exact.max_speed(t, q=0.5, r0=1.0, nu=0.1)[0]
    np.testing.assert_allclose(out.series["max_speed"], expected, rtol=0.02)
    assert expected[0] / expected[-1] - 1 > 0.05  # the decay tested is not negligible


def _tiny_plans(monkeypatch, end_time=0.1, terms=study.TERMS):
    case1 = next(c for c in study.paper.TABLE_V if c.case_id == 1)
    monkeypatch.setattr(
        study, "table_v_plan", lambda mode: [study.CaseRun(case1, term, end_time) for term in terms]
    )
    monkeypatch.setattr(
        study, "reynolds_plan", lambda mode: [(10.0, 12.4, 0.2, 0.1), (1000.0, 12.4, 0.2, 0.1)]
    )


def test_table_v_cell_in_test_mode_holds_the_papers_numbers(tmp_path, monkeypatch):
    _tiny_plans(monkeypatch)
    cell_dir = tmp_path / "cells" / "lamb-oseen-table-v"
    cell_dir.mkdir(parents=True)
    result = study.table_v_cell(Context(cell_dir, "quick", "numpy"))
    assert isinstance(result, CellResult)
    text = render.cell_markdown("lamb-oseen-table-v", result)
    assert "| 3509 | 3509 |" in text  # our count beside the paper's (Table V case 1)
    assert "**Verdict: agrees** — Table V: the particle count of each case" in text
    assert "D = 12.4 too small" in text  # the paper's claim, quoted
    for term in ("MVT", "MCGVT", "TVT"):
        assert term in text
    assert (cell_dir / "lamb_oseen_max_speed.png").stat().st_size > 0
    assert "](cells/lamb-oseen-table-v/lamb_oseen_max_speed.png)" in text
    assert [f.image for f in result.figures()] == ["lamb_oseen_max_speed.png", "lamb_oseen_domain_size.png"]
    # each figure's data beside its PNG: the curves it was drawn from
    speed = json.loads((cell_dir / "lamb_oseen_max_speed.json").read_text())
    assert speed["figure"] == "lamb_oseen_max_speed.png" and "[m/s]" in speed["description"]
    assert set(speed["data"]["case 1"]) == {"exact", *study.TERMS}
    morris = speed["data"]["case 1"]["morris"]
    record = RunRecord.load(cell_dir / "case1-circle-D12.4-dx0.2-morris")
    assert morris["max_speed"] == record.series["max_speed"].tolist()
    assert len(morris["t"]) == len(morris["error_percent"]) and morris["t"][-1] == pytest.approx(0.1)
    domain = json.loads((cell_dir / "lamb_oseen_domain_size.json").read_text())
    assert domain["data"]["morris"]["D = 12.4"]["error_percent"] == pytest.approx(morris["error_percent"])
    assert result.reduced == study.TABLE_V_REDUCED
    assert all(row["status"] == "ok" for row in result.data["rows"])
    # rerunning reuses the finished runs (no new steps): same rows
    again = study.table_v_cell(Context(cell_dir, "quick", "numpy"))
    assert again.data["rows"] == result.data["rows"]
    assert study.table_v_cell(Context(cell_dir, "full", "numpy")).reduced is None


def test_reynolds_cell_in_test_mode_runs_on_the_cells_backend(tmp_path, monkeypatch):
    _tiny_plans(monkeypatch)
    cell_dir = tmp_path / "cells" / "lamb-oseen-reynolds"
    cell_dir.mkdir(parents=True)
    result = study.reynolds_cell(Context(cell_dir, "quick", "reference"))
    rows = result.data["rows"]
    assert [r["re"] for r in rows] == [10.0, 1000.0]
    assert rows[1]["nu"] == pytest.approx(0.001)  # Re = 2 q r0^2 / nu
    assert all(r["binding"] == "sound" for r in rows)
    assert "Re = 100, 1000, 10000" in render.cell_markdown("lamb-oseen-reynolds", result)  # the claim, quoted
    for r in rows:
        assert abs(r["err"]) < 2.0
    # every run of the cell on ctx.backend (not the library's default, numpy)
    for re in ("10", "1000"):
        assert RunRecord.load(cell_dir / f"re{re}").config["backend"] == "reference"
    assert result.reduced and "dx = 0.2" in result.reduced


def test_a_run_that_blows_up_is_a_row_not_a_crash(tmp_path, monkeypatch):
    _tiny_plans(monkeypatch, end_time=0.05, terms=("morris", "takeda"))
    original = study._case_params

    def fragile(run):
        params = original(run)
        # a kinetic energy allowed to grow to 1e-9 of its start is exceeded at the first step: a
        # blow-up (a density band of 1e-9 is refused before the run: the balanced start lies outside it)
        return dataclasses.replace(params, kinetic_energy_growth=1e-9) if run.term == "takeda" else params

    monkeypatch.setattr(study, "_case_params", fragile)
    cell_dir = tmp_path / "cells" / "lamb-oseen-table-v"
    cell_dir.mkdir(parents=True)
    result = study.table_v_cell(Context(cell_dir, "quick", "numpy"))
    statuses = {row["term"]: row["status"] for row in result.data["rows"]}
    assert statuses["morris (MVT)"] == "ok"
    assert statuses["takeda (TVT)"].startswith("blow-up at t=")
    assert "1 run(s) did not finish" in render.cell_markdown("lamb-oseen-table-v", result)


def _hand_made_row(term: str, err_max: float, n: int = 13038) -> dict[str, object]:
    return {
        "case": 4,
        "domain": "circle",
        "D": 24.8,
        "dx": 0.2,
        "term": f"{term} ({study.paper.PAPER_NAMES[term]})",
        "n": n,
        "n_paper": 13038,
        "seconds": 12.0,
        "status": "ok",
        "err_1": 0.5,
        "err_5": 1.0,
        "err_10": 1.5,
        "err_max": err_max,
        "end_t": 10.0,
    }


def test_table_v_and_domain_blocks_render_the_table_and_the_verdicts():
    rows = [_hand_made_row("morris", 1.25), _hand_made_row("monaghan", 1.5, n=13000)]
    curves = {
        (4, "circle", 24.8, 0.2, "morris"): ([0.0, 5.0, 10.0], [0.0, 0.5, 0.5]),
        (4, "circle", 24.8, 0.2, "monaghan"): ([0.0, 5.0, 10.0], [0.0, 0.6, 0.6]),
    }
    blocks = study.table_v_blocks(rows, curves, lamb_oseen.Params(), Figure("a.png", "max speed", "a.json"))
    assert [type(b).__name__ for b in blocks] == ["Heading", "Text", "Table", "Text", "Verdicts", "Figure"]
    text = render.cell_markdown("lamb-oseen-table-v", CellResult(tuple(blocks)))
    assert (
        "| case | domain | D (m) | dx (m) | term | particles (ours) | particles (paper) | err t=1 (%) | "
        "err t=5 (%) | err t=10 (%) | max abs err (%) | reached t (s) | run (s) | status |"
    ) in text
    assert (
        "| 4 | circle | 24.8 | 0.2 | morris (MVT) | 13038 | 13038 | 0.5 | 1 | 1.5 | 1.2 | 10 | 12 | ok |"
        in text
    )
    assert (
        "**Verdict: differs** — Table V: the particle count of each case — 1 of 2 runs have exactly the "
        "paper's count; differ: case 4 13000 vs 13038."
    ) in text
    assert (
        "**Verdict: agrees** — Figs 8–10: every term's max speed converges on the exact curve (D >= 24.8) — "
        "largest |error| of the max speed over 0 <= t <= 10: case 4 morris 1.25 %, case 4 monaghan 1.50 %, "
        "every one within 2 %."
    ) in text
    assert "**Verdict: agrees** — Figs 8–10: all three terms give the same curve — " in text
    assert (
        "Error range over 0 < t <= 10, in per cent: case 4 monaghan +0.60 to +0.60; case 4 morris +0.50"
        in text
    )
    domain = study.domain_size_blocks(
        [{"D": 12.4, "term": "morris", "err_10": 3.0, "distance": 2.5}],
        {
            (1, "circle", 12.4, 0.2, "morris"): ([0.0, 10.0], [0.0, 3.0]),
            (4, "circle", 24.8, 0.2, "morris"): ([0.0, 10.0], [0.0, 0.5]),
        },
    )
    text = render.cell_markdown("lamb-oseen-table-v", CellResult(tuple(domain)))
    assert "| D (m) | term | err at t=10 (%) | max \\|err - err(D = 24.8)\\| over t (points) |" in text
    assert "| 12.4 | morris | 3 | 2.5 |" in text
    assert (
        "**Verdict: agrees** — Figs 8–10, morris: D = 12.4 differs from D = 24.8 (too small) — the two "
        "error curves are at most 2.5 percentage points apart (the same curve: within 0.5)."
    ) in text


def test_reynolds_blocks_render_the_table_and_the_verdicts():
    rows = [
        {"re": r, "nu": 1 / r, "D": 24.8, "dx": 0.2, "ours": 0.3, "exact": 0.3, "err": 0.5,
         "decay_ours": 1.0, "decay_exact": decay, "binding": "sound", "dt_sound": 0.0067,
         "dt_visc": 0.7, "seconds": 3.0, "status": "ok"}
        for r, decay in ((100.0, 1.1), (1000.0, 2.0))
    ]  # fmt: skip
    blocks = study.reynolds_blocks(rows, "1")
    assert isinstance(blocks[2], Table) and isinstance(blocks[-1], Verdicts)
    assert blocks[-1].investigated == "docs/investigations.md#reynolds-decay"
    text = render.cell_markdown("lamb-oseen-reynolds", CellResult(tuple(blocks)))
    assert "### Lamb–Oseen: MCGVT at increasing Reynolds number (t = 1, circle)" in text
    assert (
        "| Re | nu (m^2/s) | dx (m) | max speed at end (ours) (m/s) | exact (m/s) | err (%) | "
        "decay (ours) (%) | decay (exact) (%) | binding dt criterion | CFL h/c (s) | CFL h^2/nu (s) | "
        "run (s) | status |"
    ) in text
    assert "| 100 | 0.01 | 0.2 | 0.3 | 0.3 | 0.5 | 1 | 1.1 | sound | 0.0067 | 0.7 | 3 | ok |" in text
    assert (
        "Decay ratio = our decay / the exact decay of the max speed by the end time: Re = 100: 0.909" in text
    )
    assert (
        "**Verdict: agrees** — Fig. 12: MCGVT's max speed agrees with the exact one at Re = 100, 1000, 10000"
    ) in text
    assert (
        "**Verdict: differs** — Fig. 12: MCGVT's decay of the max speed agrees with the exact decay" in text
    )
    assert "*The disagreement is investigated in docs/investigations.md#reynolds-decay.*" in text
    assert not any(isinstance(b, Verdicts) for b in study.reynolds_blocks(rows[:0], "1"))


def test_cells_are_listed_with_estimates_by_backend():
    cells = study.cells()
    assert [cell.name for cell in cells] == ["lamb-oseen-table-v", "lamb-oseen-reynolds"]
    assert study.table_v_plan("full") and len(study.table_v_plan("full")) == 27
    for cell in cells:
        quick, full = cell.estimated_seconds("quick", "numpy"), cell.estimated_seconds("full", "numpy")
        assert 0 < quick < full
        assert cell.estimated_seconds("quick", "numba") < quick  # the scene's estimate, by backend
