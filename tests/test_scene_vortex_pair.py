"""The vortex-pair scene (docs/scenes.md#vortex-pair) end to end at a small size, its
initial field, and the early rotation of the pair against the spectral reference.

Cost: about 5 s. Command: ``python -m pytest tests/test_scene_vortex_pair.py``.
"""

from __future__ import annotations

import json
import math

import numpy as np
import pytest
from scipy.optimize import minimize_scalar

from sphref import cli, scenes
from sphref.scenes import get
from sphref.scenes import vortex_pair as vp


def _speed(x, y, params):
    vx, vy = vp.pair_velocity(np.atleast_1d(x), np.atleast_1d(y), params)
    return np.hypot(vx, vy)


def test_initial_max_speed_is_the_superposed_fields():
    params = vp.Params(dx=0.5)
    setup = vp.VortexPair().build(params)
    p = setup.particles
    f = p.fluid
    vx, vy = vp.pair_velocity(p.x[f], p.y[f], params)
    # particle velocities are the superposition, exactly (same arithmetic)
    np.testing.assert_array_equal(p.vx[f], vx)
    np.testing.assert_array_equal(p.vy[f], vy)
    np.testing.assert_array_equal(p.vx[p.boundary], 0.0)
    # the continuous maximum lies on the line of centres outside each core
    # (by symmetry); it equals the spectral reference's t = 0 max_speed, which
    # is Newton-refined on the trigonometric interpolant of the band-limited
    # field (L = 80, N = 256). Observed: 2.2e-5 relative; the reference's
    # image correction leaves an O((b/L)^4) = (5/80)^4 = 1.5e-5 residual of
    # the periodic images (its docstring), so the tolerance is 1e-4.
    best = minimize_scalar(
        lambda x: -_speed(x, 0.0, params)[0], bounds=(2.6, 5.0), method="bounded", options={"xatol": 1e-10}
    )
    v_cont, x_max = -best.fun, best.x
    assert v_cont == pytest.approx(vp.load_reference()["max_speed"][0], rel=1e-4)
    # the particle maximum under-samples it: the particle nearest the maximum
    # (distance d, direction e) is no lower than the Taylor bound
    # |g2| d^2/2 + |g3| d^3/6 of g(s) = |v|(x_max + s e), g2 and g3 its second
    # and third derivatives by central differences (the fourth-order rest is
    # < 1 % of the bound here)
    v_part = float(np.max(np.hypot(p.vx[f], p.vy[f])))
    dist = np.hypot(p.x[f] - x_max, p.y[f])
    k = int(np.argmin(dist))
    d = float(dist[k])
    ex, ey = (p.x[f][k] - x_max) / d, p.y[f][k] / d

    def g(step):
        return _speed(x_max + step * ex, step * ey, params)[0]

    e = 1e-2
    g2 = (g(e) - 2 * g(0) + g(-e)) / e**2
    g3 = (g(2 * e) - 2 * g(e) + 2 * g(-e) - g(-2 * e)) / (2 * e**3)
    bound = abs(g2) * d**2 / 2 + abs(g3) * d**3 / 6
    assert 0.0 <= v_cont - v_part <= 1.01 * bound
    assert setup.extra_config["mach_number_initial"] == pytest.approx(v_part / params.sound_speed)


def _stagnation_point(p, guess, radius=0.8):
    """Zero of a least-squares linear fit of the particle velocity near ``guess`` (Newton)."""
    f = p.fluid
    x, y, u, v = p.x[f], p.y[f], p.vx[f], p.vy[f]
    guess = np.asarray(guess, dtype=float)
    for _ in range(6):
        sel = np.hypot(x - guess[0], y - guess[1]) < radius
        a = np.column_stack([np.ones(sel.sum()), x[sel] - guess[0], y[sel] - guess[1]])
        cu = np.linalg.lstsq(a, u[sel], rcond=None)[0]
        cv = np.linalg.lstsq(a, v[sel], rcond=None)[0]
        guess = guess - np.linalg.solve([[cu[1], cu[2]], [cv[1], cv[2]]], [cu[0], cv[0]])
    return guess


