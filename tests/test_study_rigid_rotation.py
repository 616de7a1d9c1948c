"""Rigid-rotation scene and its study, end to end at small sizes (docs/scenes.md#rigid-rotation).

Physics check: angular momentum. In a *free* disc (``boundary_rows = 0``:
no wall, every force is internal) MCGVT's pair forces are central, and so
are the pressure forces, and the kick-drift-kick leap-frog conserves the
angular momentum of central pair forces exactly; so ``L`` must stay at its
start value to round-off. Tolerance 1e-12 relative: each of ~110 steps adds
a few ulps (observed 2e-16). Morris' pair force is along
``v_ab``, not ``r_ab``, so it exerts a net torque: it must lose ``L``
visibly (observed 8 % in 0.3 s at nu = 0.1, nr = 6; required > 2 %).
With the rotating wall the wall itself exerts torque on the fluid (all
terms gain about 0.3-0.7 % of ``L`` as the fluid spreads outward and is
dragged), which is why the free disc is the clean test.

The rotating wall without wall viscosity (``--wall-viscosity off``, the
paper's setting for Figs 3 and 5): the wall then acts on the fluid by
pressure alone, so MCGVT's angular momentum changes only by the wall's
pressure torque, while Morris' and Takeda's own spurious torque changes it
by parts per hundred (see the tests below for the bounds).
"""

from __future__ import annotations

import json
import math
import pathlib

import pytest

from analytic import rigid_rotation as continuum
from sphref.study import render, runs
from sphref.study import rigid_rotation as rr
from sphref.study.result import CellResult, Verdicts
from sphref.study.rotation_runs import RotationResult, angular_momentum_drift
from sphref.study.verdicts import AGREES, DIFFERS, NOT_REPRODUCED

FREE_DISC = dict(
    n_rings=6,
    end_time=0.3,
    nu=0.1,
    boundary_rows=0,
    delta_rho=0.0,
    output_interval=0.05,
    snapshot_interval=0.15,
)


def test_mcgvt_conserves_angular_momentum_in_a_free_disc_and_morris_does_not(tmp_path) -> None:
    mcgvt = rr.run(rr.Params(viscous_term="monaghan", **FREE_DISC), tmp_path / "mcgvt")
    morris = rr.run(rr.Params(viscous_term="morris", **FREE_DISC), tmp_path / "morris")
    assert mcgvt.ok and morris.ok
    assert len(mcgvt.angular_momentum) == 7
    assert angular_momentum_drift(mcgvt) < 1e-12
    assert angular_momentum_drift(morris) > 0.02


