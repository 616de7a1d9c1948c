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

import itertools
import json

import numpy as np
import pytest

from analytic import spin_down as exact
from sphref.output import RunRecord
from sphref.study import spin_down as sd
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
    with np.load(tmp_path / "snapshots.npz") as data:
        assert data["t"][0] == pytest.approx(params.start_time)
        fluid = ~data["is_boundary"]
        x, y, vx, vy = (data[k][0] for k in ("x", "y", "vx", "vy"))
        assert np.all(vx[~fluid] == 0) and np.all(vy[~fluid] == 0)  # the wall is at rest
        r = np.hypot(x[fluid], y[fluid])
        speed = np.hypot(vx[fluid], vy[fluid])
        expected = exact.tangential_velocity(
            r, params.start_time, radius=sd.wall_radius(params), nu=params.viscosity
        )
        # same numbers, up to the rounding of the polar-to-Cartesian split
        np.testing.assert_allclose(speed, expected, rtol=1e-12, atol=1e-15)
    assert result.run.ok
    assert result.wall_radius == pytest.approx(1.0 + 0.5 / 6)
    # spinning down: kinetic energy falls monotonically over the outputs
    assert all(b < a for a, b in itertools.pairwise(result.run.kinetic_energy))
    for name in ("config.json", "timeseries.csv", "snapshots.npz", "status.json", "spin_down.png"):
        assert (tmp_path / name).exists(), name
    assert json.loads((tmp_path / "config.json").read_text())["start_time"] == pytest.approx(0.1)
    json.dumps(result.as_dict())
    again = sd.load(tmp_path)
    assert again.rms_error == result.rms_error and again.run.kinetic_energy == result.run.kinetic_energy
    # a sweep's row measures the same profile error (sphref.sweep.measures)
    measured = measures("spin-down", RunRecord.load(tmp_path))
    assert measured == {"profile_error_rms": result.rms_error, "profile_error_max": result.max_error}


def test_comparison_markdown_and_plot(morris_runs, tmp_path) -> None:
    text = sd.comparison_markdown(morris_runs)
    assert "MVT" in text and "falls" in text and "Paper (Fig. 6)" in text
    path = sd.plot_profiles(morris_runs, tmp_path / "p.png")
    assert path.stat().st_size > 1000


@pytest.mark.parametrize(
    ("kwargs", "match"),
    [
        ({"viscosity": 0.0}, "--viscosity must be > 0"),
        ({"start_time": 2.0}, "--start-time must be < --end-time"),
        ({"start_time": 0.0}, "--start-time must be > 0"),
        ({"wall_offset": 5.0}, "--wall-offset must be <= --boundary-rows"),
        ({"n_rings": 1}, "--n-rings must be >= 2"),
    ],
)
def test_bad_parameters_name_the_option(tmp_path, kwargs, match) -> None:
    with pytest.raises(ValueError, match=match):
        sd.run(sd.Params(**kwargs), tmp_path)
