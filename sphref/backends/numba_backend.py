"""The Numba backend (``backend="numba"``, ``pip install 'sphref[fast]'``):
the physics layer's own functions (the paper's eqs. 5-6 plus a viscous term,
docs/equations.md#wcsph-equations) compiled as scalar code into a pair loop,
with its own cell-list neighbour search. Checked against the reference by
``tests/test_numba_backend.py`` and by the oracle cases (docs/oracle.md).

What it does:

- :class:`CellListNeighbours`: the solver's skinned half list
  (:class:`sphref.neighbours.NeighbourList`'s contract: the pairs within
  ``radius + skin``, boundary-boundary pairs dropped, the same rebuild
  rule) built by binning the particles into cells whose side is half
  ``radius + skin`` and testing the 5 x 5 cells around each particle, in
  parallel (:func:`sphref.backends.numba_kernels.half_list`). The list is
  kept in cell order: the particles ranked cell by cell at each build, the
  pairs as ranks, so that the pair loop finds a particle's neighbours in
  space near it in memory whatever the particles' own order; the particles'
  arrays and every output stay in their own order (the rates are written
  back through the ranks), and the list in the particles' indices, sorted
  by ``(i, j)``, is formed when asked for;
- :class:`NumbaBackend`: one pass over the half list; per particle ``a``,
  the kernel values of its pairs in a SIMD loop (the kernel's ``value``;
  the Gaussian's with its compiled ``exp``), then the continuity, pressure and
  viscous pair terms (:mod:`sphref.equations`, the term's own ``pair_term``),
  ``a``'s sums in registers and ``b``'s added pair by pair. The EOS's ``P /
  rho^2`` is computed per particle by :func:`sphref.equations.p_over_rho2`.
  Any kernel, viscous term and EOS of the physics layer's form runs here
  (:mod:`sphref.backends.numba_kernels` says how).

Determinism, for any thread count: the ranks are cut into
:data:`N_BLOCKS` contiguous blocks, a function of the pair list only. Block
``k`` writes only to particles of blocks ``k`` and ``k+1`` (checked: every
partner ``b`` of the block lies below the start of block ``k+2``; where it
does not, e.g. the pairs across the seam of a box periodic in y, between
the first and the last row of cells, the blocks are merged until it
holds, down to one), into a buffer of its own that reaches as far as its furthest
partner; the blocks run in parallel, then
each particle's rate is its block's sum plus the previous block's, in that
order. No two threads ever write the same number, and each rate is summed
in the same order whatever the number of threads. No atomics. Per
evaluation: the per-particle state rows (one thread: in parts it would be
one more loop for a first run to compile, for a few per cent of a step),
then two parallel loops over the blocks, the pairs and the two parts' sums.
The leap-frog's array updates are compiled loops of
:mod:`sphref.leapfrog`'s updates, the same bits as the NumPy backends'.

The parallel loops run on Python threads
(:func:`sphref.backends.numba_kernels.in_parts`): each is a compiled loop
that releases the GIL over a part of the blocks (or of the particles, in
the neighbour search), the calling thread taking the first part. Numba's
own ``parallel=True`` would cost a first run about a second of compiling
per parallel loop and an OpenMP team whose idle workers spin; here an idle
worker sleeps, and a part starts in some tens of microseconds.
``threads`` is capped at ``NUMBA_NUM_THREADS`` when the user sets it.

Cost: about 8 ns of CPU per pair of the skinned list per evaluation on one
thread (benchmarks/SOLVER_RESULTS.md);
memory: the half list as partners and run starts (4 bytes per pair, 8 per
particle); per particle 64 bytes of state rows, 24 of the pair loop's
buffer (plus the bands one block writes into the next, ~15 % at 16 blocks
of a lattice), 24 of predictions and 16 of the positions at the last build;
the solver's particles and rates add 73. Nothing of size N is made per step
(the leap-frog updates in place; the rates go into the solver's arrays).
On top, a fixed ~160 MiB for the runtime (Python, NumPy, Numba and LLVM,
the loaded kernels; ``benchmarks/memory.py``).
The first run on a machine compiles the loops it uses, for its kernel,
viscous term and EOS (:meth:`NumbaBackend.prepare`: some seconds on 2
cores, a part of it in a second process, said while it happens), into
Numba's on-disk cache;
a later process loads them in about a second.

Round-off: the cell order changes the order of each particle's sums from
that of a list in the particles' own order (:meth:`NumbaBackend.evaluate`),
so the two differ in the last bits (``tests/test_numba_backend.py``); a run
gives the same bits from run to run, for any thread count and after a
restart from a checkpoint (the restored list is put in the cell order of the
positions it was built at).
"""