def test_scene_end_to_end_with_the_rotating_wall(tmp_path) -> None:
    params = rr.Params(
        viscous_term="morris",
        n_rings=6,
        end_time=0.4,
        output_interval=0.1,
        snapshot_interval=0.2,
        boundary_kind="moving",
    )
    result = rr.run(params, tmp_path)
    assert result.ok and result.blow_up is None
    assert math.isclose(result.t_reached, 0.4, rel_tol=1e-12)
    # eq. 23 at t = 0 is zero (v = Omega r exactly). At the end it is not: the
    # uniform start density lacks the centripetal pressure gradient and the
    # background pressure's gradient error on the irregular rings is large at
    # nr = 6, so the first ring reads RE ~ 0.6; a wrong-signed or missing force
    # would exceed 1 (v_theta of the wrong size) within 0.4 s.
    assert result.max_re[0] < 1e-14
    assert 0 < result.max_relative_error < 1.0
    assert 0 < result.max_relative_error_r <= 1.0 + 1e-9
    # the discrete disc's L(0) = rho_0 sum m r^2 Omega; its ratio to the continuum pi/2 is
    # (1 + 1/nr)^2-like for rings (sum k^3 = n^2 (n+1)^2 / 4), within 15 % at nr = 6
    l0_continuum = continuum.angular_momentum() * 1.02
    assert result.angular_momentum[0] / l0_continuum == pytest.approx((7 / 6) ** 2, rel=0.15)
    for name in ("config.json", "timeseries.csv", "snapshots", "status.json", "rotation.png"):
        assert (tmp_path / name).exists(), name
    assert json.loads((tmp_path / "config.json").read_text())["dx"] == pytest.approx(1 / 6)
    # the figure's data beside it: the bin means drawn, the Omega r reference, L(t) / L(0) - 1 in %
    saved = json.loads((tmp_path / "rotation.json").read_text())
    assert saved["figure"] == "rotation.png" and "[m/s]" in saved["description"]
    (drawn,) = saved["data"]["runs"]
    assert drawn["profile_r"] == result.profile_r and drawn["profile_v_theta"] == result.profile_v_theta
    assert drawn["max_re"] == result.max_relative_error and drawn["t"] == result.t
    assert drawn["angular_momentum_change"][0] == 0.0
    assert drawn["angular_momentum_change"][-1] == pytest.approx(
        100 * (result.angular_momentum[-1] / result.angular_momentum[0] - 1)
    )
    reference = saved["data"]["reference"]
    assert reference["v_theta"] == pytest.approx(reference["r"])  # Omega = 1
    # the profile at the end is Omega r to within the run's max RE on each ring
    for r, v in zip(result.profile_r[1:], result.profile_v_theta[1:], strict=True):
        assert v == pytest.approx(r, rel=result.max_relative_error + 1e-12)
    json.dumps(result.as_dict())  # plain data
    # a finished run can be read back from its files (a driver skips re-running it)
    again = rr.load(tmp_path)
    assert again.max_relative_error == result.max_relative_error
    assert again.angular_momentum == result.angular_momentum and again.status == "ok"


def test_a_blow_up_is_reported_not_raised(tmp_path) -> None:
    # a density band of 1e-9 is violated by the first step's compression
    params = rr.Params(n_rings=5, end_time=0.2, density_band=1e-9)
    result = rr.run(params, tmp_path)
    assert result.status == "blew-up"
    assert "density" in result.blow_up
    assert result.max_relative_error is None and result.t_reached < 0.2
    status = json.loads((tmp_path / "status.json").read_text())
    assert status["status"] == "blew-up"
    text = render.cell_markdown("rigid-rotation-table-II", CellResult(tuple(rr.table_blocks("II", [result]))))
    assert (
        "blow-up at t" in text
        and f"Runs that stopped early: {rr.paper.PAPER_NAMES[result.model]} nr=5 fb: " in text
    )
    assert rr.WALL_ROWS_NOTE in text  # the cells' wall: the paper's three rows, allowed thin
    # one run that stopped early: no value to judge, so no verdicts block (and no empty one)
    assert not any(isinstance(b, Verdicts) for b in rr.table_blocks("II", [result]))


#: the paper's end time and the shorter one of the fast test (an eighth of it)
PAPER_END = 4 * math.pi
SHORT_END = math.pi / 2


def _wall_claim_runs(tmp_path, end_time: float, backend: str = "numpy") -> dict[str, RotationResult]:
    """MCGVT and MVT at nr = 22, Table II's setting (the paper's three wall rows), fixed wall, no wall
    viscosity, to ``end_time``."""
    found = {}
    for model in ("monaghan", "morris"):
        params = rr.PaperParams(viscous_term=model, wall_viscosity="off", end_time=end_time)
        found[model] = rr.run(params, tmp_path / model, backend=backend)
        assert found[model].ok and found[model].wall_viscosity == "off"
    return found


def test_without_wall_viscosity_mcgvt_keeps_l_and_morris_does_not(tmp_path) -> None:
    """The issue's claim at nr = 22 (MCGVT's relative change of L at 4 pi below
    1e-5, MVT's above 1e-2), checked on an eighth of the paper's end time.
    ``angular_momentum_drift`` is the largest change so far, so it never
    falls as the run goes on: MVT above 1e-2 at pi/2 is above 1e-2 at 4 pi too.
    MCGVT's change is the wall's pressure torque accumulated over the run, which
    grows no faster than the run's length (it is a sum over steps of a torque
    that does not grow), so the bound at pi is the 4 pi bound scaled by the
    time: 1e-5 (pi/2) / 4 pi = 1.25e-6. The paper's end time itself is the slow test
    below. config.json records the setting."""
    found = _wall_claim_runs(tmp_path, SHORT_END)
    assert angular_momentum_drift(found["monaghan"]) < 1e-5 * SHORT_END / PAPER_END
    assert angular_momentum_drift(found["morris"]) > 1e-2
    assert json.loads((tmp_path / "monaghan" / "config.json").read_text())["wall_viscosity"] == "off"


