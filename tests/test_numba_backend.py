"""The Numba backend (``backend="numba"``, the ``fast`` extra) against the
reference, its neighbour search against the k-d tree's, its determinism for
1 and 2 threads, its kernel exponential, the oracle cases, whole runs
beside the NumPy backend, and the one-line error without Numba.

Tolerance of a single evaluation, per particle ``a`` and rate: the backend
computes the pair values in another way (its exponential is within
:data:`EXP_ULPS` units in the last place of ``np.exp``; fused multiply-adds)
and sums in another order, so ``|numba - reference| <= (2 n_a + 4 + 2
EXP_ULPS) eps S_a`` with ``S_a = sum_b |m_b G_ab|`` (``tests/test_backends.py``'s
bound with the exponential's error added per term).
"""

from __future__ import annotations

import sys

import _terms
import numpy as np
import pytest
from _extras import need
from _solver_helpers import SMALL_LAMB_OSEEN_ARGS, jittered_cloud, small_vortex_simulation
from test_backends import _scales
from test_backends import _state as backend_state
from test_kernel import SERIES_EXP_ULPS

from sphref import backends, boundaries, cli, eos, kernel, neighbours, solver, viscosity
from sphref.pairs import Periodic
from sphref.viscosity import MODELS

need("numba")
numba_backend = pytest.importorskip("sphref.backends.numba_backend")
numba_kernels = pytest.importorskip("sphref.backends.numba_kernels")

EPS = np.finfo(np.float64).eps
H = 0.133
#: the kernel's compiled exponential (sphref.kernel.series_exp): its worst
#: case on [-10.24, 0] is 14 ulp (tests/test_kernel.py)
EXP_ULPS = SERIES_EXP_ULPS


def test_the_compiled_exponential_is_within_a_few_ulp_of_numpys():
    """``kernel.exp`` as the compiled loops evaluate it (the series, with the
    loop's fused multiply-adds) against ``numpy.exp`` over the support."""
    x = np.linspace(-(3.2**2), 0.0, 200_001)
    out = np.empty_like(x)
    numba_kernels.exp_block(x, out)
    assert np.max(np.abs(out / np.exp(x) - 1.0)) <= EXP_ULPS * EPS
    assert not np.array_equal(out, np.exp(x))  # the series, not a call of exp


@pytest.mark.parametrize("model", MODELS + (None,))
@pytest.mark.parametrize("eos_key", ["tait", "tait-gamma1", "linear"])
def test_numba_equals_reference_to_round_off(model, eos_key):
    x, y, vx, vy, rho, mass, i, j = backend_state()
    state_eos = eos.make(eos_key, 5.0)
    term = None if model is None else _terms.make(model, 0.1)
    got = backends.right_hand_side("numba", H, state_eos, term).evaluate(x, y, vx, vy, rho, mass, i, j)
    want = backends.right_hand_side("reference", H, state_eos, term).evaluate(x, y, vx, vy, rho, mass, i, j)
    s_rho, s_acc, count = _scales(x, y, vx, vy, rho, mass, i, j, state_eos, term)
    for g, w, s in zip(got, want, (s_rho, s_acc, s_acc), strict=True):
        assert np.all(np.isfinite(g))
        assert np.all(np.abs(g - w) <= (2 * count + 4 + 2 * EXP_ULPS) * EPS * s)


def test_no_particles_give_empty_rates_over_pairs_and_over_a_neighbour_list():
    rhs = backends.right_hand_side("numba", H, eos.make("tait", 5.0), viscosity.make("morris", 0.1))
    empty, no_pairs = np.zeros(0), np.zeros(0, dtype=np.int64)
    listed = neighbours.NeighbourList(kernel.support_radius(H), 0.0)
    listed.set_pairs(no_pairs, no_pairs, 0)
    for rates in (
        rhs.evaluate(empty, empty, empty, empty, empty, empty, no_pairs, no_pairs),
        rhs.rates(listed, empty, empty, empty, empty, empty, empty),
    ):
        assert [r.shape for r in rates] == [(0,), (0,), (0,)]


