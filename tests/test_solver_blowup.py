"""Each blow-up condition stops a run with a one-line reason (time, step,
what), and what was written before stays written."""

import json

import numpy as np
from _solver_helpers import physics, small_vortex_simulation

from sphref import layouts, particles, solver
from sphref.output import RunRecord
from sphref.scenes import lamb_oseen


def _one_line(blow_up):
    text = str(blow_up)
    assert "\n" not in text and text.startswith(f"blow-up at t={blow_up.t:.6g} (step {blow_up.step}):")
    return text


def test_non_finite_value_stops_the_run():
    sim = small_vortex_simulation()

    def poison(s):
        if s.step_count == 3:
            s.particles.vx[5] = np.nan  # as an overflow would leave it

    result = sim.run(1.0, output_times=np.arange(0, 1.0, sim.physics.h / 5 * 0.125 * 0.999), on_output=poison)
    assert result.blow_up is not None and result.blow_up.step == 4
    assert "non-finite" in _one_line(result.blow_up) and result.blow_up.kind == "non-finite"


def test_huge_finite_values_are_named_not_crashed_on():
    # two finite speeds of 1e308 overflow the cheap sum test; the check must still
    # give a one-line reason (it once looked for a non-finite entry that was not there)
    sim = small_vortex_simulation()
    sim.particles.vx[3] = sim.particles.vx[4] = 1e308
    blow_up = sim.check()
    assert blow_up is not None
    assert "vx overflows float64" in _one_line(blow_up) and "particle 3" in str(blow_up)
    assert blow_up.kind == "non-finite"


def test_density_outside_band_stops_the_run():
    # a swirl in a box starts at uniform density; the density settles by ~(v/c)^2 ~ 1e-3
    # and leaves a 1e-4 band
    sim = small_vortex_simulation(limits=solver.Limits(density_band=(1.02 - 1e-4, 1.02 + 1e-4)))
    result = sim.run(1.0)
    assert result.blow_up is not None and 0 < result.blow_up.step < 100
    assert "density" in _one_line(result.blow_up) and result.blow_up.kind == "density band"


def test_particle_leaving_the_domain_stops_the_run():
    layout = layouts.square(1.0, 0.1, boundary_rows=0)
    p = particles.from_layout(layout, 1.0, 1.0, 0.0)  # uniform flow to +x, no walls
    box = (layout.x.min() - 0.05, layout.x.max() + 0.05, -1.0, 1.0)
    sim = solver.Simulation(p, physics(0.1), limits=solver.Limits(domain=box))
    result = sim.run(1.0)
    # dt = 0.125 * 0.133 / 5 = 0.003325: the right column crosses x_max + 0.05 after 16 steps
    assert result.blow_up is not None and result.blow_up.step == 16
    assert "left the domain" in _one_line(result.blow_up) and result.blow_up.kind == "escaped"


def test_kinetic_energy_growth_stops_the_run():
    # fluid at rest but compressed above rho_ref with no walls: the Tait pressure pushes it apart
    layout = layouts.square(1.0, 0.1, boundary_rows=0)
    p = particles.from_layout(layout, 1.1)
    sim = solver.Simulation(p, physics(0.1), limits=solver.Limits(max_kinetic_energy=1e-6))
    result = sim.run(1.0)
    assert result.blow_up is not None and result.blow_up.step >= 1
    assert "kinetic energy" in _one_line(result.blow_up) and result.blow_up.kind == "energy growth"


def test_blown_up_scene_keeps_outputs(tmp_path):
    params = lamb_oseen.Params(
        domain="square",
        domain_size=4.8,
        dx=0.2,
        end_time=1.0,
        output_interval=0.05,
        density_band=0.002,
        initial_density="uniform",
    )
    result = lamb_oseen.run(params, tmp_path)
    assert result.blow_up is not None
    rows = (tmp_path / "timeseries.csv").read_text().splitlines()
    assert len(rows) >= 2  # header and at least t = 0
    last_t = float(rows[-1].split(",")[0])
    assert last_t <= result.blow_up.t
    status = json.loads((tmp_path / "status.json").read_text())
    assert status["status"] == "blew-up" and status["reason"] == str(result.blow_up)
    # the blow-up as data beside its sentence: a reader never parses the reason
    blow_up = result.blow_up
    assert status["blow_up"] == {"t": blow_up.t, "step": blow_up.step, "kind": blow_up.kind}
    record = RunRecord.load(tmp_path)
    assert record.blow_up_kind == blow_up.kind and record.blow_up_t == blow_up.t
    assert (tmp_path / "max_speed.png").stat().st_size > 0