@pytest.mark.slow
def test_without_wall_viscosity_at_the_papers_end_time(tmp_path) -> None:
    """The same claim to t = 4 pi (two turns; about a minute per run on numpy)."""
    found = _wall_claim_runs(tmp_path, PAPER_END)
    assert angular_momentum_drift(found["monaghan"]) < 1e-5
    assert angular_momentum_drift(found["morris"]) > 1e-2


def test_with_wall_viscosity_the_wall_drags_mcgvts_angular_momentum(tmp_path) -> None:
    """The default (``on``): the rotating wall's viscous term acts on the fluid
    that lags or leads it, so MCGVT's L changes by far more than without it:
    at t = pi/4 at least ten times the no-wall-viscosity change (the drag is a
    viscous force of order nu |v_ab| / h^2 on the outer ring, the pressure
    torque a residue of the layout's asymmetry)."""
    drifts = {}
    for wall in ("on", "off"):
        params = rr.PaperParams(viscous_term="monaghan", wall_viscosity=wall, end_time=math.pi / 4)
        result = rr.run(params, tmp_path / wall)
        assert result.ok and result.wall_viscosity == wall
        drifts[wall] = angular_momentum_drift(result)
    assert drifts["on"] > 10 * drifts["off"]


def _made(model: str, *, status: str = "ok", l_end: float = 1.0, re: float = 0.05) -> RotationResult:
    """A hand-made nr = 22 fixed-wall run of ``model`` to 4 pi (no time stepping)."""
    ok = status == "ok"
    return RotationResult(
        scene="rigid-rotation",
        model=model,
        eos="tait",
        delta_rho=0.02,
        n_rings=22,
        boundary_kind="fixed",
        nu=0.01,
        status=status,
        blow_up=None if ok else "density out of band",
        t_end=4 * math.pi,
        t_reached=4 * math.pi if ok else 1.0,
        steps=10,
        wall_seconds=1.0,
        n_particles=2030,
        max_relative_error=re if ok else None,
        max_relative_error_r=0.3 if ok else None,
        last_max_relative_error=re,
        last_max_relative_error_r=0.3,
        t=[0.0, 1.0, 2.0],
        angular_momentum=[1.6, 1.6, 1.6 * l_end],
        kinetic_energy=[0.8, 0.8, 0.8 * l_end],
        snapshot_t=[0.0, 4 * math.pi],
        max_re=[0.0, re],
        max_re_r=[0.0, 0.3],
        profile_t=4 * math.pi,
        profile_r=[0.1, 0.5, 0.9],
        profile_v_theta=[0.1, 0.501, 0.9],
        out_dir="made",
        max_relative_error_with_centre=2 * re if ok else None,
        max_relative_error_with_centre_r=0.01 if ok else None,
    )


