"""Work-precision charts, stability maps and their computed sentences (sphref.sweep.charts).

The numbers and sentences are checked on made-up rows whose answer is known
(an error exactly ``C dx^2`` has order 2; a log-log straight line is
interpolated exactly), and each sentence on both sides of its threshold.
The PNGs, their data files and the report blocks (rendered by the report's
one renderer) are written from those rows and from a real tiny sweep.
"""

from __future__ import annotations

import json
import math
from pathlib import Path
from typing import Any

import pytest

from sphref import cli
from sphref.report import Figure, Table
from sphref.scenes import get
from sphref.study import render, runs, stability, work_precision
from sphref.study.cell import Context
from sphref.study.result import CellResult
from sphref.sweep import charts
from sphref.sweep import plans as sweep_plans
from sphref.sweep.cases import Part, Sweep, expand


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


def _figure_data(path: Path) -> dict[str, Any]:
    stored = json.loads(path.read_text())
    assert stored["figure"] == path.with_suffix(".png").name and stored["description"]
    return dict(stored["data"])


def test_the_work_precision_report_has_a_chart_per_scene_and_the_orders(tmp_path: Path) -> None:
    paths, blocks = charts.work_precision_report(_wp_rows(), {"backend": "numpy"}, tmp_path)
    assert [p.name for p in paths] == ["work-precision-lamb-oseen.png"]
    assert paths[0].stat().st_size > 10_000
    figures = [b for b in blocks if isinstance(b, Figure)]
    assert figures == [
        Figure(
            "work-precision-lamb-oseen.png", "work precision: lamb-oseen", "work-precision-lamb-oseen.json"
        )
    ]
    # the figure's data: each curve's points, coarse to fine, and its fitted order
    data = _figure_data(tmp_path / figures[0].data)
    morris = data["curves"]["morris"]
    assert morris["spacing"] == [0.4, 0.2, 0.1] and morris["resolution"] == [
        "dx = 0.4",
        "dx = 0.2",
        "dx = 0.1",
    ]
    assert morris["error"] == pytest.approx([0.5 * dx**2 for dx in (0.4, 0.2, 0.1)], rel=1e-12)
    assert morris["cpu_seconds"] == pytest.approx([0.01 / dx**3 for dx in (0.4, 0.2, 0.1)], rel=1e-12)
    assert morris["order"] == pytest.approx(2.0, abs=1e-12) and sorted(data["curves"]) == ["morris", "takeda"]
    # the table: CPU time in seconds as its units, not-reached a dash (not "nan")
    table = next(b for b in blocks if isinstance(b, Table))
    assert [c.title() for c in table.columns][7:9] == ["CPU time there (s)", "CPU time to 1 % (s)"]
    text = render.cell_markdown("work-precision", CellResult(tuple(blocks)))
    assert text.startswith("### Work precision: error against cost\n")
    assert (
        "| scene | term | error measure | finished | fitted order | finest | error there | "
        "CPU time there (s) | CPU time to 1 % (s) | particle-steps to 1 % |" in text
    )
    assert "| lamb-oseen | takeda | max_speed_error | 3/3 | 2 | dx = 0.1 | 0.01 | 10 | — | — |" in text
    assert "- lamb-oseen, morris: converges, fitted order 2.00 (>= 0.5)." in text
    assert "- lamb-oseen: cheapest to 1 % error is morris (3.54 CPU s); not reached: takeda." in text
    assert "backend numpy on box" in text and "0 case(s) did not finish: none." in text
    assert "![work precision: lamb-oseen](cells/work-precision/work-precision-lamb-oseen.png)" in text
    assert "[work-precision-lamb-oseen.json](cells/work-precision/work-precision-lamb-oseen.json)" in text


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
    rows = _stability_rows()
    paths, blocks = charts.stability_report(rows, {"backend": "numpy"}, tmp_path)
    assert [p.name for p in paths] == ["stability-morris.png", "stability-takeda.png"]
    assert all(p.stat().st_size > 10_000 for p in paths)
    figures = [b for b in blocks if isinstance(b, Figure)]
    assert [(f.image, f.caption, f.data) for f in figures] == [
        (f"stability-{t}.png", f"stability map: {t}", f"stability-{t}.json") for t in ("morris", "takeda")
    ]
    # the map's data: every case of the term is a cell with its outcome, as classify says
    data = _figure_data(tmp_path / figures[0].data)
    panel = data["panels"]["plane"]
    assert (panel["x"], panel["y"]) == ("cfl", "delta_rho")
    assert panel["x_values"] == [0.125, 1.0] and panel["y_values"] == [-0.05, -0.02, 0.0]
    morris = [r for r in rows if r["viscous_term"] == "morris"]
    assert [(c["x"], c["y"], c["outcome"]) for c in panel["cells"]] == [
        (r["cfl"], r["delta_rho"], charts.classify(r)) for r in morris
    ]
    blown = next(c for c in panel["cells"] if c["outcome"] == "blew-up")
    assert (blown["blow_up_time"], blown["blow_up_kind"]) == (1.5, "energy growth")
    stable = next(c for c in panel["cells"] if c["outcome"] == "stable")
    assert (stable["error"], stable["blow_up_time"], stable["blow_up_kind"]) == (0.01, None, None)
    text = render.cell_markdown("stability-map", CellResult(tuple(blocks)))
    assert text.startswith("### Stability: where each viscous term fails\n")
    assert "| term | part | stable | inaccurate (> 5 %) | blew up | error | first blow-up t (s) |" in text
    assert "| morris | plane | 1 | 1 | 4 | 0 | 1.5 |" in text
    # the baseline: the scene's defaults delta_rho = 0 and cfl = 0.125, both in the grid
    assert "- morris, along delta_rho (cfl = 0.125): ran to the end at -0.02 (inaccurate), 0;" in text
    assert "![stability map: takeda](cells/stability-map/stability-takeda.png)" in text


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
    summary = (out / "charts" / "work-precision.md").read_text()
    assert "fitted order" in summary and "](./work-precision-lamb-oseen.png)" in summary
    assert _figure_data(out / "charts" / "work-precision-lamb-oseen.json")["curves"]["morris"]["spacing"] == [
        0.4,
        0.2,
    ]
    assert cli.main(["chart", "stability", str(out)]) == 0
    assert (out / "charts" / "stability-morris.png").is_file()
    assert "](./stability-morris.png)" in (out / "charts" / "stability.md").read_text()
    cells = _figure_data(out / "charts" / "stability-morris.json")["panels"]
    assert sum(len(panel["cells"]) for panel in cells.values()) == 2  # morris at dx = 0.4 and 0.2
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
    wp_dir = tmp_path / "cells" / "work-precision"
    (wp_cell,) = work_precision.cells()  # made after the patch: it runs the tiny sweep
    (st_cell,) = stability.cells()
    wp = wp_cell.run(Context(wp_dir, "quick", "numpy"))
    text = render.cell_markdown("work-precision", wp)
    assert "lamb-oseen, morris: converges" in text or "lamb-oseen, morris: does not converge" in text
    assert "](cells/work-precision/work-precision-lamb-oseen.png)" in text
    assert [(f.image, f.data) for f in wp.figures()] == [
        ("work-precision-lamb-oseen.png", "work-precision-lamb-oseen.json")
    ]
    assert all((wp_dir / name).is_file() for f in wp.figures() for name in (f.image, f.data))
    assert wp.reduced is not None and "Lamb–Oseen only" in wp.reduced
    # the runs' records in the data, as strict JSON, run with the context's backend
    assert [r["case"] for r in wp.data["rows"]] == [c.name for c in expand(tiny_wp)]
    assert {r["backend"] for r in wp.data["rows"]} == {"numpy"} and wp.data["meta"]["backend"] == "numpy"
    json.dumps(dict(wp.data), allow_nan=False)
    st_dir = tmp_path / "cells" / "stability-map"
    st = st_cell.run(Context(st_dir, "quick", "numpy"))
    text = render.cell_markdown("stability-map", st)
    assert (
        "- morris, along cfl: ran to the end at 0.125" in text
        and "](cells/stability-map/stability-morris.png)" in text
    )
    assert (st_dir / "stability-morris.json").is_file()
    assert st.reduced is not None and "two one-dimensional cuts" in st.reduced
    json.dumps(dict(st.data), allow_nan=False)
    # the full mode reduces nothing
    assert wp_cell.run(Context(wp_dir, "full", "numpy")).reduced is None


