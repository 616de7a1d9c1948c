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
"""

from __future__ import annotations

import json
import math

import pytest

from analytic import rigid_rotation as continuum
from sphref.study import rigid_rotation as rr
from sphref.study.rotation_runs import angular_momentum_drift

FREE_DISC = dict(
    n_rings=6,
    end_time=0.3,
    viscosity=0.1,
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
    for name in ("config.json", "timeseries.csv", "snapshots.npz", "status.json", "rotation.png"):
        assert (tmp_path / name).exists(), name
    assert json.loads((tmp_path / "config.json").read_text())["dx"] == pytest.approx(1 / 6)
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
    text = rr.table_markdown("II", [result])
    assert "blow-up at t" in text and "Runs that stopped early" in text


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
        ({"viscosity": -1.0}, "--viscosity must be >= 0"),
    ],
)
def test_bad_parameters_name_the_option(tmp_path, kwargs, match) -> None:
    with pytest.raises(ValueError, match=match):
        rr.run(rr.Params(**kwargs), tmp_path)
