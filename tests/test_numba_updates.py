"""The Numba backend's compiled step work against the NumPy it replaces:
the leap-frog's updates (the same bits as the NumPy backends', both from
:mod:`sphref.leapfrog`), the equation of state compiled from
:mod:`sphref.eos` (the same bits), the neighbour list's displacement test, and
the blow-up check's one-pass proof (``clearly_sound``), which must never
clear a state that :meth:`Simulation.check` stops.
"""

from __future__ import annotations

import os

import numpy as np
import pytest
from _extras import need
from _solver_helpers import physics, vortex_state

from sphref import backends, boundaries, eos, equations, layouts, neighbours, solver

numba = need("numba")
numba_backend = pytest.importorskip("sphref.backends.numba_backend")
numba_kernels = pytest.importorskip("sphref.backends.numba_kernels")


def _arrays(n: int, seed: int = 3) -> tuple[np.ndarray, np.ndarray]:
    rng = np.random.default_rng(seed)
    return rng.normal(size=n) * 10.0 ** rng.integers(-8, 8, size=n), rng.normal(size=n)


def _rhs() -> backends.Backend:
    return numba_backend.NumbaBackend(0.1, eos.make("tait", 5.0), None, threads=2)


def _numpy() -> backends.Backend:
    return backends.make("numpy", 0.1, eos.make("tait", 5.0), None)


@pytest.mark.parametrize("n", [0, 1, 7, 1000, 65_537])
def test_updates_give_the_bits_of_the_numpy_backend(n):
    updates, numpy_updates = _rhs(), _numpy()
    value, rate = _arrays(n)
    dt = 0.0123456789
    assert updates.max_squared_norm(value, rate) == numpy_updates.max_squared_norm(value, rate)
    rng = np.random.default_rng(n)
    fields = [rng.normal(size=n) for _ in range(8)]  # x, y, vx, vy, rho, ax, ay, drho
    # the compiled step updates x, y, vx, vy, rho in place: each side gets its own copies
    mine_state, theirs_state = [f.copy() for f in fields[:5]], [f.copy() for f in fields[:5]]
    mine = updates.kick_drift_predict(*mine_state, *fields[5:], dt)
    theirs = numpy_updates.kick_drift_predict(*theirs_state, *fields[5:], dt)
    assert all(half is given for half, given in zip(mine[0], mine_state[2:], strict=True))
    got_all = mine_state[:2] + [*mine[0], *mine[1]]
    want_all = theirs_state[:2] + [*theirs[0], *theirs[1]]
    for got, want in zip(got_all, want_all, strict=True):
        assert np.array_equal(got, want)
    rates = tuple(fields[5:])
    final_mine = updates.final_kick(mine[0], rates, dt)
    final_theirs = numpy_updates.final_kick(theirs[0], rates, dt)
    for got, want in zip(final_mine, final_theirs, strict=True):
        assert np.array_equal(got, want)


def test_max_squared_norm_is_nan_where_numpys_is():
    updates = _rhs()
    value, rate = _arrays(1000)
    for place in (0, 500, 999):
        bad = value.copy()
        bad[place] = np.nan
        assert np.isnan(updates.max_squared_norm(bad, rate))
    bad = value.copy()
    bad[10] = np.inf
    assert updates.max_squared_norm(bad, rate) == np.inf == _numpy().max_squared_norm(bad, rate)


@numba.njit
def _compiled_p_over_rho2(law, rho, out):
    for k in range(rho.shape[0]):
        out[k] = equations.p_over_rho2(law, rho[k])


@pytest.mark.parametrize(
    "law", [*(eos.make(key, 7.3, reference_density=1.1) for key in eos.KEYS), eos.Tait(5.0, 3.0)]
)
def test_the_compiled_eos_is_the_eos_modules_own_and_gives_its_bits(law):
    """``equations.p_over_rho2`` compiled for one density (as the state fill
    calls it), for every EOS key and a Tait gamma with no special case: the
    bits of NumPy's whole-array evaluation of the same function."""
    rho = np.random.default_rng(5).uniform(0.5, 2.0, size=10_001)
    got = np.empty_like(rho)
    _compiled_p_over_rho2(law, rho, got)
    assert np.array_equal(got, equations.p_over_rho2(law, rho))