@pytest.mark.parametrize("skin_over_h", [0.0, 0.2, 0.5])
@pytest.mark.parametrize("drop", [False, True])
def test_cell_list_finds_the_pairs_of_the_kd_tree_in_the_same_order(skin_over_h, drop):
    layout, x, y, rng = jittered_cloud(n_side=20, seed=7)
    drop_both = layout.is_boundary if drop else None
    tree = neighbours.NeighbourList(kernel.support_radius(H), skin_over_h * H, drop_both=drop_both)
    cells = numba_backend.CellListNeighbours(kernel.support_radius(H), skin_over_h * H, drop_both=drop_both)
    tree.build(x, y)
    cells.build(x, y)
    assert tree.n_pairs > 0
    assert np.array_equal(cells.i, tree.i) and np.array_equal(cells.j, tree.j)
    assert np.array_equal(cells.offsets, np.searchsorted(cells.i, np.arange(x.size + 1)))


def test_cell_list_keeps_offsets_and_partners_and_takes_a_list_back():
    """The list is ``offsets`` and ``j``; ``i`` is formed from them, and a
    list given back as ``(i, j)`` (a checkpoint's) becomes the same list."""
    layout, x, y, rng = jittered_cloud(n_side=20, seed=7)
    cells = numba_backend.CellListNeighbours(kernel.support_radius(H), 0.2 * H)
    cells.build(x, y)
    again = numba_backend.CellListNeighbours(kernel.support_radius(H), 0.2 * H)
    again.set_pairs(cells.i.astype(np.int64), cells.j, x.size)
    assert again.n_pairs == cells.n_pairs == cells.j.size > 0
    assert np.array_equal(again.offsets, cells.offsets) and np.array_equal(again.j, cells.j)
    assert again.j.dtype == np.int32
    with pytest.raises(AttributeError, match="set_pairs"):
        again.i = cells.i


def test_cell_list_of_pairs_exactly_at_the_reach_and_of_coincident_points():
    """Integer coordinates: a pair at exactly the reach is in (``<=``), as in
    :mod:`sphref.neighbours`; coincident points are a pair."""
    x = np.array([0.0, 3.0, 0.0, 7.0, 7.0, 10.0])
    y = np.array([0.0, 0.0, 3.0, 7.0, 7.0, 10.0 + 3.0 * (1 + 1e-15)])
    cells = numba_backend.CellListNeighbours(2.5, 0.5)
    cells.build(x, y)
    tree = neighbours.NeighbourList(2.5, 0.5)
    tree.build(x, y)
    assert list(zip(cells.i, cells.j, strict=True)) == [(0, 1), (0, 2), (3, 4)]
    assert np.array_equal(cells.i, tree.i) and np.array_equal(cells.j, tree.j)


def _assert_block_reach(starts, ends, offsets, j):
    """Each block's buffer reaches its furthest partner and no further than
    the block after next begins (so a particle sums two parts at most)."""
    n_blocks = starts.size - 1
    for k in range(n_blocks):
        lo, hi = starts[k], starts[k + 1]
        furthest = int(j[offsets[lo] : offsets[hi]].max()) + 1 if offsets[hi] > offsets[lo] else hi
        assert ends[k] == max(hi, furthest)
        assert ends[k] <= starts[min(k + 2, n_blocks)]


