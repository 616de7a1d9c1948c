"""Work-precision charts, stability maps and their computed sentences (sphref.sweep.charts).

The numbers and sentences are checked on made-up rows whose answer is known
(an error exactly ``C dx^2`` has order 2; a log-log straight line is
interpolated exactly), and each sentence on both sides of its threshold.
The PNGs are written from those rows and from a real tiny sweep.
"""

from __future__ import annotations

import math
from pathlib import Path
from typing import Any

import pytest

from sphref import cli
from sphref.study import stability, work_precision
from sphref.sweep import charts
from sphref.sweep import plans as sweep_plans
from sphref.sweep.cases import Part, Sweep


def _wp_rows(order: float = 2.0) -> list[dict[str, Any]]:
    rows = []
    for k, term in enumerate(("morris", "takeda")):
        for dx in (0.4, 0.2, 0.1):
            error = (1 + k) * 0.5 * dx**order
            rows.append(
                {
                    "scene": "lamb-oseen",
                    "viscous_term": term,
                    "spacing": dx,
                    "resolution": f"dx = {dx:g}",
                    "status": "ok",
                    "error": error,
                    "error_measure": "max_speed_error",
                    "cpu_seconds": 0.01 / dx**3,
                    "particle_steps": 1e3 / dx**3,
                    "backend": "numpy",
                    "host": "box",
                }
            )
    return rows


def test_the_fitted_order_of_an_error_c_dx_squared_is_two() -> None:
    assert charts.fit_order([0.4, 0.2, 0.1], [0.5 * dx**2 for dx in (0.4, 0.2, 0.1)]) == pytest.approx(
        2.0, abs=1e-12
    )
    assert math.isnan(charts.fit_order([0.2], [0.1]))
    assert math.isnan(charts.fit_order([0.2, 0.1], [0.1, math.nan]))


def test_the_cost_to_an_error_level_is_interpolated_log_log_and_never_extrapolated() -> None:
    spacing, cost, error = [0.4, 0.2, 0.1], [1.0, 8.0, 64.0], [0.04, 0.01, 0.0025]
    # on a log-log straight line error = 0.04 (cost)^(-2/3): 0.02 is reached at cost 2^1.5
    assert charts.cost_at_error(spacing, cost, error, 0.02) == pytest.approx(2**1.5, rel=1e-12)
    assert charts.cost_at_error(spacing, cost, error, 0.01) == pytest.approx(8.0, rel=1e-12)
    assert charts.cost_at_error(spacing, cost, error, 0.1) == 1.0  # already below at the coarsest
    assert math.isnan(charts.cost_at_error(spacing, cost, error, 0.001))  # not reached


def test_the_convergence_sentence_follows_its_threshold() -> None:
    threshold = charts.CONVERGED_ORDER
    assert "converges, fitted order" in charts.convergence_sentence("s", "morris", threshold + 0.01)
    assert "does not converge" in charts.convergence_sentence("s", "morris", threshold - 0.01)
    assert "too few" in charts.convergence_sentence("s", "morris", math.nan)
    assert f"(< {threshold:g})" in charts.convergence_sentence("s", "morris", 0.1)


def test_the_cheapest_sentence_orders_the_terms_by_cost_and_names_those_that_never_reach() -> None:
    text = charts.cheapest_sentence("lamb-oseen", {"morris": 3.0, "takeda": 1.0, "cleary": math.nan})
    assert text.index("takeda") < text.index("morris")
    assert "cheapest to 1 % error is takeda (1 CPU s)" in text and "not reached: cleary" in text
    assert "no term reached" in charts.cheapest_sentence("x", {"morris": math.nan})


def test_the_work_precision_report_has_a_chart_per_scene_and_the_orders(tmp_path: Path) -> None:
    paths, markdown = charts.work_precision_report(_wp_rows(), {"backend": "numpy"}, tmp_path)
    assert [p.name for p in paths] == ["work-precision-lamb-oseen.png"]
    assert paths[0].stat().st_size > 10_000
    assert "lamb-oseen, morris: converges, fitted order 2.00" in markdown
    assert "backend numpy on box" in markdown


def _stability_rows() -> list[dict[str, Any]]:
    rows = []
    for term, limit in (("morris", -0.03), ("takeda", -0.015)):
        for delta_rho in (-0.05, -0.02, 0.0):
            for cfl in (0.125, 1.0):
                blew = delta_rho < limit or cfl > 0.5
                rows.append(
                    {
                        "scene": "lamb-oseen",
                        "part": "plane",
                        "swept": f"viscous_term={term};delta_rho={delta_rho:g};cfl={cfl:g}",
                        "viscous_term": term,
                        "delta_rho": delta_rho,
                        "cfl": cfl,
                        "status": "blew-up" if blew else "ok",
                        "blow_up_time": 1.5 if blew else math.nan,
                        "blow_up_kind": "energy growth" if blew else "",
                        "error": 0.9 if blew else (0.06 if delta_rho == -0.02 else 0.01),
                        "backend": "numpy",
                        "host": "box",
                    }
                )
    return rows