def test_a_fractional_tait_exponent_agrees_to_a_few_ulp():
    """A fractional gamma takes the general power, which NumPy's SIMD loops
    (AVX-512 hosts) and the C library Numba calls round differently: the
    compiled and the array values agree to within a few ulp of the pressure
    factor: the power's 1 ulp (up to 2 eps of its value) is amplified by
    ``A = r^g / |r^g - 1|`` through the ``- 1``, and an ulp of the result is
    between eps/2 and eps of it, so ``(3 + 4 A)`` ulp of the result, the 3 for
    the product and quotient's roundings."""
    law = eos.Tait(5.0, 2.5)
    rho = np.random.default_rng(5).uniform(0.5, 2.0, size=10_001)
    rho = rho[np.abs(rho - 1.0) > 0.05]  # away from the cancellation at rho_ref
    got = np.empty_like(rho)
    _compiled_p_over_rho2(law, rho, got)
    want = equations.p_over_rho2(law, rho)
    amplification = (rho**2.5) / np.abs(rho**2.5 - 1.0)
    assert np.all(np.abs(got - want) <= (3 + 4 * amplification) * np.spacing(np.abs(want)))


def test_needs_rebuild_decides_as_the_kd_tree_list_does():
    rng = np.random.default_rng(11)
    x, y = rng.uniform(0, 3, size=(2, 400))
    skin = 0.1
    lists = [neighbours.NeighbourList(0.3, skin), numba_backend.CellListNeighbours(0.3, skin)]
    for nl in lists:
        nl.build(x, y)
    for move in (0.0, 0.0499, 0.05, 0.0501, np.nan):
        moved = x.copy()
        moved[123] += move
        decisions = {nl.needs_rebuild(moved, y) for nl in lists}
        assert len(decisions) == 1, move


def _simulations(limits):
    """The same state on the NumPy and the Numba backend (fluid in a wall)."""
    sims = []
    for backend in ("numpy", "numba"):
        p = vortex_state(layouts.square(2.4, 0.2))
        sims.append(
            solver.Simulation(
                p, physics(0.2), walls=[boundaries.Wall(p.boundary)], limits=limits, backend=backend
            )
        )
    return sims


def _kinetic_energy(p):
    fluid = ~p.is_boundary
    return 0.5 * float(np.sum(p.mass[fluid] * (p.vx[fluid] ** 2 + p.vy[fluid] ** 2)))


LIMITS = solver.Limits(density_band=(0.9, 1.1), domain=(-2.0, 2.0, -2.0, 2.0), max_kinetic_energy=1.0)


def _spoil(p, spoil):
    """Change state ``p`` in place as ``spoil`` says; returns the limits to check against."""
    fluid = np.flatnonzero(~p.is_boundary)
    wall = np.flatnonzero(p.is_boundary)
    ke = _kinetic_energy(p)
    limits = LIMITS
    if spoil == "nan x":
        p.x[fluid[3]] = np.nan
    elif spoil == "inf vy":
        p.vy[wall[4]] = -np.inf
    elif spoil == "huge rho":
        p.rho[fluid[5]] = 1e305
    elif spoil == "sum overflows":
        p.x[:] = 1e306
        limits = solver.Limits(density_band=LIMITS.density_band)
    elif spoil == "fluid density low":
        p.rho[fluid[0]] = 0.85
    elif spoil == "boundary density low":
        p.rho[wall[0]] = 0.85
    elif spoil == "fluid density high":
        p.rho[fluid[-1]] = 1.1 + 1e-12
    elif spoil == "outside the domain":
        p.y[wall[7]] = -2.0 - 1e-12
    elif spoil == "at the domain's edge":
        p.y[wall[7]] = -2.0
    elif spoil == "energy above":
        limits = solver.Limits(max_kinetic_energy=ke * (1 - 1e-15))
    elif spoil == "energy at the bound":
        limits = solver.Limits(max_kinetic_energy=ke)
    elif spoil == "energy just below":
        limits = solver.Limits(max_kinetic_energy=ke * (1 + 1e-15))
    return limits


SPOILS = [
    "nothing",
    "nan x",
    "inf vy",
    "huge rho",
    "sum overflows",
    "fluid density low",
    "boundary density low",
    "fluid density high",
    "outside the domain",
    "at the domain's edge",
    "energy above",
    "energy at the bound",
    "energy just below",
]


#: the spoils that leave the state sound
SOUND = (
    "nothing",
    "boundary density low",
    "at the domain's edge",
    "energy at the bound",
    "energy just below",
)


@pytest.mark.parametrize("spoil", SPOILS)
def test_the_one_pass_check_never_clears_a_state_the_check_stops(spoil):
    stops = []
    for sim in _simulations(LIMITS):
        sim.limits = _spoil(sim.particles, spoil)
        stops.append(sim.check())
    reference, compiled = stops
    assert (reference is None) == (compiled is None)
    if reference is not None:
        assert compiled is not None and compiled.what == reference.what
    if spoil in SOUND:
        assert reference is None
    else:
        assert reference is not None