@pytest.mark.parametrize("model", MODELS)
def test_one_and_two_threads_give_identical_bits(model):
    layout, x, y, rng = jittered_cloud(n_side=40, seed=3)
    n = x.size
    vx, vy = rng.normal(size=n), rng.normal(size=n)
    rho = 1.02 + 0.01 * rng.uniform(-1, 1, n)
    mass = 0.0102 * rng.uniform(0.8, 1.2, n)
    results = []
    for threads in (1, 2, 2, 1):
        nl = numba_backend.CellListNeighbours(3 * H, 0.2 * H, drop_both=layout.is_boundary, threads=threads)
        nl.build(x, y)
        term = _terms.make(model, 0.1)
        rhs = numba_backend.NumbaBackend(H, eos.make("tait", 5.0), term, threads=threads)
        order, offsets, j = nl.cell_list()
        starts, ends, _ = rhs._blocks(offsets, j, n)
        assert starts.size - 1 > 2  # several blocks, both colours in use
        _assert_block_reach(starts, ends, offsets, j)
        # the solver's way (the list in cell order) and the (i, j) way: the
        # same pairs summed in another order, so the same to round-off
        # (1e-13 of the largest rate: the single evaluation's bound above
        # with n_a ~ 30 partners is ~1e-14 of the sums' scale)
        rates = rhs.rates(nl, x, y, vx, vy, rho, mass)
        by_pairs = rhs.evaluate(x, y, vx, vy, rho, mass, nl.i, nl.j)
        for got, want in zip(rates, by_pairs, strict=True):
            assert np.max(np.abs(got - want)) <= 1e-13 * np.max(np.abs(want))
        results.append((nl.i, nl.j, order, offsets, j, *rates, *by_pairs))
    for other in results[1:]:
        for got, want in zip(other, results[0], strict=True):
            assert np.array_equal(got, want)


def test_unordered_particles_merge_the_blocks_and_stay_right():
    """A random permutation: partners reach across the whole index range, so
    the blocks merge down to two (one of each colour: nothing runs side by
    side); the rates are still those of the reference."""
    layout, x, y, rng = jittered_cloud(n_side=40, seed=5)
    order = rng.permutation(x.size)
    x, y = x[order], y[order]
    n = x.size
    vx, vy, rho, mass = rng.normal(size=n), rng.normal(size=n), np.full(n, 1.02), np.full(n, 0.0102)
    nl = neighbours.NeighbourList(3 * H, 0.0)
    nl.build(x, y)
    term = viscosity.make("morris", 0.1)
    rhs = numba_backend.NumbaBackend(H, eos.make("tait", 5.0), term)
    offsets = rhs._offsets(nl.i, n)
    starts, ends, _ = rhs._blocks(offsets, nl.j, n)
    assert starts.size - 1 <= 2
    _assert_block_reach(starts, ends, offsets, nl.j)
    got = rhs.evaluate(x, y, vx, vy, rho, mass, nl.i, nl.j)
    want = backends.right_hand_side("reference", H, eos.make("tait", 5.0), term).evaluate(
        x, y, vx, vy, rho, mass, nl.i, nl.j
    )
    for g, w in zip(got, want, strict=True):
        assert np.max(np.abs(g - w)) <= 1e-12 * np.max(np.abs(w))


def test_numba_passes_the_oracle_cases():
    from sphref.oracle import check, targets

    cases = list(check.built_cases(include_large=False))
    rows = check.check_rhs(targets.numba_rates, cases, check.bound_of("float64"))
    assert rows and all(r.passed for r in rows), check.table([r for r in rows if not r.passed])


def test_simulation_uses_the_cell_list_and_runs():
    sim = small_vortex_simulation(backend="numba")
    assert isinstance(sim.rhs, numba_backend.NumbaBackend)
    assert isinstance(sim.neighbours, numba_backend.CellListNeighbours)
    assert sim.run(0.02).ok and sim.step_count > 0


