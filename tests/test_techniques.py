"""Initial relaxation and density re-initialisation (sphref.techniques), each
on a case whose answer is known exactly.

Cost: a few seconds. Command: ``python -m pytest tests/test_techniques.py``.
"""

from __future__ import annotations

import json
import math

import numpy as np
import pytest
from _solver_helpers import snapshot_arrays as _snapshots

from sphref import diagnostics, eos, layouts, particles, techniques, viscosity
from sphref.backends.reference import ReferenceBackend
from sphref.boundaries import Wall
from sphref.scenes import run_scene
from sphref.scenes import vortex_pair as vp
from sphref.solver import Physics, Simulation


def _lattice_sim(
    u: float, v: float, *, side: float = 4.0, dx: float = 0.2, rows: int = 0, rho=None
) -> Simulation:
    """A square lattice (no walls unless ``rows``) moving uniformly at ``(u, v)``, ``rho = rho_ref``."""
    layout = layouts.square(side, dx, boundary_rows=rows)
    p = particles.from_layout(layout, 1.0, np.full(layout.n_particles, u), np.full(layout.n_particles, v))
    if rows:
        p.vx[p.boundary] = 0.0
        p.vy[p.boundary] = 0.0
    if rho is not None:
        p.rho[:] = rho(p.x, p.y)
    h = 1.33 * dx
    physics = Physics(h=h, eos=eos.make("tait", 5.0), viscous=viscosity.make("morris", 0.1))
    walls = [Wall(p.boundary, "fixed")] if rows else []
    return Simulation(p, physics, walls=walls)


def test_relaxation_of_a_force_free_flow_follows_the_exact_damping_law():
    # Uniform velocity, rho = rho_ref (P = 0), no walls: every force is exactly
    # zero (v_ab = 0, P = 0), so only the damping acts and, with the constant
    # step dt = CFL h / c, K_k = K0 exp(-2 k dt / tau) after k steps. The first
    # k with K_k < K0/10 is ceil(tau ln 10 / (2 dt)); the particles drift by
    # U dt sum_{j<k} exp(-j dt / tau). Round-off tolerance: 1e-12 relative.
    u, v, tau = 0.3, -0.4, 0.05
    sim = _lattice_sim(u, v)
    dt, criterion = sim.next_dt()
    assert criterion == "sound"
    x0 = sim.particles.x.copy()
    ke0 = diagnostics.kinetic_energy(sim.particles)

    def state(x, y):
        return np.full(x.shape, u), np.full(x.shape, v), np.ones(x.shape)

    result = techniques.relax(sim, tau, state)
    expected_steps = math.ceil(tau * math.log(10.0) / (2.0 * dt))
    assert result.steps == expected_steps
    assert result.reached
    assert result.kinetic_energy_start == pytest.approx(ke0, rel=1e-14)
    assert result.kinetic_energy_end == pytest.approx(
        ke0 * math.exp(-2 * expected_steps * dt / tau), rel=1e-12
    )
    assert result.kinetic_energy_end < 0.1 * ke0 <= result.kinetic_energy_end * math.exp(2 * dt / tau)
    drift = u * dt * sum(math.exp(-j * dt / tau) for j in range(expected_steps))
    np.testing.assert_allclose(sim.particles.x - x0, drift, rtol=1e-12)
    # the flow is re-imposed and the clock reset
    assert sim.t == 0.0 and sim.step_count == 0
    np.testing.assert_array_equal(sim.particles.vx, u)
    np.testing.assert_array_equal(sim.particles.vy, v)


def test_relaxation_of_a_fluid_at_rest_does_nothing():
    sim = _lattice_sim(0.0, 0.0)
    x0 = sim.particles.x.copy()
    result = techniques.relax(sim, 1.0, techniques.interpolated_state(sim.particles))
    assert result.steps == 0 and result.reached and result.kinetic_energy_start == 0.0
    np.testing.assert_array_equal(sim.particles.x, x0)


def test_interpolated_state_is_exact_for_linear_fields():
    sim = _lattice_sim(0.0, 0.0, rho=lambda x, y: 1.0 + 0.01 * x - 0.02 * y)
    p = sim.particles
    p.vx[:] = 0.1 + 0.2 * p.x
    p.vy[:] = -0.3 * p.y
    state = techniques.interpolated_state(p)
    rng = np.random.default_rng(1)
    x, y = rng.uniform(-1.9, 1.9, 50), rng.uniform(-1.9, 1.9, 50)
    vx, vy, rho = state(x, y)
    np.testing.assert_allclose(vx, 0.1 + 0.2 * x, atol=1e-13)
    np.testing.assert_allclose(vy, -0.3 * y, atol=1e-13)
    np.testing.assert_allclose(rho, 1.0 + 0.01 * x - 0.02 * y, atol=1e-13)