@pytest.mark.parametrize("term", ["morris", "monaghan"])
def test_pair_rotates_counter_clockwise_at_the_reference_rate(term):
    # Two positive vortices turn about each other counter-clockwise at
    # Omega ~ Gamma/(pi b^2) = 0.04; the spectral reference's angle grows by
    # 0.0797 rad by t = 2. The pair's two lab-frame stagnation points (one
    # beside each core) turn with it. Tolerance 10 %: at dx = 0.5 the SPH angle
    # is 2 % low (0.0781), at dx = 0.375 4 % high; a wrong sense, or a missing
    # or doubled mutual induction, is off by 100 %.
    params = vp.Params(dx=0.5, viscous_term=term)
    setup = vp.VortexPair().build(params)
    sim = scenes.simulation(setup, params)
    right0 = _stagnation_point(sim.particles, (2.5, 0.0))
    assert abs(right0[1]) < 1e-12  # symmetric start
    result = sim.run(2.0)
    assert result.ok
    right = _stagnation_point(sim.particles, right0)
    left = _stagnation_point(sim.particles, -right0)
    np.testing.assert_allclose(left, -right, atol=1e-9)  # point symmetry kept (even ring counts)
    angle = math.atan2(right[1] - left[1], right[0] - left[0])
    ref = vp.load_reference()
    k = int(np.argmin(np.abs(ref["t"] - 2.0)))
    expected = ref["angle"][k] - ref["angle"][0]
    assert angle > 0.0
    assert angle == pytest.approx(expected, rel=0.10)


def test_cli_runs_the_scene_end_to_end(tmp_path, capsys):
    out = tmp_path / "pair"
    status = cli.main(
        [
            "run",
            "vortex-pair",
            "--dx",
            "0.5",
            "--end-time",
            "0.2",
            "--output-interval",
            "0.1",
            "--reinit-every",
            "5",
            "--no-progress",
            "--out",
            str(out),
        ]
    )
    assert status == 0
    config = json.loads((out / "config.json").read_text())
    assert config["scene"] == "vortex-pair" and config["n_fluid"] > 0
    assert config["exact_max_speed_is"].startswith("spectral reference")
    lines = (out / "timeseries.csv").read_text().splitlines()
    assert len(lines) == 4  # header + t = 0, 0.1, 0.2
    assert (out / "max_speed.png").stat().st_size > 0
    assert json.loads((out / "status.json").read_text())["status"] == "ok"


def test_registered_with_help():
    assert get("vortex-pair").Params is vp.Params
    with pytest.raises(SystemExit) as stop:
        cli.main(["run", "vortex-pair", "--help"])
    assert stop.value.code == 0


@pytest.mark.parametrize(
    "changes, name",
    [
        ({"half_separation": 13.0}, "--half-separation"),
        ({"dx": 0.7}, "D/dx"),
        ({"boundary_rows": 3}, "--boundary-rows"),
        ({"initial_density": "hydrostatic"}, "--initial-density"),
    ],
)
def test_bad_input(changes, name):
    params = vp.Params(**{"dx": 0.5, **changes})
    with pytest.raises(ValueError, match=name):
        vp.VortexPair().validate(params)


def test_balanced_density_superposes_the_single_vortex_deficits():
    # Far from both cores the density tends to rho_0; at a core centre the
    # pressure deficit is rho_0 q^2 ln 2 (own vortex, exact for Lamb-Oseen)
    # plus the other vortex's deficit at distance 5 (q^2 r0^4/(2 r^2) tail
    # to 1e-10), to the EOS inversion's round-off.
    from sphref import eos

    params = vp.Params(dx=0.5, initial_density="balanced")
    rho0 = 1.02
    x = np.array([2.5, 14.0])
    y = np.zeros(2)
    rho = vp.pair_density(x, y, params, rho0)
    tait = eos.make("tait", params.sound_speed)
    p0 = tait.pressure(np.array([rho0]))[0]
    deficit = p0 - tait.pressure(rho)
    other = rho0 * params.q**2 / (2 * 5.0**2)
    assert deficit[0] == pytest.approx(rho0 * params.q**2 * math.log(2) + other, rel=1e-5)
    assert deficit[1] == pytest.approx(rho0 * params.q**2 * (1 / (2 * 11.5**2) + 1 / (2 * 16.5**2)), rel=1e-3)
    uniform = vp.pair_density(x, y, vp.Params(dx=0.5, initial_density="uniform"), rho0)
    np.testing.assert_array_equal(uniform, rho0)


# -- the study cells (sphref.study.vortex_pair) in a tiny test mode ------------------------------


@pytest.fixture
def tiny_pair_study(monkeypatch):
    from dataclasses import replace

    from sphref.study import vortex_pair as study

    monkeypatch.setitem(study.DX, "quick", 0.6)
    monkeypatch.setitem(study.END_TIME, "quick", 0.2)
    original = study.reading_plan
    monkeypatch.setattr(
        study,
        "reading_plan",
        lambda mode: [(label, replace(c, n=32, dt=1.0, t_end=35.0)) for label, c in original(mode)],
    )
    return study