def test_table_ii_renders_its_table_setting_and_verdicts() -> None:
    made = [_made("monaghan"), _made("morris", l_end=1.01), _made("takeda", status="blew-up")]
    blocks = rr.table_blocks("II", made)
    text = render.cell_markdown("rigid-rotation-table-II", CellResult(tuple(blocks)))
    assert (
        "| term | nr | bc | nu (m^2/s) | run | max RE (ours) | max RE (paper) | r(max RE) (ours) (m) | "
        "r(max RE) (paper) (m) | max RE, centre counted | r(max RE), centre counted (m) | L(0) | "
        "max rel. change of L | max rel. change of K | "
        "max \\|v - Omega r\\| / (Omega R) (%) |"
    ) in text
    # MCGVT nr = 22 fb beside Table II's printed 0.00328 at r = 0.941
    row = "| MCGVT | 22 | fb | 0.01 | ok | 0.05 | 0.00328 | 0.3 | 0.941 | 0.1 | 0.01 | 1.6 | 0 | 0 | 0.1 |"
    assert row in text
    assert (
        "Setting: tait, delta_rho = 0.02, t = 4 pi, wall viscosity on; L(0) for a continuum disc at "
        "rho_0: 1.602." in text
    )
    words = [v.verdict for b in blocks if isinstance(b, Verdicts) for v in b.items]
    assert words == [DIFFERS, AGREES]  # printed max RE (0.05 against 0.00328), Fig. 2
    assert "**Verdict: differs** — Table II: max RE at t = 4 pi as printed — " in text
    assert (
        "**Verdict: agrees** — Fig. 2: every term keeps v_theta = Omega r (bin means at t = 4 pi) — " in text
    )
    assert "Figs 3 and 5" not in text  # judged in their own setting (the figs cell)
    assert "*The disagreement is investigated in docs/investigations.md#tables-iii-iv.*" in text
    assert "Runs that stopped early: TVT nr=22 fb: density out of band." in text


def test_the_layout_readings_render_their_table_and_verdicts() -> None:
    low, high = rr.paper.FIG3_ANGULAR_MOMENTUM_AXIS
    rows = [{"nr": 44, "ours": high + 0.1, "centre_ring": (low + high) / 2}]
    text = render.cell_markdown("rigid-rotation-table-II", CellResult(tuple(rr.readings_blocks(rows))))
    assert (
        "| nr | L(0), fluid rings 1..nr (default) | L(0), centre counted as ring 1 (--centre-is-ring) |"
        in text
    )
    assert f"| 44 | {high + 0.1:.4g} | {(low + high) / 2:.4g} |" in text
    assert (
        f"**Verdict: differs** — Fig. 3's level of L (axis {low:g}–{high:g} at nr = 44), the default reading"
        in text
    )
    assert "**Verdict: agrees** — Fig. 3's level of L" in text and "the centre-is-ring reading" in text
    assert "docs/investigations.md#angular-momentum-level" in text
    # the investigation is cited for the default's level only
    inside = [{"nr": 44, "ours": (low + high) / 2, "centre_ring": low - 0.1}]
    (_, block) = rr.readings_blocks(inside)
    assert isinstance(block, Verdicts) and block.investigated is None
    assert (
        rr.readings_blocks([{"nr": 22, "ours": 1.7, "centre_ring": 1.4}])[1:] == []
    )  # no nr = 44: no verdict


def test_the_viscosity_section_renders_its_table_and_says_why_no_verdict() -> None:
    rows = [
        {"term": "morris", "nu": 0.005, "status": "ok", "re": 0.1, "r": 0.2, "l_drift": 1e-3},
        {"term": "morris", "nu": 0.02, "status": "ok", "re": 0.05, "r": 0.3, "l_drift": 2e-3},
    ]
    text = render.cell_markdown(
        "rigid-rotation-viscosity", CellResult(tuple(rr.sensitivity_blocks(rows, math.pi)))
    )
    assert text.startswith("### Sensitivity to the viscosity (not in the scan)\n")
    assert "fixed wall, to t = 3.142." in text
    assert "| term | nu (m^2/s) | run | max RE at the end | r of max RE (m) | max rel. change of L |" in text
    assert "| morris | 0.005 | ok | 0.1 | 0.2 | 0.001 |" in text
    assert "Measured: morris: max RE ~ nu^-0.50 over nu = 0.005..0.02; it falls as nu rises" in text
    assert "*No verdict: the paper gives no viscosity for the rigid rotation and no claim about it.*" in text