def test_relaxed_vortex_pair_restarts_from_the_exact_field_on_moved_particles(tmp_path):
    # The scene supplies its exact initial field, so after relaxation the
    # t = 0 velocities are the superposed pair field at the relaxed positions
    # (to round-off), the particles have moved, and K fell below K0/10.
    params = vp.Params(
        dx=0.5, end_time=0.1, relax=True, relax_damping_time=0.3, output_interval=0.1, snapshot_interval=0.1
    )
    result = run_scene(vp.VortexPair(), params, tmp_path)
    assert result.ok
    config = json.loads((tmp_path / "config.json").read_text())
    assert config["relax_reached_threshold"] is True
    assert config["relax_kinetic_energy_end"] < 0.1 * config["relax_kinetic_energy_start"]
    assert config["relax_state"] == "scene's exact initial field"
    assert config["relax_rms_displacement"] > 0.01 * params.dx
    snap = _snapshots(tmp_path)
    fluid = ~snap["is_boundary"]
    x, y = snap["x"][0][fluid], snap["y"][0][fluid]
    vx, vy = vp.pair_velocity(x, y, params)
    np.testing.assert_allclose(snap["vx"][0][fluid], vx, rtol=0, atol=1e-15)
    np.testing.assert_allclose(snap["vy"][0][fluid], vy, rtol=0, atol=1e-15)
    layout = layouts.circle(params.domain_size, params.dx, boundary_rows=4, even=True)
    assert np.max(np.hypot(x - layout.x[~layout.is_boundary], y - layout.y[~layout.is_boundary])) > 0.0


def test_reinitialisation_every_step_of_a_uniform_lattice_at_rest_changes_nothing():
    # At rest with rho = rho_ref everywhere nothing moves; MLS reproduces the
    # constant density at every particle (first-order consistency), so the
    # densities stay 1 to round-off through five re-initialisations.
    sim = _lattice_sim(0.0, 0.0, rows=4)
    reinit = techniques.DensityReinitialisation(1)
    result = sim.run(1.0, max_steps=5, after_step=[reinit])
    assert result.ok and result.steps == 5
    assert reinit.count == 5 and reinit.shepard_fallbacks == 0
    np.testing.assert_allclose(sim.particles.rho, 1.0, rtol=0, atol=1e-13)
    np.testing.assert_allclose(sim.particles.vx, 0.0, atol=1e-13)


def test_reinitialisation_keeps_a_linear_density_and_refreshes_the_right_hand_side():
    # MLS is exact for a linear density field (any positions, any masses; the
    # boundary rows carry the field too, as neighbours); boundary densities are
    # not updated (their own MLS sums would lack the dropped boundary-boundary
    # pairs and differ); after re-initialisation the stored
    # right-hand side is the one of the new state (compared with a fresh
    # evaluation, to round-off).
    def linear(x, y):
        return 1.0 + 0.01 * x + 0.02 * y

    sim = _lattice_sim(0.0, 0.0, rows=4, rho=linear)
    p = sim.particles
    rng = np.random.default_rng(7)
    p.x[p.fluid] += rng.uniform(-0.03, 0.03, p.n_fluid)  # disordered fluid positions
    p.rho[:] = linear(p.x, p.y)
    before = p.rho.copy()
    techniques.reinitialise_density(sim)
    np.testing.assert_allclose(p.rho[p.fluid], before[p.fluid], rtol=1e-12)
    np.testing.assert_array_equal(p.rho[p.boundary], before[p.boundary])
    rhs = ReferenceBackend(sim.physics.h, sim.physics.eos, sim.physics.viscous)
    drho, ax, ay = rhs.evaluate(p.x, p.y, p.vx, p.vy, p.rho, p.mass, sim.neighbours.i, sim.neighbours.j)
    f = p.fluid
    np.testing.assert_allclose(sim.ax[f], ax[f], rtol=1e-12, atol=1e-12 * np.max(np.abs(ax)))
    np.testing.assert_allclose(sim.drho[f], drho[f], rtol=1e-12, atol=1e-12 * np.max(np.abs(drho)))


def test_reinitialisation_schedule():
    sim = _lattice_sim(0.0, 0.0)
    reinit = techniques.DensityReinitialisation(3)
    sim.run(1.0, max_steps=7, after_step=[reinit])
    assert reinit.count == 2  # steps 3 and 6


@pytest.mark.parametrize(
    "call, name",
    [
        (
            lambda sim: techniques.relax(sim, 0.0, techniques.interpolated_state(sim.particles)),
            "damping_time",
        ),
        (
            lambda sim: techniques.relax(
                sim, 1.0, techniques.interpolated_state(sim.particles), fraction=1.5
            ),
            "fraction",
        ),
        (
            lambda sim: techniques.relax(sim, 1.0, techniques.interpolated_state(sim.particles), max_steps=0),
            "max_steps",
        ),
        (lambda sim: techniques.DensityReinitialisation(0), "every"),
    ],
)
def test_bad_input_names_the_parameter(call, name):
    sim = _lattice_sim(0.1, 0.0)
    with pytest.raises(ValueError, match=name):
        call(sim)


def test_scene_options_are_validated():
    with pytest.raises(ValueError, match="--reinit-every"):
        vp.VortexPair().validate(vp.Params(dx=0.5, reinit_every=-1))
    with pytest.raises(ValueError, match="--relax-damping-time"):
        vp.VortexPair().validate(vp.Params(dx=0.5, relax=True, relax_damping_time=0.0))