def test_pair_terms_and_variants_cells_hold_the_papers_claims(tmp_path, tiny_pair_study):
    from sphref.output import RunRecord
    from sphref.study import render
    from sphref.study.cell import Context

    study = tiny_pair_study
    cell = tmp_path / "cells" / "vortex-pair-terms"
    cell.mkdir(parents=True)
    result = study.terms_cell(Context(cell, "quick", "reference"))
    text = render.cell_markdown("vortex-pair-terms", result)
    assert "870591" in text  # the paper's particle count for nr = 526
    assert "TVT departs near t = 6" in text  # the paper's claim, quoted
    rows = result.data["rows"]
    assert [r["term"] for r in rows] == ["morris (MVT)", "monaghan (MCGVT)", "takeda (TVT)"]
    assert all(r["status"] == "ok" and r["end_t"] == pytest.approx(0.2) for r in rows)
    # t = 0 error is the sampling floor: particle max below the continuous max, by < 1 % at dx = 0.6
    assert all(-1.0 < r["err_0"] < 0.0 for r in rows)
    assert result.reduced is not None and "870591" in result.reduced
    # every run on the cell's backend (not the library's default, numpy)
    for term in ("morris", "monaghan", "takeda"):
        assert RunRecord.load(cell / term).config["backend"] == "reference"
    # the figure's data beside its PNG: the reference and each run's curve
    assert [f.image for f in result.figures()] == ["vortex_pair_terms.png"]
    saved = json.loads((cell / "vortex_pair_terms.json").read_text())
    assert set(saved["data"]) == {"spectral reference", *(r["term"] for r in rows)}
    morris = saved["data"]["morris (MVT)"]
    assert morris["max_speed"] == RunRecord.load(cell / "morris").series["max_speed"].tolist()
    assert morris["error_percent"][0] == pytest.approx(rows[0]["err_0"])
    # the velocity-noise rows from the particle snapshots (at the start and the end, t = 0.2)
    noise = [(r["term"], r["t"]) for r in result.data["noise"]]
    assert noise == [(r["term"], t) for r in rows for t in (0.0, pytest.approx(0.2))]
    assert "#### Why the particle maximum runs above the reference: velocity noise" in text

    cell = tmp_path / "cells" / "vortex-pair-variants"
    cell.mkdir(parents=True)
    result = study.variants_cell(Context(cell, "quick", "numpy"))
    rows = result.data["rows"]
    labels = [r["variant"] for r in rows]
    assert labels[0].startswith("baseline") and any("relaxation" in v for v in labels)
    assert rows[0]["diff_base"] == 0.0
    assert "relaxed" in next(r["note"] for r in rows if "relaxation" in r["variant"])
    assert "negligibly" in render.cell_markdown("vortex-pair-variants", result)  # the paper's claim, quoted
    saved = json.loads((cell / "vortex_pair_variants.json").read_text())
    assert set(saved["data"]) == {"spectral reference", *labels}


def test_pair_viscosity_reading_cell(tmp_path, tiny_pair_study):
    from sphref.study import render
    from sphref.study.cell import Context

    result = tiny_pair_study.reading_cell(Context(tmp_path, "quick", "numpy"))
    rows = result.data["rows"]
    assert [r["nu"] for r in rows] == [pytest.approx(math.pi / 100), pytest.approx(0.01)]
    # a/b at t = 35 grows with nu (a^2 ~ r0^2 + 4 nu t at this coarse grid too)
    assert rows[0]["ab_35"] > rows[1]["ab_35"]
    assert "Gamma/(pi nu)" in render.cell_markdown("vortex-pair-viscosity-reading", result)
    assert result.reduced is not None and "N = 32" in result.reduced


def _terms_row(term: str, err_max: float) -> dict[str, object]:
    from sphref.study import paper

    row: dict[str, object] = {f"err_{t:g}": 0.25 for t in (0.0, 2.0, 6.0, 10.0, 14.0)}
    return {
        "term": f"{term} ({paper.PAPER_NAMES[term]})",
        **row,
        "err_max": err_max,
        "t_err_max": 6.0,
        "err_3_5": 0.5,
        "end_t": 14.0,
        "n": 8661,
        "seconds": 20.0,
        "status": "ok",
    }