def test_classify_follows_the_accuracy_threshold() -> None:
    limit = charts.INACCURATE_ERROR
    assert charts.classify({"status": "ok", "error": limit * 0.99}) == "stable"
    assert charts.classify({"status": "ok", "error": limit * 1.01}) == "inaccurate"
    assert charts.classify({"status": "blew-up", "error": 0.0}) == "blew-up"
    assert charts.classify({"status": "error"}) == "error"


def test_the_boundary_sentence_says_where_each_term_blew_up_and_why() -> None:
    rows = _stability_rows()
    held = {"delta_rho": 0.0, "cfl": 0.125}
    takeda = charts.boundary_sentence(rows, "takeda", "delta_rho", held)
    assert "blew up at -0.05 (t = 1.5, energy growth), -0.02 (t = 1.5, energy growth)" in takeda
    assert "tensile instability" in takeda and "ran to the end at 0" in takeda
    morris = charts.boundary_sentence(rows, "morris", "delta_rho", held)
    assert "ran to the end at -0.02 (inaccurate), 0" in morris and "blew up at -0.05" in morris
    cfl = charts.boundary_sentence(rows, "morris", "cfl", held)
    assert "blew up at 1 (t = 1.5" in cfl and "time-step criterion" in cfl
    stable = charts.boundary_sentence([r for r in rows if r["cfl"] < 1], "morris", "cfl", held)
    assert "no blow-up in the range swept" in stable


def test_the_stability_report_has_a_map_per_term(tmp_path: Path) -> None:
    paths, markdown = charts.stability_report(_stability_rows(), {"backend": "numpy"}, tmp_path)
    assert [p.name for p in paths] == ["stability-morris.png", "stability-takeda.png"]
    assert all(p.stat().st_size > 10_000 for p in paths)
    # the baseline: the scene's defaults delta_rho = 0 and cfl = 0.125, both in the grid
    assert "morris, along delta_rho (cfl = 0.125)" in markdown
    assert "| morris | plane | 1 | 1 | 4 | 0 | 1.5 |" in markdown


TINY = {
    "domain": "square",
    "domain_size": 6.4,
    "end_time": 0.2,
    "output_interval": 0.1,
    "snapshot_interval": 0.2,
}


def test_the_chart_command_reads_a_sweep_directory(
    tmp_path: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    toml = tmp_path / "s.toml"
    toml.write_text(
        'scene = "lamb-oseen"\n[fixed]\n'
        + "".join(f"{k} = {v!r}\n".replace("'", '"') for k, v in TINY.items())
        + '[axes]\nviscous_term = ["morris", "monaghan"]\ndx = [0.4, 0.2]\n'
    )
    out = tmp_path / "out"
    assert cli.main(["sweep", str(toml), "--out", str(out)]) == 0
    assert cli.main(["chart", "work-precision", str(out)]) == 0
    assert (out / "charts" / "work-precision-lamb-oseen.png").is_file()
    assert "fitted order" in (out / "charts" / "work-precision.md").read_text()
    assert cli.main(["chart", "stability", str(out)]) == 0
    assert (out / "charts" / "stability-morris.png").is_file()
    capsys.readouterr()
    assert cli.main(["chart", "stability", str(tmp_path / "nothing")]) == 2
    assert "holds no results.csv" in capsys.readouterr().err


def test_the_report_cells_run_their_sweep_and_compute_their_sentences(
    tmp_path: Path, monkeypatch: pytest.MonkeyPatch
) -> None:
    tiny_wp = Sweep("wp", (Part("lamb-oseen", TINY, {"viscous_term": ["morris"], "dx": [0.4, 0.2]}, "lo"),))
    tiny_st = Sweep(
        "st",
        (Part("lamb-oseen", {**TINY, "dx": 0.4}, {"viscous_term": ["morris"], "cfl": [0.125, 2.0]}, "ts"),),
    )
    monkeypatch.setattr(sweep_plans, "work_precision", lambda mode: tiny_wp)
    monkeypatch.setattr(sweep_plans, "stability", lambda mode: tiny_st)
    wp = work_precision.work_precision_cell(tmp_path / "cells" / "work-precision", "quick")
    assert "lamb-oseen, morris: converges" in wp["markdown"] or "does not converge" in wp["markdown"]
    assert "](cells/work-precision/work-precision-lamb-oseen.png)" in wp["markdown"]
    assert "Lamb–Oseen only" in wp["reduced"]
    st = stability.stability_cell(tmp_path / "cells" / "stability-map", "quick")
    assert "morris, along cfl" in st["markdown"] and "stability-morris.png" in st["markdown"]
    assert "two one-dimensional cuts" in st["reduced"]


def test_the_report_lists_the_two_sweep_cells_with_quick_estimates_of_at_most_five_minutes() -> None:
    from sphref import study

    cells = {cell.name: cell for cell in study.cells()}
    for name in ("work-precision", "stability-map"):
        estimate = cells[name].estimate_s
        assert estimate is not None and estimate["quick"] <= 300
