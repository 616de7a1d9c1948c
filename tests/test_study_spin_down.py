"""Spin-down scene and its study, end to end at small sizes (docs/scenes.md#spin-down).

Physics check: against Batchelor's exact series, the Morris profile error
falls as nr grows. Setup: nr = 6 and 12, from t0 = 0.1 to t = 0.5 with the
default nu = 0.05. The error is dominated by the layers next to the wall
(where the wall's position is only known to O(dr)) and by the layout's
quadrature error, both first order in dr, so doubling nr should roughly
halve it (observed RMS 0.113 -> 0.062 for nr = 6 -> 12); we require a
fall by a factor of at least 1.4 — stricter than "any fall", looser than
first order by a margin for the wall-layer noise.
"""

from __future__ import annotations

import contextlib
import itertools
import json

import numpy as np
import pytest
from _solver_helpers import snapshot_arrays as _snapshots

from analytic import spin_down as exact
from sphref.output import RunRecord
from sphref.study import render, runs
from sphref.study import spin_down as sd
from sphref.study.result import CellResult, Verdicts
from sphref.study.verdicts import AGREES
from sphref.sweep.measures import measures

SMALL = dict(end_time=0.5, output_interval=0.1, snapshot_interval=0.2)


@pytest.fixture(scope="module")
def morris_runs(tmp_path_factory):
    base = tmp_path_factory.mktemp("spin")
    return [sd.run(sd.Params(viscous_term="morris", n_rings=n, **SMALL), base / f"nr{n}") for n in (6, 12)]


def test_morris_profile_approaches_batchelor_as_nr_grows(morris_runs) -> None:
    coarse, fine = morris_runs
    assert coarse.run.ok and fine.run.ok
    assert fine.rms_error < coarse.rms_error / 1.4
    assert fine.max_error < coarse.max_error
    # the largest error sits in the layer next to the wall, as the docstring says
    for res in morris_runs:
        assert res.max_error_r > 1.0 - 2.0 / res.run.n_rings


def test_start_state_is_the_exact_solution_at_t0(tmp_path) -> None:
    params = sd.Params(n_rings=6, end_time=0.12, output_interval=0.02, snapshot_interval=0.02)
    result = sd.run(params, tmp_path)
    with contextlib.nullcontext(_snapshots(tmp_path)) as data:
        assert data["t"][0] == pytest.approx(params.start_time)
        fluid = ~data["is_boundary"]
        x, y, vx, vy = (data[k][0] for k in ("x", "y", "vx", "vy"))
        assert np.all(vx[~fluid] == 0) and np.all(vy[~fluid] == 0)  # the wall is at rest
        r = np.hypot(x[fluid], y[fluid])
        speed = np.hypot(vx[fluid], vy[fluid])
        expected = exact.tangential_velocity(
            r, params.start_time, radius=sd.wall_radius(params), nu=params.nu
        )
        # same numbers, up to the rounding of the polar-to-Cartesian split
        np.testing.assert_allclose(speed, expected, rtol=1e-12, atol=1e-15)
    assert result.run.ok
    assert result.wall_radius == pytest.approx(1.0 + 0.5 / 6)
    # spinning down: kinetic energy falls monotonically over the outputs
    assert all(b < a for a, b in itertools.pairwise(result.run.kinetic_energy))
    for name in ("config.json", "timeseries.csv", "snapshots", "status.json", "spin_down.png"):
        assert (tmp_path / name).exists(), name
    # the figure's data: the bin means against the exact profile in % of Omega R
    (drawn,) = json.loads((tmp_path / "spin_down.json").read_text())["data"]["runs"]
    assert drawn["profile_v_theta"] == result.run.profile_v_theta
    assert drawn["max_re"] is None  # eq. 23 means nothing for a spin-down
    assert json.loads((tmp_path / "config.json").read_text())["start_time"] == pytest.approx(0.1)
    json.dumps(result.as_dict())
    again = sd.load(tmp_path)
    assert again.rms_error == result.rms_error and again.run.kinetic_energy == result.run.kinetic_energy
    # a sweep's row measures the same profile error (sphref.sweep.measures)
    measured = measures("spin-down", RunRecord.load(tmp_path))
    profile = {k: measured[k] for k in ("profile_error_rms", "profile_error_max")}
    assert profile == {"profile_error_rms": result.rms_error, "profile_error_max": result.max_error}