def test_pair_blocks_render_the_tables_and_the_verdicts():
    from sphref.study import render
    from sphref.study import vortex_pair as study
    from sphref.study.result import CellResult

    rows = [_terms_row("morris", 1.0), _terms_row("monaghan", 1.5), _terms_row("takeda", 4.0)]
    noise = [
        {"term": "morris (MVT)", "t": t, "particle_err": pe, "smoothed_err": se, "noise_rms": 0.01,
         "noise_max": nm}
        for t, pe, se, nm in ((2.0, 0.5, -0.5, 0.02), (6.0, 1.0, -0.25, 0.05))
    ]  # fmt: skip
    text = render.cell_markdown(
        "vortex-pair-terms", CellResult(tuple(study.terms_blocks(rows, noise, vp.Params(dx=0.3))))
    )
    assert (
        "| term | particles | err t=0 (%) | err t=2 (%) | err t=6 (%) | err t=10 (%) | err t=14 (%) | "
        "max abs err (%) | at t (s) | max abs err t in [3,5] (%) | reached t (s) | run (s) | status |"
    ) in text
    assert "| takeda (TVT) | 8661 | 0.25 | 0.25 | 0.25 | 0.25 | 0.25 | 4 | 6 | 0.5 | 14 | 20 | ok |" in text
    assert (
        "**Verdict: agrees** — Figs 15–17: MCGVT and MVT agree with the reference — largest |error| of the "
        "max speed against the spectral reference to t = 14: MCGVT 1.50 %, MVT 1.00 %, every one within 2 %."
    ) in text
    assert "**Verdict: agrees** — Figs 15–17: TVT departs from the reference, unlike MCGVT and MVT" in text
    assert "| term | t (s) | particle max err (%) | smoothed max err (%) | \\|v - <v>\\| rms (m/s) |" in text
    assert "| morris (MVT) | 6 | 1 | -0.25 | 0.01 | 0.05 |" in text
    assert "the excess of the particle maximum is carried by a few noisy particles" in text

    base = {**_terms_row("morris", 5.0), "variant": "baseline: Tait gamma 7", "diff_base": 0.0, "note": None}
    variants = [
        base,
        {**base, "variant": "Tait gamma 1", "diff_base": 0.25},
        {**base, "variant": "MLS density re-initialisation every 10 steps", "diff_base": 1.0},
    ]
    text = render.cell_markdown(
        "vortex-pair-variants", CellResult(tuple(study.variants_blocks(variants, vp.Params(dx=0.3))))
    )
    assert "| max abs diff from baseline (%) | reached t (s) | run (s) | note | status |" in text
    assert "| Tait gamma 1 | 8661 |" in text
    assert "**Verdict: agrees** — Fig. 20: Tait gamma 1 and gamma 7 give alike curves — " in text
    assert (
        "**Verdict: not reproduced** — §5.6: MLS density re-initialisation every 10 steps changes the "
        "results negligibly — it moves the curve by up to 1.00 % from the baseline"
    ) in text

    reading = [
        {"reading": "nu = pi/100 (Re = Gamma/nu = 100, the paper's formula)", "nu": math.pi / 100,
         "merger": 53.8, "ab_35": 0.3, "seconds": 4.0},
        {"reading": "nu = 0.01 (Re = Gamma/(pi nu) = 100, the Lamb-Oseen convention)", "nu": 0.01,
         "merger": 120.0, "ab_35": 0.2, "seconds": 4.0},
    ]  # fmt: skip
    grid = study.reading_plan("quick")[0][1]
    text = render.cell_markdown(
        "vortex-pair-viscosity-reading", CellResult(tuple(study.reading_blocks(reading, grid)))
    )
    assert "| reading | nu (m^2/s) | merger t (ours, spectral) (s) | a/b at t=35 | a/b at t=70 |" in text
    assert (
        "| nu = 0.01 (Re = Gamma/(pi nu) = 100, the Lamb-Oseen convention) | 0.01 | 120 | 0.2 | — |" in text
    )
    assert "is closer to nu = 0.01; with nu = pi/100 the pair has merged before the t = 70 snapshot" in text
    assert (
        "**Verdict: not reproduced** — Fig. 13 (FEM): separate cores at t = 70 and 105, merging near " in text
    )
    assert (
        "**Verdict: agrees** — Fig. 13 (FEM): separate cores at t = 70 and 105, merging near t = 133, for "
        "nu = 0.01 — our spectral merger time 120.0" in text
    )

    row = {**_terms_row("morris", 1.0), "n_paper": 870591, "estimate": 20000}
    text = render.cell_markdown(
        "vortex-pair-nr526-morris", CellResult(tuple(study.nr526_blocks("morris", row)))
    )
    assert "| term | particles | particles (paper) | err t=0 (%) |" in text
    assert "| estimated (s) | run (s) | status |" in text
    assert "| morris (MVT) | 8661 | 870591 | 0.25 |" in text and "| 20000 | 20 | ok |" in text
    assert "Largest error against the reference to t = 14: 1.00 %." in text
    assert "**Verdict: agrees** — Figs 15–17 (nr = 526): MVT agrees with the reference — " in text