def test_the_one_pass_check_clears_a_sound_state_by_itself():
    """On a sound state the proof holds, so the check ends without NumPy."""
    sim = _simulations(LIMITS)[1]
    assert sim.rhs.clearly_sound(sim.particles, LIMITS)
    sim.particles.rho[np.flatnonzero(~sim.particles.is_boundary)[2]] = 2.0
    assert not sim.rhs.clearly_sound(sim.particles, LIMITS)


def test_idle_workers_spin_only_when_a_free_core_waits_for_each():
    policy = numba_backend.wait_policy
    assert policy(2, 2.0) == "ACTIVE" and policy(2, 1.5) == "ACTIVE"
    assert policy(2, 1.4) == "PASSIVE" and policy(2, 0.0) == "PASSIVE"
    assert policy(1, 2.0) == "PASSIVE"  # no worker
    assert policy(2, None) == "PASSIVE"  # unknown: sleep, the safe choice
    assert policy(4, 3.6) == "ACTIVE" and policy(4, 3.4) == "PASSIVE"
    idle = numba_backend.idle_cores(0.02)
    assert idle is None or 0.0 <= idle <= (os.cpu_count() or 1) + 1e-9


def test_the_users_wait_policy_is_kept(monkeypatch):
    for variable, value in (("OMP_WAIT_POLICY", "PASSIVE"), ("GOMP_SPINCOUNT", "1000")):
        monkeypatch.delenv("OMP_WAIT_POLICY", raising=False)
        monkeypatch.delenv("GOMP_SPINCOUNT", raising=False)
        monkeypatch.setenv(variable, value)
        monkeypatch.setattr(numba_backend, "idle_cores", lambda *a: 2.0)
        numba_backend._choose_wait_policy(2)
        assert os.environ.get("OMP_WAIT_POLICY") == (value if variable == "OMP_WAIT_POLICY" else None)


def test_without_the_users_choice_the_policy_follows_the_idle_cores(monkeypatch):
    """A free core for each worker: a bounded spin (never ``ACTIVE``, which
    spins for as long as the process lives); else they sleep at once."""
    spin = str(numba_backend.SPIN_COUNT)
    for idle, want in ((2.0, (None, spin)), (0.5, ("PASSIVE", None))):
        monkeypatch.delenv("OMP_WAIT_POLICY", raising=False)
        monkeypatch.delenv("GOMP_SPINCOUNT", raising=False)
        monkeypatch.setattr(numba_backend, "idle_cores", lambda *a, idle=idle: idle)
        numba_backend._choose_wait_policy(2)
        assert (os.environ.get("OMP_WAIT_POLICY"), os.environ.get("GOMP_SPINCOUNT")) == want


def test_after_a_run_the_idle_workers_stop_spinning(tmp_path):
    """A process that ran a two-thread Numba run and then waits uses (almost)
    no CPU: its workers spun for a bounded count and sleep. Spinning without
    end would cost the whole wait (3 s of CPU in 3 s); the bounded spin
    costs about 0.1-0.3 s, so 1.5 s leaves room for a slow or loaded host.
    A fresh process with the machine's own choice (no ``OMP_WAIT_POLICY``,
    no ``GOMP_SPINCOUNT``), and the idle-core sample fixed to "free" so the
    spinning case is the one tested."""
    import subprocess
    import sys
    from pathlib import Path

    if (os.cpu_count() or 1) < 2:
        pytest.skip("two threads need two CPUs")
    code = (
        "import sys, time\n"
        f"sys.path.insert(0, {str(Path(__file__).resolve().parent)!r})\n"
        "from sphref.backends import numba_backend\n"
        "numba_backend.idle_cores = lambda *a: 2.0\n"
        "from _solver_helpers import small_vortex_simulation\n"
        "sim = small_vortex_simulation(backend='numba')\n"
        "assert sim.rhs.threads == 2 and sim.run(0.02).ok\n"
        "c = time.process_time(); time.sleep(3.0); print(time.process_time() - c)\n"
    )
    env = {k: v for k, v in os.environ.items() if k not in ("OMP_WAIT_POLICY", "GOMP_SPINCOUNT")}
    env["NUMBA_NUM_THREADS"] = "2"
    done = subprocess.run([sys.executable, "-c", code], env=env, capture_output=True, text=True, check=True)
    assert float(done.stdout.split()[-1]) < 1.5