def test_moving_walls_agree_with_the_numpy_backend():
    """A spinning wall (moving boundary particles) around the swirl, 30
    steps; bound as in tests/test_backends.py's short runs, 1e-12 of each
    field's scale (measured ~1e-15)."""
    from _solver_helpers import physics, vortex_state

    from sphref import layouts

    runs = {}
    for backend in ("numpy", "numba"):
        layout = layouts.square(3.2, 0.2)
        p = vortex_state(layout)
        wall = boundaries.Wall(p.boundary, kind="moving", omega=0.8)
        sim = solver.Simulation(p, physics(0.2, model="takeda"), walls=[wall], backend=backend)
        assert sim.run(1e9, max_steps=30).ok
        p = sim.particles
        runs[backend] = (p.x, p.y, p.vx, p.vy, p.rho)
    for a, b in zip(runs["numpy"], runs["numba"], strict=True):
        assert np.max(np.abs(a - b)) <= 1e-12 * np.max(np.abs(a))


def test_200_steps_of_lamb_oseen_on_both_backends_stay_together():
    """The 841-particle Lamb-Oseen square, 200 steps with each backend.

    Each step's rates differ by round-off (the bound of the single evaluation
    above, ~1e-15 of the rates' scale); the leap-frog adds these up, and over
    200 steps of a smooth, stable flow (to t = 1.33 here, well inside the
    vortex's turnover time, ~20 s, and its diffusion time r0^2/nu = 10 s)
    nothing amplifies them much: a linear growth gives ~200 * 1e-15 = 2e-13
    of each field's scale. Bound: 1e-11 of each field's scale (max |field|),
    fifty times that. Measured: 1.0e-14 (vx; 8.8e-15 vy), about what the
    NumPy backend gives against the plain reference over the same 200 steps
    (9.8e-15)."""
    from sphref import scenes
    from sphref.scenes import simulation

    scene = scenes.get("lamb-oseen")
    params = scene.Params(domain="square", domain_size=4.8, dx=0.2, end_time=100.0)
    setup = scenes.prepare(scene, params)
    runs = {}
    for backend in ("numpy", "numba"):
        setup = scenes.prepare(scene, params)
        sim = simulation(setup, params, backend=backend)
        result = sim.run(1e9, max_steps=200)
        assert result.ok and sim.step_count == 200
        p = sim.particles
        runs[backend] = (p.x.copy(), p.y.copy(), p.vx.copy(), p.vy.copy(), p.rho.copy())
    differences = []
    for a, b in zip(runs["numpy"], runs["numba"], strict=True):
        differences.append(np.max(np.abs(a - b)) / np.max(np.abs(a)))
    assert max(differences) <= 1e-11, differences
    assert max(differences) > 0.0  # two different computations really ran


def test_cli_run_with_the_numba_backend(tmp_path):
    out = tmp_path / "run"
    argv = ["run", "lamb-oseen", *SMALL_LAMB_OSEEN_ARGS, "--backend", "numba", "--out", str(out)]
    assert cli.main(argv) == 0
    assert (out / "timeseries.csv").is_file()


def test_without_numba_the_choice_is_one_line(monkeypatch, tmp_path, capsys):
    for name in list(sys.modules):
        if name == "numba" or name.startswith("numba.") or name.startswith("sphref.backends.numba"):
            monkeypatch.delitem(sys.modules, name)
    monkeypatch.setitem(sys.modules, "numba", None)  # import numba now fails
    with pytest.raises(ImportError) as error:
        small_vortex_simulation(backend="numba")
    message = str(error.value)
    assert "\n" not in message and "'numba'" in message and "sphref[fast]" in message
    out = tmp_path / "run"
    status = cli.main(["run", "lamb-oseen", *SMALL_LAMB_OSEEN_ARGS, "--backend", "numba", "--out", str(out)])
    err = capsys.readouterr().err
    assert status == 2 and err.count("\n") == 1 and "sphref[fast]" in err
    assert not out.exists()  # nothing written
    # and everything else still works
    assert small_vortex_simulation(backend="numpy").run(0.01).ok