def test_pair_cells_listed_with_opt_in_paper_resolution_and_lazy_estimates(monkeypatch):
    from sphref.study import vortex_pair as study

    probes = []

    def probe(term, backend, **kwargs):
        probes.append((term, backend))
        return 5.0 * 3600

    monkeypatch.setattr(study, "nr526_estimate_seconds", probe)
    cells = {c.name: c for c in study.cells()}
    assert probes == []  # listing the cells runs no probe
    for term in ("morris", "monaghan", "takeda"):
        cell = cells[f"vortex-pair-nr526-{term}"]
        assert cell.opt_in and cell.estimated_seconds("full", "numba") > 3600
        assert probes[-1] == (term, "numba")  # the probe runs on the backend asked about
    assert not cells["vortex-pair-terms"].opt_in
    terms = cells["vortex-pair-terms"]
    assert 0 < terms.estimated_seconds("quick", "numpy") < terms.estimated_seconds("full", "numpy")
    assert terms.estimated_seconds("quick", "numba") < terms.estimated_seconds("quick", "numpy")
    assert cells["vortex-pair-variants"].estimated_seconds("full", "numpy") > 0


def test_nr526_estimate_is_extrapolated_from_a_measured_probe_on_the_backend(monkeypatch):
    from sphref import scenes as scenes_module
    from sphref.study import vortex_pair as study

    built = []
    original = scenes_module.simulation

    def recording(setup, params, **kwargs):
        built.append(kwargs.get("backend"))
        return original(setup, params, **kwargs)

    monkeypatch.setattr(scenes_module, "simulation", recording)
    seconds = study.nr526_estimate_seconds("morris", "reference", probe_dx=0.5, probe_steps=2)
    assert built == ["reference"]
    assert math.isfinite(seconds) and seconds > 600  # 870857 particles x 14700 steps


def test_interaction_pressure_matches_the_point_vortex_far_field():
    # Far from both cores (Gaussian tails below e^-12) the flow is that of two
    # point vortices at (+-d, 0): the interaction part of the Bernoulli
    # pressure is -rho u1 . u2, whose mean over a circle of radius r centred
    # on the pair is exactly -rho (Gamma/2 pi)^2 / (r^2 + d^2); the unsteady
    # term -rho dphi/dt has zero circle mean (its multipoles all carry e^{i n
    # theta}, n >= 1). The FFT solution's additive constant is arbitrary (and
    # dynamically irrelevant), so compare the difference of two circle means;
    # tolerance 1 %: linear interpolation on a 0.12 grid and the images of the
    # periodic box (a nearly uniform 1e-4) leave < 1e-3 of the difference.
    params = vp.Params(dx=0.5)
    rho0, d = 1.02, params.half_separation
    gamma = 2 * math.pi * params.q * params.r0**2
    theta = np.linspace(0.0, 2 * math.pi, 1441)[:-1]

    def circle_mean(r):
        return float(np.mean(vp.interaction_pressure(r * np.cos(theta), r * np.sin(theta), params, rho0)))

    def exact(r):
        return -rho0 * (gamma / (2 * math.pi)) ** 2 / (r * r + d * d)

    assert circle_mean(6.5) - circle_mean(13.0) == pytest.approx(exact(6.5) - exact(13.0), rel=0.01)


def test_poisson_start_density_is_the_balanced_one_plus_the_interaction():
    from sphref import eos

    rho0 = 1.02
    x, y = np.array([2.5, 0.0, 3.6, 9.0]), np.array([0.0, 0.0, 0.5, -4.0])
    balanced = vp.pair_density(x, y, vp.Params(dx=0.5, initial_density="balanced"), rho0)
    poisson = vp.pair_density(x, y, vp.Params(dx=0.5), rho0)
    tait = eos.make("tait", 5.0)
    extra = tait.pressure(poisson) - tait.pressure(balanced)
    np.testing.assert_allclose(
        extra, vp.interaction_pressure(x, y, vp.Params(dx=0.5), rho0), rtol=1e-9, atol=1e-12
    )
    assert extra[0] < 0.0  # at a core the other vortex's field lowers the pressure further
