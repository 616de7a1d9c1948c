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


def test_after_a_run_the_idle_workers_sleep(tmp_path):
    """A process that ran a two-thread Numba run and then waits uses (almost)
    no CPU: its worker threads sleep. A spinning worker would cost the whole
    wait (3 s of CPU in 3 s); 1.5 s leaves room for a slow or loaded host.
    A fresh process, with no OpenMP wait policy set."""
    import subprocess
    import sys
    from pathlib import Path

    if (os.cpu_count() or 1) < 2:
        pytest.skip("two threads need two CPUs")
    code = (
        "import sys, time\n"
        f"sys.path.insert(0, {str(Path(__file__).resolve().parent)!r})\n"
        "from sphref.backends import numba_backend\n"
        "from _solver_helpers import small_vortex_simulation\n"
        "sim = small_vortex_simulation(backend='numba')\n"
        "assert sim.rhs.threads == 2 and sim.run(0.02).ok\n"
        "from sphref.backends import numba_kernels\n"
        "assert numba_kernels._pools  # the run's loops ran on worker threads\n"
        "c = time.process_time(); time.sleep(3.0); print(time.process_time() - c)\n"
    )
    env = {k: v for k, v in os.environ.items() if k not in ("OMP_WAIT_POLICY", "GOMP_SPINCOUNT")}
    env["NUMBA_NUM_THREADS"] = "2"
    done = subprocess.run([sys.executable, "-c", code], env=env, capture_output=True, text=True, check=True)
    assert float(done.stdout.split()[-1]) < 1.5


def test_a_loop_in_parts_covers_the_range_once_and_raises_what_a_part_raised():
    """:func:`numba_kernels.in_parts`: contiguous parts of equal size (at most
    one per item), each item once; a part's exception reaches the caller
    after every part has finished."""
    from sphref.backends import numba_kernels

    for threads, count in ((1, 5), (2, 5), (3, 7), (4, 2), (2, 0)):
        parts: list[tuple[int, int]] = []
        numba_kernels.in_parts(threads, lambda lo, hi, out: out.append((lo, hi)), count, parts)
        parts.sort()
        assert [k for lo, hi in parts for k in range(lo, hi)] == list(range(count))
        assert len(parts) == max(1, min(threads, count))
        assert max(hi - lo for lo, hi in parts) - min(hi - lo for lo, hi in parts) <= 1

    finished: list[int] = []

    def loop(lo: int, hi: int) -> None:
        if lo > 0:
            raise RuntimeError("a worker's part failed")
        finished.append(lo)

    with pytest.raises(RuntimeError, match="a worker's part failed"):
        numba_kernels.in_parts(2, loop, 4)
    assert finished == [0]


def test_a_forked_child_runs_the_loops_on_its_own_threads():
    """After a parallel neighbour search, a child forked from this process
    (``multiprocessing``'s fork start method) runs one too: the parent's
    worker threads do not exist in the child, which makes its own (else the
    child would wait for ever on the parent's pool). Same pairs in both."""
    import multiprocessing

    if "fork" not in multiprocessing.get_all_start_methods():
        pytest.skip("no fork on this platform")
    from sphref.backends import numba_kernels

    x, y = np.meshgrid(np.arange(40) * 0.1, np.arange(40) * 0.1)
    args = (x.ravel(), y.ravel(), 0.25, np.zeros(x.size, dtype=bool), 0.0, 0.0, 0.0, 0.0, 2)
    parent = numba_kernels.half_list(*args)
    with multiprocessing.get_context("fork").Pool(1) as pool:
        child = pool.apply_async(numba_kernels.half_list, args).get(timeout=120)
    for a, b in zip(parent, child, strict=True):
        assert np.array_equal(a, b)