@pytest.mark.parametrize("mode", ["quick", "full"])
def test_the_estimates_ask_the_scene_for_each_run_with_the_backend(mode: str) -> None:
    cells = {cell.name: cell for cell in rr.cells()}
    scene = rr.rigid_rotation.RigidRotation()
    eos, delta_rho = rr.EOS_SETTINGS["III"]
    plan = [
        rr.PaperParams(viscous_term=t, n_rings=n, boundary_kind=w, eos=eos, delta_rho=delta_rho)
        for t, n, w in rr._plan(mode)
    ]
    assert len(plan) == (3 if mode == "quick" else 18)
    for backend in ("numpy", "reference"):
        expected = sum(runs.estimated_seconds(scene, p, backend) for p in plan)
        assert cells["rigid-rotation-table-III"].estimated_seconds(mode, backend) == pytest.approx(expected)
    # the reference backend is the slow one: the estimate follows the backend
    viscosity = cells["rigid-rotation-viscosity"]
    assert viscosity.estimated_seconds(mode, "reference") > viscosity.estimated_seconds(mode, "numpy") > 0


def test_table_helpers_match_the_paper_rows() -> None:
    cells = rr.paper_cells("II")
    assert ("monaghan", 22, "fixed") in cells and ("morris", 88, "moving") in cells
    assert len(rr.paper_cells("IV")) == 9
    assert rr.EOS_SETTINGS["III"] == ("tait", 0.0)


@pytest.mark.parametrize(
    ("kwargs", "match"),
    [
        ({"n_rings": 1}, "--n-rings must be >= 2"),
        ({"dx": 0.3}, "--dx must be 0 or radius / n_rings"),
        ({"boundary_kind": "sliding"}, "--boundary-kind must be one of"),
        ({"viscous_term": "foo"}, "--viscous-term must be one of"),
        ({"nu": -1.0}, "--nu must be >= 0"),
    ],
)
def test_bad_parameters_name_the_option(tmp_path, kwargs, match) -> None:
    with pytest.raises(ValueError, match=match):
        rr.run(rr.Params(**kwargs), tmp_path)


def _made_for(table: str, model: str, re: float, re_centre: float) -> RotationResult:
    """A hand-made nr = 22 fixed-wall run in ``table``'s setting with both readings of max RE."""
    made = _made(model, re=re)
    eos_key, delta_rho = rr.EOS_SETTINGS[table]
    made.eos, made.delta_rho = eos_key, delta_rho
    made.max_relative_error_with_centre = re_centre
    return made


def test_tables_iii_and_iv_give_both_readings_and_name_the_closer_one() -> None:
    """Table IV's printed nr = 22 values: MCGVT 0.578, MVT 0.916, TVT 0.982.
    Left out 1/10 of them, counted within 10 %: both readings are judged
    (differs, agrees) and the counted one is named closer."""
    printed = {"monaghan": 0.578, "morris": 0.916, "takeda": 0.982}
    made = [_made_for("IV", m, re=v / 10, re_centre=v * 1.1) for m, v in printed.items()]
    blocks = rr.table_blocks("IV", made)
    text = render.cell_markdown("rigid-rotation-table-IV", CellResult(tuple(blocks)))
    claims = [(v.claim, v.verdict) for b in blocks if isinstance(b, Verdicts) for v in b.items]
    assert claims == [
        ("Table IV: max RE at t = 4 pi as printed (centre particle left out)", DIFFERS),
        ("Table IV: max RE at t = 4 pi as printed (centre particle counted)", AGREES),
    ]
    assert "The reading closer to the paper's printed max RE: the centre particle counted" in text
    assert "off by a factor 10 on average with it left out, 1.1 with it counted, over 3 cell(s)" in text
    # the other way round: left out within 10 %, counted 10 times off
    flipped = [_made_for("IV", m, re=v * 1.1, re_centre=v * 10) for m, v in printed.items()]
    assert rr.better_reading(rr.table_rows("IV", flipped)).startswith(
        "The reading closer to the paper's printed max RE: the centre particle left out"
    )
    # both readings the same (the centre particle drifted away from the maximum): said so
    same = [_made_for("IV", m, re=v, re_centre=v) for m, v in printed.items()]
    assert rr.better_reading(rr.table_rows("IV", same)).startswith(
        "The two readings of max RE give the same values here"
    )
    # Table II keeps one reading (the centre left out), with no sentence
    assert "closer" not in render.cell_markdown(
        "rigid-rotation-table-II", CellResult(tuple(rr.table_blocks("II", [_made("monaghan")])))
    )