from __future__ import annotations

import os
import weakref
from typing import Any, Callable

import numba
import numpy as np

from .._types import ArrayLike, BoolArray, FloatArray, IndexArray
from ..eos import EquationOfState
from ..kernel import GAUSSIAN, Kernel
from ..neighbours import NeighbourList, check_pairs
from ..pairs import NOT_PERIODIC, Periodic
from ..particles import Particles
from ..viscosity import ViscousTerm
from . import numba_kernels
from .base import Backend, Bounds, Rates

#: Blocks of particles the pair loop is cut into (fixed: the result does not
#: depend on the thread count); merged pairwise when partners reach too far.
N_BLOCKS = 16

#: the viscous weights of a run where every one is 1 (the loop reads none)
_NO_WEIGHTS = np.empty(0)

#: the pair loop's buffer is made 1/BUFFER_ROOM larger than a list needs,
#: so the next lists (a few rows more or fewer) fit in it
BUFFER_ROOM = 64


def _threads_for(threads: int) -> int:
    """The threads a parallel loop runs on: ``threads``, at most
    ``NUMBA_NUM_THREADS`` (Numba's own limit on its threads, which a user
    may have set; the results do not depend on it)."""
    limit: int = numba.config.NUMBA_NUM_THREADS  # type: ignore[attr-defined]  # set at import, not declared
    return max(1, min(threads, limit))


#: the cell list's indices are 32-bit (16 -> 8 bytes per pair)
_MAX_PARTICLES = 2**31 - 1