def test_the_sweep_cells_estimate_their_cases_with_the_one_cost_model() -> None:
    cells = {cell.name: cell for cell in (*work_precision.cells(), *stability.cells())}
    plans = {"work-precision": sweep_plans.work_precision, "stability-map": sweep_plans.stability}
    for name, plan in plans.items():
        for mode, sweep_mode in (("quick", "report"), ("full", "quick")):
            for backend in ("numpy", "numba", "reference"):
                expected = sum(
                    runs.estimated_seconds(get(c.scene), c.params(), backend)
                    for c in expand(plan(sweep_mode))
                )
                assert cells[name].estimated_seconds(mode, backend) == pytest.approx(expected, rel=1e-12)
        # the quick cells stay within five minutes on the default backends; full runs more
        assert cells[name].estimated_seconds("quick", "numpy") <= 300
        assert cells[name].estimated_seconds("full", "numpy") > cells[name].estimated_seconds(
            "quick", "numpy"
        )
        # a slower backend costs more by the model
        assert cells[name].estimated_seconds("quick", "reference") > cells[name].estimated_seconds(
            "quick", "numba"
        )


def test_the_charts_leave_the_callers_matplotlib_backend_alone(tmp_path: Path) -> None:
    """A notebook (or any program) that draws a chart keeps its own backend:
    the package draws on Figure objects and never calls ``matplotlib.use``
    or pyplot, so the figures a notebook shows after a chart still show."""
    import matplotlib
    import matplotlib.pyplot as plt

    before = matplotlib.get_backend()
    plt.switch_backend("svg")  # any backend but Agg, as a notebook's inline one is
    try:
        charts.work_precision_report(_wp_rows(), {"backend": "numpy"}, tmp_path)
        charts.stability_report(_stability_rows(), {"backend": "numpy"}, tmp_path)
        assert matplotlib.get_backend() == "svg"
    finally:
        plt.switch_backend(before)
    package = Path(__file__).resolve().parents[1] / "sphref"
    switching = [
        str(path.relative_to(package))
        for path in package.rglob("*.py")
        if "matplotlib.use(" in path.read_text() or "import matplotlib.pyplot" in path.read_text()
    ]
    assert not switching, switching
