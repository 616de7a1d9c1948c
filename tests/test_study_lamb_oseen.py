"""Lamb–Oseen study cells in a tiny test mode, and the issue's accuracy check:
max speed within 2 % of exact for all three terms at the smallest case.

Cost: about 15 s. Command: ``python -m pytest tests/test_study_lamb_oseen.py``.
"""

from __future__ import annotations

import dataclasses

import numpy as np
import pytest

from analytic import lamb_oseen as exact
from sphref.scenes import lamb_oseen
from sphref.study import lamb_oseen as study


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
    out = study.run_case(lamb_oseen.LambOseen(), params, tmp_path / term)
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
    result = study.table_v_cell(cell_dir, "quick")
    text = result["markdown"]
    assert "| 3509 | 3509 |" in text  # our count beside the paper's (Table V case 1)
    assert "**Verdict: agrees** — Table V: the particle count of each case" in text
    assert "D = 12.4 too small" in text  # the paper's claim, quoted
    for term in ("MVT", "MCGVT", "TVT"):
        assert term in text
    assert (cell_dir / "lamb_oseen_max_speed.png").stat().st_size > 0
    assert "](cells/lamb-oseen-table-v/lamb_oseen_max_speed.png)" in text
    assert result["reduced"] == study.TABLE_V_REDUCED
    assert all(row["status"] == "ok" for row in result["rows"])
    # rerunning reuses the finished runs (no new steps): same rows
    again = study.table_v_cell(cell_dir, "quick")
    assert again["rows"] == result["rows"]


def test_reynolds_cell_in_test_mode(tmp_path, monkeypatch):
    _tiny_plans(monkeypatch)
    cell_dir = tmp_path / "cells" / "lamb-oseen-reynolds"
    cell_dir.mkdir(parents=True)
    result = study.reynolds_cell(cell_dir, "quick")
    rows = result["rows"]
    assert [r["re"] for r in rows] == [10.0, 1000.0]
    assert rows[1]["nu"] == pytest.approx(0.001)  # Re = 2 q r0^2 / nu
    assert all(r["binding"] == "sound" for r in rows)
    assert "Re = 100, 1000, 10000" in result["markdown"]  # the paper's claim, quoted
    for r in rows:
        assert abs(r["err"]) < 2.0


def test_a_run_that_blows_up_is_a_row_not_a_crash(tmp_path, monkeypatch):
    _tiny_plans(monkeypatch, end_time=0.05, terms=("morris", "takeda"))
    original = study._case_params

    def fragile(run):
        params = original(run)
        # a density band of 1e-9 is left at the first step: a blow-up
        return dataclasses.replace(params, density_band=1e-9) if run.term == "takeda" else params

    monkeypatch.setattr(study, "_case_params", fragile)
    cell_dir = tmp_path / "cells" / "lamb-oseen-table-v"
    cell_dir.mkdir(parents=True)
    result = study.table_v_cell(cell_dir, "quick")
    statuses = {row["term"]: row["status"] for row in result["rows"]}
    assert statuses["morris (MVT)"] == "ok"
    assert statuses["takeda (TVT)"].startswith("blow-up at t=")
    assert "1 run(s) did not finish" in result["markdown"]


def test_cells_are_listed():
    names = [cell.name for cell in study.cells()]
    assert names == ["lamb-oseen-table-v", "lamb-oseen-reynolds"]
    assert study.table_v_plan("full") and len(study.table_v_plan("full")) == 27