class CellListNeighbours(NeighbourList):
    """:class:`sphref.neighbours.NeighbourList` with the compiled cell-list
    build. It keeps the list in cell order (:func:`cell_list`): the
    particles' ranks in the order of the cells (``order[r]`` is the
    particle of rank ``r``), each rank's run start and its partners of
    higher rank (32-bit): 4 bytes per pair, and the pair loop reads
    neighbours in space from near places in memory whatever the particles'
    own order (after a vortex has turned a few times, neighbours in space
    are no longer neighbours in the layout's order). The list in the
    particles' own indices, :attr:`offsets`, :attr:`j` and :attr:`i`
    (sorted by ``(i, j)``, as :class:`~sphref.neighbours.NeighbourList`
    keeps it), is formed when asked for (a sort of the pairs, once per build)."""

    def __init__(self, *args: Any, threads: int = 1, **kwargs: Any) -> None:
        #: (order, offsets, partners) in cell order, or None until formed
        self._cells: tuple[IndexArray, IndexArray, IndexArray] | None = None
        #: (offsets, partners) in the particles' indices, or None until formed
        self._own: tuple[IndexArray, IndexArray] | None = None
        super().__init__(*args, **kwargs)
        self.threads = threads

    @property
    def n_pairs(self) -> int:
        if self._cells is not None:
            return int(self._cells[2].size)
        return int(self._own[1].size) if self._own is not None else 0

    @property
    def offsets(self) -> IndexArray:
        """Each particle's run start in the list of the particles' indices."""
        return self._own_list()[0]

    @property
    def j(self) -> IndexArray:
        """Each pair's second particle (int32), in the list of the particles' indices."""
        return self._own_list()[1]

    @j.setter
    def j(self, value: IndexArray) -> None:
        # only NeighbourList.__init__ sets j (to an empty list); anything else goes through set_pairs
        if np.asarray(value).size:
            raise AttributeError(
                "the cell list's j is formed from its cell list: set the list with set_pairs"
            )

    @property
    def i(self) -> IndexArray:
        """Each pair's first particle (int32), formed from :attr:`offsets`: a new
        array of the list's length on every call."""
        offsets = self.offsets
        return np.repeat(np.arange(offsets.size - 1, dtype=np.int32), np.diff(offsets))

    @i.setter
    def i(self, value: IndexArray) -> None:
        # only NeighbourList.__init__ sets i (to an empty list); anything else goes through set_pairs
        if np.asarray(value).size:
            raise AttributeError("the cell list's i is formed from its offsets: set the list with set_pairs")

    def _own_list(self) -> tuple[IndexArray, IndexArray]:
        """``(offsets, j)`` in the particles' indices, sorted by ``(i, j)``:
        the cell list's pairs renamed and sorted (once per build)."""
        if self._own is None:
            if self._cells is None:
                self._own = (np.zeros(1, dtype=np.int64), np.empty(0, dtype=np.int32))
            else:
                self._own = _renamed(*self._cells)
        return self._own

    def cell_list(self) -> tuple[IndexArray, IndexArray, IndexArray]:
        """``(order, offsets, j)``: the list in cell order (the class
        docstring). After :meth:`set_pairs` (a checkpoint's list), the cell
        order of the positions the list was built at, when those are known
        and give the same pairs (so a resumed run sums as the unbroken one
        did), else the particles' own order."""
        if self._cells is None:
            offsets, j = self._own_list()
            n = offsets.size - 1
            x, y = self._x_built, self._y_built
            if x is not None and y is not None and x.size == n and n >= 2:
                cells = self._built(x, y)
                if np.array_equal(_renamed(*cells)[1], j) and np.array_equal(_renamed(*cells)[0], offsets):
                    self._cells = cells
            if self._cells is None:
                self._cells = (np.arange(n, dtype=np.int32), offsets, j)
        return self._cells

    def set_pairs(self, i: IndexArray, j: IndexArray, n_particles: int) -> None:
        """Make ``(i, j)`` the list (sorted as :meth:`build` leaves them, in
        the particles' indices)."""
        check_pairs(i, j)
        offsets = numba_kernels.offsets_of(np.ascontiguousarray(i), int(n_particles))
        self._own = (offsets, np.ascontiguousarray(j, dtype=np.int32))
        self._cells = None

    def needs_rebuild(self, x: FloatArray, y: FloatArray) -> bool:
        """:meth:`sphref.neighbours.NeighbourList.needs_rebuild`, the largest
        displacement since the build computed in one compiled pass."""
        if (
            self._x_built is None
            or self._y_built is None
            or self.always_rebuild
            or self._x_built.shape != x.shape
        ):
            return True
        xs = np.ascontiguousarray(x, dtype=np.float64)
        ys = np.ascontiguousarray(y, dtype=np.float64)
        if self.box.any:  # minimum-image displacements
            moved2 = numba_kernels.max_squared_periodic_displacement(
                xs, ys, self._x_built, self._y_built, self.box.x_length, self.box.y_length
            )
        else:
            moved2 = numba_kernels.max_squared_displacement(xs, ys, self._x_built, self._y_built)
        return bool(moved2 > (0.5 * self.skin) ** 2)

    def _built(self, x: FloatArray, y: FloatArray) -> tuple[IndexArray, IndexArray, IndexArray]:
        """The cell list of the positions ``x``, ``y`` (at least two)."""
        drop: BoolArray = np.zeros(x.size, dtype=bool) if self.drop_both is None else self.drop_both
        x_min, x_length, y_min, y_length = (float(v) for v in self.box)
        order, j, offsets = numba_kernels.half_list(
            x, y, self.radius + self.skin, drop, x_min, x_length, y_min, y_length, _threads_for(self.threads)
        )
        return order, offsets, j

    def build(self, x: ArrayLike, y: ArrayLike) -> None:
        """Find every pair within ``radius + skin`` now, in cell order."""
        x = np.ascontiguousarray(x, dtype=np.float64)
        y = np.ascontiguousarray(y, dtype=np.float64)
        n = x.size
        if n >= _MAX_PARTICLES:
            raise ValueError(f"the numba neighbour list holds fewer than {_MAX_PARTICLES} particles, got {n}")
        # free the old list first (peak memory); needs_rebuild is True until the end
        self._cells = self._own = None
        self._x_built = self._y_built = None
        if n >= 2:
            self._cells = self._built(x, y)
        else:
            no_pairs: IndexArray = np.empty(0, dtype=np.int32)
            ranks: IndexArray = np.arange(n, dtype=np.int32)
            self._cells = (ranks, np.zeros(n + 1, dtype=np.int64), no_pairs)
        self._x_built = x.copy()
        self._y_built = y.copy()
        self.n_builds += 1


