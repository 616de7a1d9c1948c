"""Guards before the machine runs out (rows 5, 6, 9, 13 of issue 12): the cost
estimate from parameters, the time-step check during a run, the oracle's
input checks and its chunked pair search."""

from __future__ import annotations

import dataclasses
import math
import tracemalloc

import numpy as np
import pytest
from _solver_helpers import small_vortex_simulation

from sphref import guards, kernel, neighbours, viscosity
from sphref.scenes import lamb_oseen, rigid_rotation


def test_estimate_matches_the_built_scene():
    """The closed-form particle count is that of the layout to < 1 %, and the
    pair estimate that of the neighbour list to < 10 % (the lattice is not a
    continuum at the support's edge, and the walls drop boundary-boundary pairs)."""
    scene = lamb_oseen.LambOseen()
    params = lamb_oseen.Params(domain_size=12.4, dx=0.2)
    est = scene.estimate(params, "numpy")
    assert est is not None
    setup = scene.build(params)
    assert abs(est.particles / setup.particles.n - 1) < 0.01
    h = params.h_over_dx * params.dx
    i, _ = neighbours.pairs_within(setup.particles.x, setup.particles.y, kernel.support_radius(h) + 0.2 * h)
    assert abs(est.pairs / i.size - 1) < 0.1
    assert est.steps == pytest.approx(10.0 / (0.125 * h / 5.0))


def test_run_time_is_announced_only_above_a_minute():
    base = dict(h=0.1, dx=0.075, skin=0.02, sound_speed=5.0, nu=0.1, cfl=0.125, output_interval=0.1)
    short = guards.estimate(particles=1000, duration=1.0, snapshot_interval=1.0, backend="numba", **base)
    assert short.seconds < guards.ANNOUNCE_SECONDS and guards.announcement(short) is None
    long = guards.estimate(particles=1e6, duration=10.0, snapshot_interval=1.0, backend="numpy", **base)
    line = guards.announcement(long)
    assert line is not None and line.startswith("estimated run time ") and "particles" in line
    for backend, rate in guards.SECONDS_PER_PARTICLE_STEP_BY_BACKEND.items():
        other = guards.estimate(particles=1e6, duration=10.0, snapshot_interval=1.0, backend=backend, **base)
        output = 1e6 * (101 * guards.SECONDS_PER_PARTICLE_ROW + 11 * guards.SECONDS_PER_PARTICLE_SNAPSHOT)
        assert other.seconds == pytest.approx(long.steps * (guards.SECONDS_PER_STEP + 1e6 * rate) + output)
        assert dataclasses.replace(other, seconds=long.seconds) == long  # only the run time differs


def test_the_one_cost_model_counts_the_density_reinitialisation_and_refuses_an_unknown_backend():
    plain = guards.run_seconds(1e4, 1e3, "numpy")
    assert plain == pytest.approx(1e3 * (guards.SECONDS_PER_STEP + 1e4 * 1.32e-6))
    every_10 = guards.run_seconds(1e4, 1e3, "numpy", reinit_every=10)
    assert every_10 / plain == pytest.approx(guards.REINIT_EVERY_10_FACTOR)
    assert guards.run_seconds(1e4, 1e3, "numpy", reinit_every=20) < every_10
    with pytest.raises(ValueError, match="backend must be one of numpy, reference, numba, got 'gpu'"):
        guards.run_seconds(1e4, 1e3, "gpu")


def test_refusal_names_the_memory_limit_given():
    scene = rigid_rotation.RigidRotation()
    est = scene.estimate(rigid_rotation.Params(n_rings=2000), "numpy")
    assert est is not None
    with pytest.raises(guards.Refused, match=r"--n-rings 2000.*above the limit 0.5 GiB"):
        guards.refuse_if_too_big(est, size_options="--n-rings 2000", step_options={}, memory_limit=2**29)


@pytest.mark.parametrize(
    "dt, t, expected",
    [
        (0.0, 0.0, "not positive and finite"),
        (math.nan, 0.0, "not positive and finite"),
        (-1e-3, 0.0, "not positive and finite"),
        (1e-300, 1.0, "does not advance"),
        (1e-9, 0.0, "would need ~1e+10 steps"),
        (1e-3, 0.0, None),
    ],
)
def test_check_time_step(dt, t, expected):
    reason = guards.check_time_step(dt, "force", t, 10.0, 0)
    assert (reason is None) if expected is None else (expected in str(reason))