def test_comparison_blocks_render_the_table_the_claims_and_the_verdicts(morris_runs) -> None:
    blocks = sd.comparison_blocks(morris_runs)
    text = render.cell_markdown("spin-down-profiles", CellResult(tuple(blocks)))
    assert (
        "| term | nr | nu (m^2/s) | t0 (s) | wall offset / dr | run | RMS \\|v - v_exact\\| / (Omega R) | "
        "max | r of max (m) | peak v_theta / exact peak - 1 (%) |"
    ) in text
    coarse = morris_runs[0]
    assert f"| MVT | 6 | 0.05 | 0.1 | 0.5 | ok | {sd.tables.format_number(coarse.rms_error)} |" in text
    assert "Paper (Fig. 6): " in text and "Paper (Fig. 7): " in text
    # MVT's error falls from nr = 6 to 12 (the physics check above): the Fig. 7 claim agrees
    (verdict_block,) = [b for b in blocks if isinstance(b, Verdicts)]
    (fall,) = verdict_block.items
    assert fall.claim == "Fig. 7: the MVT error falls with nr" and fall.verdict == AGREES
    assert f"**Verdict: agrees** — {fall.claim} — " in text


def test_the_profiles_figure_saves_the_points_it_draws(morris_runs, tmp_path) -> None:
    path = sd.plot_profiles(morris_runs, tmp_path / "p.png")
    assert path.stat().st_size > 1000
    saved = json.loads((tmp_path / "p.json").read_text())
    assert saved["figure"] == "p.png" and set(saved["data"]) == {"morris nr=6", "morris nr=12"}
    coarse = saved["data"]["morris nr=6"]
    assert coarse["r"] == morris_runs[0].particle_r and coarse["rms_error"] == morris_runs[0].rms_error
    error = 100 * (np.asarray(coarse["v_theta"]) - np.asarray(coarse["exact_v_theta"]))
    np.testing.assert_allclose(coarse["error"], error, rtol=1e-12, atol=1e-15)  # Omega R = 1


def test_the_unknowns_section_renders_its_table_and_the_spread() -> None:
    rows = [
        {"term": "morris", "varied": "nu", "nu": sd.spin_down.DEFAULT_NU, "t0": 0.1, "wall": 0.5,
         "status": "ok", "rms": 0.02, "max": 0.05, "peak": -1.0},
        {"term": "morris", "varied": "t0", "nu": sd.spin_down.DEFAULT_NU, "t0": 0.2, "wall": 0.5,
         "status": "ok", "rms": 0.03, "max": 0.06, "peak": -2.0},
    ]  # fmt: skip
    text = render.cell_markdown("spin-down-unknowns", CellResult(tuple(sd.unknowns_blocks(rows))))
    assert text.startswith("### Sensitivity to the unknowns (nu, t0, where the wall is)\n")
    assert (
        "| term | varied | nu (m^2/s) | t0 (s) | wall offset / dr | run | RMS error / (Omega R) | "
        "max error | peak / exact peak - 1 (%) |"
    ) in text
    assert "| morris | t0 | 0.05 | 0.2 | 0.5 | ok | 0.03 | 0.06 | -2 |" in text
    assert "varying t0: RMS error 0.02 to 0.03" in text  # the default run counts for t0 too
    assert "*No verdict: the paper gives neither these parameters nor a claim about them.*" in text


@pytest.mark.parametrize("mode", ["quick", "full"])
def test_the_estimates_ask_the_scene_for_each_run_with_the_backend(mode: str) -> None:
    cells = {cell.name: cell for cell in sd.cells()}
    scene = sd.spin_down.SpinDown()
    plan = [sd.PaperParams(viscous_term=t, n_rings=n) for n in sd.RINGS[mode] for t in sd.TERMS]
    for backend in ("numpy", "reference"):
        expected = sum(runs.estimated_seconds(scene, p, backend) for p in plan)
        assert cells["spin-down-profiles"].estimated_seconds(mode, backend) == pytest.approx(expected)
    unknowns = cells["spin-down-unknowns"]
    assert unknowns.estimated_seconds(mode, "reference") > unknowns.estimated_seconds(mode, "numpy") > 0


@pytest.mark.parametrize(
    ("kwargs", "match"),
    [
        ({"nu": 0.0}, "--nu must be > 0"),
        ({"start_time": 2.0}, "--start-time must be < --end-time"),
        ({"start_time": 0.0}, "--start-time must be > 0"),
        ({"wall_offset": 5.0}, "--wall-offset must be <= --boundary-rows"),
        ({"n_rings": 1}, "--n-rings must be >= 2"),
    ],
)
def test_bad_parameters_name_the_option(tmp_path, kwargs, match) -> None:
    with pytest.raises(ValueError, match=match):
        sd.run(sd.Params(**kwargs), tmp_path)