def _renamed(order: IndexArray, offsets: IndexArray, j: IndexArray) -> tuple[IndexArray, IndexArray]:
    """``(offsets, j)`` of a list of ranks (``order[r]``: the particle of
    rank ``r``) in the particles' indices: each pair as ``(min, max)`` of
    its particles, sorted by ``(i, j)``."""
    n = order.size
    a = np.repeat(order, np.diff(offsets)).astype(np.int64)
    b = order[j].astype(np.int64)
    low, high = np.minimum(a, b), np.maximum(a, b)
    del a, b
    sorting = np.argsort(low * n + high)
    own_j: IndexArray = high[sorting].astype(np.int32)
    own_offsets: IndexArray = np.zeros(n + 1, dtype=np.int64)
    np.cumsum(np.bincount(low, minlength=n), out=own_offsets[1:])
    return own_offsets, own_j


def _from_sphref(*objects: object) -> bool:
    """True when every object's class is one of :mod:`sphref`'s own (those go
    in the on-disk compile cache; see :mod:`sphref.backends.numba_kernels`)."""
    return all(o is None or type(o).__module__.startswith("sphref.") for o in objects)


_loops: dict[bool, numba_kernels.PhysicsLoops] = {}


def _physics_loops(cache: bool) -> numba_kernels.PhysicsLoops:
    """The compiled loops that hold physics (one set per process, cached on
    disk or not)."""
    if cache not in _loops:
        _loops[cache] = numba_kernels.physics_loops(numba_kernels.PHYSICS_STAMP, cache)
    return _loops[cache]


#: seconds a cold cache's compiling takes, for the line said meanwhile
#: (measured on a 2-core host, benchmarks/SOLVER_RESULTS.md): the pair loop
#: and the state rows in this process, the neighbour search, the leap-frog's
#: updates and the other fixed loops in the second
COMPILE_SECONDS = {"here": 7.0, "there": 6.0}


def _start_compiling(names: tuple[str, ...]) -> Any:
    """A second Python process compiling the loops ``names``
    (:func:`sphref.backends.numba_kernels.compile_fixed_loops`) into the
    on-disk cache (one thread, its workers asleep), or ``None`` if it cannot
    be started."""
    import subprocess
    import sys
    from pathlib import Path

    package_root = str(Path(numba_kernels.__file__).resolve().parents[2])
    path = os.pathsep.join(p for p in (package_root, os.environ.get("PYTHONPATH", "")) if p)
    env = dict(os.environ, PYTHONPATH=path)
    code = f"from sphref.backends import numba_kernels; numba_kernels.compile_fixed_loops({names!r})"
    try:
        return subprocess.Popen(
            [sys.executable, "-c", code], env=env, stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL
        )
    except OSError:
        return None