def test_a_study_run_records_its_backend_and_a_run_of_another_backend_is_not_reused(tmp_path, capsys):
    import json

    from sphref import reproduce, scenes
    from sphref.study import runs

    scene = scenes.get("lamb-oseen")
    params = scene.Params(domain="square", domain_size=4.8, dx=0.2, end_time=0.05, output_interval=0.05)
    said: list[str] = []
    record = runs.run_case(scene, params, tmp_path / "run", backend="numba", log=said.append)
    assert record.ok
    assert json.loads((tmp_path / "run" / "config.json").read_text())["backend"] == "numba"
    again = runs.run_case(scene, params, tmp_path / "run", backend="numpy", log=said.append)
    assert again.ok and len(said) == 2  # ran again: the run there is numba's
    assert json.loads((tmp_path / "run" / "config.json").read_text())["backend"] == "numpy"
    with pytest.raises(SystemExit) as stop:  # argparse's choices: one line, status 2
        reproduce.main(["--quick", "--backend", "fortran", "--out", str(tmp_path / "r")])
    assert stop.value.code == 2 and "--backend" in capsys.readouterr().err
    assert not (tmp_path / "r").exists()


def test_the_study_estimates_a_run_with_the_backend_it_runs_on():
    """The printed plan uses the one cost model with the runs' backend: numba's
    measured figure, not numpy's (which overstated a numba nr = 526 run 9x)."""
    from sphref import guards
    from sphref.scenes import lamb_oseen
    from sphref.study import runs

    scene = lamb_oseen.LambOseen()
    params = lamb_oseen.Params(dx=0.1)
    est = scene.estimate(params, "numpy")
    assert est is not None
    for backend, rate in guards.SECONDS_PER_PARTICLE_STEP_BY_BACKEND.items():
        seconds = runs.estimated_seconds(scene, params, backend)
        output = est.particles * (
            est.output_rows * guards.SECONDS_PER_PARTICLE_ROW
            + est.snapshots * guards.SECONDS_PER_PARTICLE_SNAPSHOT
        )
        assert seconds == pytest.approx(est.steps * (guards.SECONDS_PER_STEP + est.particles * rate) + output)
    assert runs.estimated_seconds(scene, params, "numba") < runs.estimated_seconds(scene, params, "numpy") / 2


def test_a_numba_run_restored_from_its_checkpoint_goes_on_to_the_same_bits(tmp_path):
    """The cell list is saved as ``(i, j)`` and restored with ``set_pairs``:
    the resumed run rebuilds when the unbroken one does and ends on the same
    bits (the rates' summation order comes from the restored list)."""
    from sphref import checkpoint

    whole = small_vortex_simulation(backend="numba", fixed_dt=0.005)
    half = small_vortex_simulation(backend="numba", fixed_dt=0.005)
    whole.run(1e9, max_steps=60)  # steps counted, not times: no step is shortened to land on one
    half.run(1e9, max_steps=30)
    checkpoint.save(tmp_path, half, {"snapshots": {}}, {})
    resumed = small_vortex_simulation(backend="numba", fixed_dt=0.005)
    restored = checkpoint.load(tmp_path)
    checkpoint.restore(resumed, restored)
    assert isinstance(resumed.neighbours, numba_backend.CellListNeighbours)
    assert np.array_equal(resumed.neighbours.offsets, half.neighbours.offsets)
    resumed.run(1e9, max_steps=60)
    assert resumed.step_count == whole.step_count and resumed.neighbours.n_builds == whole.neighbours.n_builds
    assert whole.neighbours.n_builds > half.neighbours.n_builds  # the list was rebuilt after the restore
    for name in ("x", "y", "vx", "vy", "rho"):
        assert np.array_equal(getattr(resumed.particles, name), getattr(whole.particles, name)), name