def _figs_row(model: str, l_drift: float, k_drift: float, wall: str = "off") -> dict[str, object]:
    return {
        "key": model,
        "model": rr.paper.PAPER_NAMES[model],
        "nr": 44,
        "bc": "fb",
        "wall_viscosity": wall,
        "status": "ok",
        "l_drift": l_drift,
        "k_drift": k_drift,
    }


def test_figs_3_and_5_verdicts_flip_at_their_thresholds() -> None:
    """Fig. 3 agrees when MCGVT's change of L is below L_CONSTANT and every other
    term's above it; Fig. 5 likewise for K with K_CONSTANT."""
    lo_l, lo_k = rr.L_CONSTANT / 2, rr.K_CONSTANT / 2
    hi_l, hi_k = rr.L_CONSTANT * 2, rr.K_CONSTANT * 2
    rows = [
        _figs_row("monaghan", lo_l, lo_k),
        _figs_row("morris", hi_l, hi_k),
        _figs_row("takeda", hi_l, hi_k),
    ]
    found = rr.figs_verdicts(rows)
    assert [(v.claim, v.verdict) for v in found] == [
        ("Fig. 3 (nr = 44, fb, wall viscosity off): only MCGVT keeps L constant", AGREES),
        ("Fig. 5 (nr = 44, fb, wall viscosity off): only MCGVT keeps K constant", AGREES),
    ]
    assert "constant means below 0.0001" in found[0].evidence
    # MCGVT over the threshold, or one other term under it: not reproduced
    drifting = [_figs_row("monaghan", hi_l, lo_k), *rows[1:]]
    assert [v.verdict for v in rr.figs_verdicts(drifting)] == [NOT_REPRODUCED, AGREES]
    one_constant = [*rows[:2], _figs_row("takeda", hi_l, lo_k)]
    assert [v.verdict for v in rr.figs_verdicts(one_constant)] == [AGREES, NOT_REPRODUCED]
    # a run that stopped early is not judged; without MCGVT there is nothing to judge
    assert rr.figs_verdicts([{**rows[0], "status": "blow-up at t = 1"}, *rows[1:]]) == []


def test_the_figs_runs_are_without_wall_viscosity_and_the_tables_with_it() -> None:
    assert rr.FIGS_WALL_VISCOSITY == "off" and rr.TABLE_WALL_VISCOSITY == "on"
    quick, full = rr.figs_runs("quick"), rr.figs_runs("full")
    assert {(p.viscous_term, p.n_rings) for p in quick} == {(t, 44) for t in rr.QUICK_TERMS}
    assert {p.n_rings for p in full} == {44, 88}
    assert all(p.wall_viscosity == "off" and p.end_time == PAPER_END for p in quick + full)
    assert all((p.eos, p.delta_rho) == rr.EOS_SETTINGS["II"] for p in quick + full)


def test_rotation_figure_names_the_paper_marker_only_when_it_draws_one(
    tmp_path: pathlib.Path, monkeypatch: pytest.MonkeyPatch
) -> None:
    import matplotlib

    matplotlib.use("Agg")
    from matplotlib.figure import Figure

    from sphref.study.rotation_runs import plot_runs

    legends: list[list[str]] = []
    original = Figure.savefig

    def save_and_read_legends(fig: Figure, *args: object, **kwargs: object) -> None:
        texts = [ax.get_legend() for ax in fig.axes]
        legends.append([t.get_text() for legend in texts if legend is not None for t in legend.get_texts()])
        original(fig, *args, **kwargs)

    monkeypatch.setattr(Figure, "savefig", save_and_read_legends)
    plot_runs([_made("monaghan")], tmp_path / "without.png", paper_points=[None])
    plot_runs([_made("monaghan")], tmp_path / "with.png", paper_points=[(0.941, 0.00328)])
    without, with_point = legends
    assert "max RE printed by the paper" not in without
    assert "max RE printed by the paper" in with_point