def _finish_compiling(process: Any) -> None:
    """Wait for :func:`_start_compiling`'s process (what it did not finish,
    this process compiles itself)."""
    try:
        process.wait(timeout=600)
    except Exception:  # noqa: BLE001 - a stuck or failed helper changes nothing but the wait
        process.kill()


class NumbaBackend(Backend):
    """The compiled backend: rates ``d rho/dt`` (eq. 5) and ``d v/dt`` (eq. 6 plus ``Pi_a``) of every
    particle from a sorted half pair list (see the module docstring).

    Pairs beyond the kernel's support (the skin) contribute nothing; boundary
    particles get rates like any other (the solver discards them).
    ``threads``: worker threads (default :func:`default_threads`); the
    result is the same to the bit for any number.
    """

    name = "numba"

    def __init__(
        self,
        h: float,
        eos: EquationOfState,
        viscous: ViscousTerm | None,
        *,
        threads: int | None = None,
        kernel: Kernel = GAUSSIAN,
        box: Periodic = NOT_PERIODIC,
    ) -> None:
        super().__init__(h, eos, viscous, threads=threads, kernel=kernel, box=box)
        self._cached = _from_sphref(eos, viscous, kernel)
        self._loops = _physics_loops(self._cached)
        self._predicted: FloatArray = np.empty((3, 0))
        self._layout_key: tuple[Any, ...] | None = None
        self._layout: tuple[IndexArray, IndexArray, int] | None = None
        self._offsets_key: tuple[Any, ...] | None = None
        self._offsets_of_i: IndexArray | None = None
        self._identity_order: IndexArray = np.zeros(0, dtype=np.int32)
        #: the pair loop's work arrays: state rows and buffer (made to size in _rates)
        self._work: tuple[FloatArray, FloatArray] = (np.empty((0, 0)), np.empty((0, 3)))

    def prepare(self, log: Callable[[str], None] | None = None) -> None:
        """Compile every loop the run's steps call, before the first step
        (:func:`sphref.backends.numba_kernels.entry_points`), and say so to
        ``log`` when that takes a while: nothing when everything is in the
        on-disk cache already (a second run: loading takes about a second).

        From a cold cache the loops whose types never change (the
        neighbour search of the run's kind of box, sums, checks:
        :data:`~sphref.backends.numba_kernels.PLAIN_LOOPS`; the leap-frog's
        updates, :data:`~sphref.backends.numba_kernels.UPDATE_LOOPS`, when
        the run's physics is :mod:`sphref`'s own and so cached) are
        compiled by a second Python process into the cache while this one
        compiles the pair loop for this kernel and term and the state rows
        for this EOS; this process then loads the others. On a machine with
        two free cores the wait is about halved. Where that process cannot
        run, this one compiles everything. Each loop is compiled without
        being run (:meth:`~sphref.backends.numba_kernels.EntryPoint.compile`)."""
        entries = numba_kernels.entry_points(
            self._loops, self.eos, self.viscous, self.kernel, self.h, self.box
        )
        ready = [numba_kernels.is_ready(e) for e in entries]
        if None in ready:  # Numba's cache cannot be asked: each loop compiles (or loads) on first use
            return
        cold = [e for e, known in zip(entries, ready, strict=True) if not known]
        if not cold:
            return
        import time

        started = time.perf_counter()
        # the updates' loops are this process's own unless cached on disk
        fixed = numba_kernels.PLAIN_LOOPS + (numba_kernels.UPDATE_LOOPS if self._cached else ())
        there = tuple(e.name for e in cold if e.name in fixed)
        helper = _start_compiling(there) if there else None
        here = [e for e in cold if e.name not in there]
        if log is not None:
            log(self._compile_line(bool(here), bool(there)))
        for entry in here:
            entry.compile()
        if helper is not None:
            _finish_compiling(helper)
        for entry in cold:  # load what the other process compiled (or compile it, if it failed)
            entry.compile()
        if log is not None:
            log(f"compiled in {time.perf_counter() - started:.1f} s")

    def _compile_line(self, here: bool, there: bool) -> str:
        """The line said while compiling (:meth:`prepare`)."""
        what = "/".join(
            (
                "inviscid" if self.viscous is None else self.viscous.key,
                self.eos.key,
                self.kernel.key,
            )
        )
        seconds = max(COMPILE_SECONDS["here"] if here else 0.0, COMPILE_SECONDS["there"] if there else 0.0)
        if here and not self._cached:
            return (
                f"compiling the Numba loops for {what} (a kernel, term or EOS defined outside sphref:"
                f" not cached, compiled in every process): about {seconds:.0f} s"
            )
        return f"compiling the Numba loops for {what}, once per machine: about {seconds:.0f} s"

    def max_squared_norm(self, u: FloatArray, v: FloatArray) -> float:
        """``max (u^2 + v^2)``."""
        return float(numba_kernels.max_squared_norm(u, v))

    # the signature of Backend.kick_drift_predict (backends/base.py)
    def kick_drift_predict(
        self,
        x: FloatArray,
        y: FloatArray,
        vx: FloatArray,
        vy: FloatArray,
        rho: FloatArray,
        ax: FloatArray,
        ay: FloatArray,
        drho: FloatArray,
        dt: float,
    ) -> tuple[Rates, Rates]:
        """:meth:`Backend.kick_drift_predict` in one compiled pass,
        in place: the halves are ``vx``, ``vy``, ``rho`` themselves, updated
        (the step does not need ``v_n`` again), and the predictions are rows
        of a ``(3, N)`` array kept for the next call, which overwrites them.
        No array of ``N`` is made per step (peak memory)."""
        n = x.shape[0]
        if self._predicted.shape[1] != n:
            self._predicted = np.empty((3, n))
        predicted = self._predicted
        self._loops.kick_drift_predict(x, y, vx, vy, rho, ax, ay, drho, 0.5 * dt, dt, predicted, self.box)
        return (vx, vy, rho), (predicted[0], predicted[1], predicted[2])

    def final_kick(
        self,
        halves: tuple[FloatArray, FloatArray, FloatArray],
        rates: tuple[FloatArray, FloatArray, FloatArray],
        dt: float,
    ) -> tuple[FloatArray, FloatArray, FloatArray]:
        """:meth:`Backend.final_kick` in one compiled pass."""
        vx, vy, rho = halves
        self._loops.final_kick(vx, vy, rho, *rates, 0.5 * dt)
        return vx, vy, rho

    def clearly_sound(self, particles: Particles, limits: Bounds) -> bool:
        """``True`` only if none of :meth:`sphref.solver.Simulation.check`'s
        tests can fire: every value finite and at most ``1e300 / N`` in size
        (so no sum of ``N`` of them overflows), the fluid density within the
        band, every particle within the domain, and the kinetic energy below
        its bound by more than ``4 N`` units of round-off (a sum of ``N``
        non-negative terms in another order differs by less than ``N``
        units relative). Otherwise ``False``: the check runs as written."""
        p = particles
        n = p.n
        if n == 0:
            return False
        s = numba_kernels.state_summary(p.x, p.y, p.vx, p.vy, p.rho, p.mass, p.is_boundary)
        if s[0] != 0 or s[1] > 1e300 / n:
            return False
        lo, hi = limits.density_band
        if s[2] <= s[3] and not (lo <= s[2] and s[3] <= hi):  # (no fluid: no density test)
            return False
        if limits.domain is not None:
            xmin, xmax, ymin, ymax = limits.domain
            if not (xmin <= s[4] and s[5] <= xmax and ymin <= s[6] and s[7] <= ymax):
                return False
        if limits.max_kinetic_energy is not None:
            energy = 0.5 * float(s[8])
            if not energy * (1.0 + 4.0 * n * np.finfo(np.float64).eps) < limits.max_kinetic_energy:
                return False
        return True

    def neighbour_list(
        self,
        radius: float,
        skin: float,
        *,
        drop_both: ArrayLike | None = None,
        always_rebuild: bool = False,
    ) -> CellListNeighbours:
        """The solver's neighbour list for this backend: the cell-list build."""
        return CellListNeighbours(
            radius,
            skin,
            drop_both=drop_both,
            always_rebuild=always_rebuild,
            threads=self.threads,
            box=self.box,
        )

    def _identity(self, n: int) -> IndexArray:
        """``0, 1, ..., n - 1`` (int32): the order of a list given in the
        particles' own indices (kept between calls)."""
        if self._identity_order.size != n:
            self._identity_order = np.arange(n, dtype=np.int32)
        return self._identity_order

    def _offsets(self, i: IndexArray, n: int) -> IndexArray:
        """The run starts of a half list given as ``(i, j)``, computed once per
        ``i`` (recognised by a weak reference, like the tuned backend); no
        particles, no pairs: ``[0]``."""
        if n == 0:
            return np.zeros(1, np.int64)
        key = self._offsets_key
        if key is not None and self._offsets_of_i is not None and key[0]() is i and key[1:] == (i.size, n):
            return self._offsets_of_i
        self._offsets_key = (weakref.ref(i), i.size, n)
        self._offsets_of_i = numba_kernels.offsets_of(i, n)
        return self._offsets_of_i

    def _blocks(self, offsets: IndexArray, j: IndexArray, n: int) -> tuple[IndexArray, IndexArray, int]:
        """``(block_starts, block_ends, max_run)`` of a half list, computed
        once per list (recognised by weak references to ``offsets`` and
        ``j``): block ``k``'s particles start at ``block_starts[k]`` and its
        pairs write to particles below ``block_ends[k]``."""
        key = self._layout_key
        if (
            key is not None
            and self._layout is not None
            and key[0]() is offsets
            and key[1]() is j
            and key[2:] == (j.size, n)
        ):
            return self._layout
        max_run = int(numba_kernels.longest_run(offsets))
        # blocks merge pairwise until every block's partners stay below the
        # start of the block after next
        n_blocks = N_BLOCKS if n >= 64 * N_BLOCKS else 1
        while True:
            starts = np.array([n * k // n_blocks for k in range(n_blocks + 1)], dtype=np.int64)
            ends = numba_kernels.block_ends(offsets, np.ascontiguousarray(j), starts)
            if n_blocks == 1 or bool(np.all(ends[:-2] <= starts[2:-1])):
                break
            n_blocks //= 2
        self._layout_key = (weakref.ref(offsets), weakref.ref(j), j.size, n)
        self._layout = (starts, ends, max_run)
        return self._layout

    # the signatures of Backend.evaluate and rates, repeated by every backend (backends/base.py)
    def evaluate(
        self,
        x: ArrayLike,
        y: ArrayLike,
        vx: ArrayLike,
        vy: ArrayLike,
        rho: ArrayLike,
        mass: ArrayLike,
        i: IndexArray,
        j: IndexArray,
        *,
        uniform_mass: float | None = None,
        viscous_weight: ArrayLike | None = None,
    ) -> Rates:
        """Return ``(drho_dt, ax, ay)`` for all particles. ``i, j``: sorted half
        pair list. ``uniform_mass`` is accepted for the shared interface (this
        backend always uses ``mass``); ``viscous_weight``: the per-particle
        ``s_a`` of :func:`sphref.equations.viscous_weights` (``None``: all 1)."""
        n = np.shape(x)[0]
        return self._rates(
            x, y, vx, vy, rho, mass, self._identity(n), self._offsets(i, n), j, viscous_weight=viscous_weight
        )

    def rates(
        self,
        neighbours: NeighbourList,
        x: FloatArray,
        y: FloatArray,
        vx: FloatArray,
        vy: FloatArray,
        rho: FloatArray,
        mass: FloatArray,
        *,
        uniform_mass: float | None = None,
        viscous_weight: FloatArray | None = None,
        out: Rates | None = None,
    ) -> Rates:
        """:meth:`evaluate` over the solver's neighbour list: a cell list in
        its cell order (:meth:`CellListNeighbours.cell_list`: the pairs'
        sums in that order, the rates back in the particles' order), any
        other list's ``(i, j)`` as they are. ``out``: three arrays to write the rates
        into (and return) instead of new ones; ``viscous_weight`` as in
        :meth:`evaluate`."""
        n = np.shape(x)[0]
        if isinstance(neighbours, CellListNeighbours):
            order, offsets, j = neighbours.cell_list()
        else:
            order, offsets, j = self._identity(n), self._offsets(neighbours.i, n), neighbours.j
        return self._rates(x, y, vx, vy, rho, mass, order, offsets, j, out, viscous_weight=viscous_weight)

    def _rates(
        self,
        x: ArrayLike,
        y: ArrayLike,
        vx: ArrayLike,
        vy: ArrayLike,
        rho: ArrayLike,
        mass: ArrayLike,
        order: IndexArray,
        offsets: IndexArray,
        j: IndexArray,
        out: tuple[FloatArray, FloatArray, FloatArray] | None = None,
        *,
        viscous_weight: ArrayLike | None = None,
    ) -> tuple[FloatArray, FloatArray, FloatArray]:
        """The rates of the half list of ranks given by its run starts
        ``offsets`` and partners ``j`` (rank ``r``: the particle
        ``order[r]``), into ``out`` (three float64 arrays of length N) or
        new arrays; ``viscous_weight``: per-particle viscous weights or
        ``None`` (all 1, passed to the loop as an empty array)."""
        xs, ys, vxs, vys, rhos, masses = (
            np.ascontiguousarray(v, dtype=np.float64) for v in (x, y, vx, vy, rho, mass)
        )
        n = xs.size
        if viscous_weight is None:
            weight = _NO_WEIGHTS
        else:
            weight = np.ascontiguousarray(viscous_weight, dtype=np.float64)
            if weight.shape != (n,):
                raise ValueError(f"viscous_weight must have shape ({n},), got {weight.shape}")
        if out is None:
            out = (np.empty(n), np.empty(n), np.empty(n))
        elif any(a.shape != (n,) or a.dtype != np.float64 or not a.flags.c_contiguous for a in out):
            raise ValueError(f"out must be three C-contiguous float64 arrays of length {n}")
        if n == 0:
            return out
        starts, ends, max_run = self._blocks(offsets, j, n)
        rows = int((ends - starts[:-1]).sum())
        # work arrays, kept between calls (fresh ones cost page faults); the
        # buffer's rows change a little with each neighbour build, so it keeps
        # some room
        state, buffer = self._work
        if state.shape[0] != n:
            state = np.empty((n, len(numba_kernels.STATE_COLUMNS)))
        if buffer.shape[0] < rows:
            buffer = np.empty((rows + rows // BUFFER_ROOM, 3))
        self._work = (state, buffer)
        numba_kernels.rates(
            self._loops,
            _threads_for(self.threads),
            starts,
            ends,
            order,
            offsets,
            np.ascontiguousarray(j),
            xs,
            ys,
            vxs,
            vys,
            rhos,
            masses,
            weight,
            self.eos,
            self.viscous,
            self.h,
            self.kernel,
            max(max_run, 1),
            state,
            buffer,
            *out,
            self.box.x_length,
            self.box.y_length,
        )
        return out