def test_a_step_that_cannot_finish_stops_the_run_like_a_blow_up():
    """Row 6: a time step of 1e-12 s would take 1e11 steps to t = 0.1: stopped at once."""
    sim = small_vortex_simulation(fixed_dt=1e-12)
    result = sim.run(0.1)
    assert result.blow_up is not None and result.steps == 0
    assert "would need" in result.blow_up.what and "above the limit" in result.blow_up.what


def _cloud(n: int, seed: int = 0) -> dict:
    rng = np.random.default_rng(seed)
    return dict(
        positions=rng.random((n, 2)),
        velocities=rng.random((n, 2)),
        masses=np.ones(n),
        densities=1 + 0.1 * rng.random(n),
    )


def test_oracle_takes_numpy_scalars_as_their_value_and_refuses_strings():
    """Row 9: h = float32(0.2) is the number float(float32(0.2)); float16 is finite; "0.2" is refused."""
    c = _cloud(60)
    args = (c["positions"], c["velocities"], c["masses"], c["densities"], 0.1)
    h32 = np.float32(0.2)
    np.testing.assert_array_equal(
        viscosity.acceleration("morris", *args, h32), viscosity.acceleration("morris", *args, float(h32))
    )
    assert np.all(np.isfinite(viscosity.acceleration("morris", *args, np.float16(0.001))))
    with pytest.raises(ValueError, match=r"h must be a number, got '0.2'"):
        viscosity.acceleration("morris", *args, "0.2")


def test_chunked_pair_search_gives_the_whole_list_in_order():
    x, y = _cloud(400)["positions"].T.copy()
    for h in (0.05, 0.2, 1e6):
        i, j = neighbours.pairs_within(x, y, kernel.support_radius(h))
        pieces = list(viscosity.half_pairs_in_chunks(x, y, kernel.support_radius(h), 1000))
        assert all(a.size == 1000 for a, _ in pieces[:-1])
        np.testing.assert_array_equal(np.concatenate([a for a, _ in pieces]), i)
        np.testing.assert_array_equal(np.concatenate([b for _, b in pieces]), j)


def test_chunked_pair_search_memory_stays_bounded_with_every_pair_in_one_support():
    """Row 13: 1500 particles all within one support (h = 1e6) hold 1.1e6
    pairs, 18 MB as one index list; searched in chunks of 50000 pairs the
    traced peak stays below half of that (measured 4.1 MB)."""
    x, y = _cloud(1500)["positions"].T.copy()
    tracemalloc.start()
    try:
        total = sum(
            a.size for a, _ in viscosity.half_pairs_in_chunks(x, y, kernel.support_radius(1e6), 50_000)
        )
        peak = tracemalloc.get_traced_memory()[1]
    finally:
        tracemalloc.stop()
    assert total == 1500 * 1499 // 2
    assert peak < 16 * total / 2, peak


def test_a_run_estimated_over_a_minute_says_so_at_its_start(tmp_path, monkeypatch):
    """The line comes from the estimate of the scene's options (here the
    threshold is lowered so that a run of a fraction of a second crosses it)."""
    from sphref.scenes import run_scene

    params = lamb_oseen.Params(domain="square", domain_size=4.8, dx=0.2, end_time=0.1, output_interval=0.1)
    est = lamb_oseen.LambOseen().estimate(params, "numpy")
    assert est is not None
    monkeypatch.setattr(guards, "ANNOUNCE_SECONDS", est.seconds / 2)
    said: list[str] = []
    run_scene(lamb_oseen.LambOseen(), params, tmp_path, log=said.append)
    assert said == [f"lamb-oseen: estimated run time {guards.format_range(est.seconds)} ({est.summary()})"]
    monkeypatch.setattr(guards, "ANNOUNCE_SECONDS", est.seconds * 2)
    said.clear()
    run_scene(lamb_oseen.LambOseen(), params, tmp_path / "again", log=said.append)
    assert said == []