_RATES_DIGEST = """
import hashlib, numpy as np
from sphref import eos, kernel, layouts, viscosity
from sphref.backends import numba_backend
lay = layouts.square(4.0, 0.2, boundary_rows=0)
n, h = lay.n_particles, 0.266
rng = np.random.default_rng(0)
vx, vy, rho = rng.normal(size=n), rng.normal(size=n), 1.02 + 0.01 * rng.random(n)
nl = numba_backend.CellListNeighbours(kernel.support_radius(h), 0.2 * h)
nl.build(lay.x, lay.y)
rhs = numba_backend.NumbaBackend(h, eos.make("tait", 5.0), viscosity.make("takeda", 0.1))
rates = rhs.evaluate(lay.x, lay.y, vx, vy, rho, np.full(n, 0.04), nl.i, nl.j)
print(hashlib.sha256(b"".join(r.tobytes() for r in rates)).hexdigest())
"""


def test_a_loop_compiled_here_and_one_loaded_from_the_cache_give_the_same_bits(tmp_path):
    """Same inputs, same bits, whether this process compiled the loops or
    loaded them from the on-disk cache (a sweep's workers load what the first
    process compiled): two fresh processes on one empty cache directory,
    Takeda's term (the one whose fused multiply-adds once differed)."""
    import os
    import subprocess

    env = dict(os.environ, NUMBA_CACHE_DIR=str(tmp_path))
    digests = [
        subprocess.run(
            [sys.executable, "-c", _RATES_DIGEST], env=env, capture_output=True, text=True, check=True
        ).stdout.strip()
        for _ in range(2)
    ]
    assert any(tmp_path.rglob("*.nbc")), "the first process wrote no cache"
    assert len(digests[0]) == 64 and digests[0] == digests[1]


def test_a_backend_whose_loops_are_ready_compiles_and_says_nothing():
    """Once a run's loops are compiled (or in the cache), making the backend
    again finds every entry point ready and says nothing; the line said while
    compiling names the term, the EOS and the kernel."""
    sim = small_vortex_simulation(backend="numba")
    rhs = sim.rhs
    entries = numba_kernels.entry_points(rhs._loops, rhs.eos, rhs.viscous, rhs.kernel, rhs.h)
    # a run without periods never calls these, one with a period never the open list
    periodic_only = {"max_squared_periodic_displacement", "periodic_partner_runs"}
    open_only = {"open_partner_runs"}
    names = {e.name for e in entries}
    assert names >= set(numba_kernels.PLAIN_LOOPS + numba_kernels.UPDATE_LOOPS) - periodic_only
    assert not names & periodic_only
    box = Periodic(0.0, 1.0, 0.0, 1.0)
    in_a_box = numba_kernels.entry_points(rhs._loops, rhs.eos, rhs.viscous, rhs.kernel, rhs.h, box)
    assert {e.name for e in in_a_box} == (names - open_only) | periodic_only
    assert all(numba_kernels.is_ready(e) for e in entries)
    said: list[str] = []
    rhs.prepare(said.append)
    assert said == []
    line = rhs._compile_line(True, True)
    assert f"{rhs.viscous.key}/{rhs.eos.key}/{rhs.kernel.key}" in line and "once per machine" in line


def test_a_first_run_says_it_compiles_and_a_second_does_not(tmp_path):
    """Two runs on one empty cache directory, each a fresh process: the first
    says it compiles (and compiles the fixed loops in a second process), the
    second loads everything and says nothing about compiling."""
    import os
    import subprocess

    env = dict(os.environ, NUMBA_CACHE_DIR=str(tmp_path / "cache"))
    said = []
    for k in range(2):
        out = tmp_path / f"run{k}"
        argv = ["run", "lamb-oseen", *SMALL_LAMB_OSEEN_ARGS, "--backend", "numba", "--out", str(out)]
        code = f"import sys; from sphref import cli; sys.exit(cli.main({argv!r}))"
        done = subprocess.run(
            [sys.executable, "-c", code], env=env, capture_output=True, text=True, check=True
        )
        said.append([line for line in done.stderr.splitlines() if "compil" in line])
    assert (
        len(said[0]) == 2
        and "compiling the Numba loops for" in said[0][0]
        and "once per machine" in said[0][0]
    )
    assert said[0][1].startswith("compiled in ")
    assert said[1] == []
