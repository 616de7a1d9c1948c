"""The WCSPH right-hand side (SPEC §3): continuity (eq. 5), the symmetric
pressure gradient (eq. 6) and a viscous term (SPEC §4), over a half pair list.

Each physical term is its own function of one chunk of pairs, returning the
pair quantity ``G_ab`` with ``G_ba = -G_ab`` (or, for the continuity
equation, the pair-symmetric ``v_ab . grad_a W_ab``), so one term can be
swapped without touching the others. :class:`RightHandSide` makes a single
pass over the pair list in chunks of :data:`PAIR_CHUNK` pairs; for each chunk
it gathers the pair data once, calls the three term functions and adds
their sums onto both particles of each pair: segment sums (``np.add.reduceat``)
over the sorted ``a`` side, ``np.bincount`` over the ``b`` side (fixed order:
same inputs, same bits). The ``a``-side values are repeats of per-particle
values over the runs of equal ``a`` (``np.repeat``, ~3x cheaper than a
gather), the ``b``-side ones gathers with ``mode="clip"`` (``"raise"``
buffers the output, 1.5x slower). Two worker threads each take one of two
fixed blocks of chunks (see :class:`RightHandSide`).

With the Gaussian kernel (SPEC §2) ``grad_a W_ab = F_ab r_ab`` with
``F_ab = -(2/h^2) W_ab``, which every term below uses.

Cost: about 28 pairs per particle with ``h = 1.33 dx`` (half list, plus the
neighbour skin); roughly 20 ns per pair per step on one thread (Morris, Tait,
measured at load ~1) and about 15 ns in wall time with two threads.
"""
from __future__ import annotations

import inspect
import os
import weakref
from concurrent.futures import ThreadPoolExecutor
from typing import NamedTuple

import numpy as np

from . import kernel
from .viscosity import PairData, ViscousTerm

#: Pairs per chunk: the chunk's ~20 pair buffers (400 kB each) stay in the
#: L2/L3 caches (200 000 was measured 1.6x faster than whole-array
#: expressions; 50 000 is as fast or a little faster, and keeps the two
#: threads' buffers at 8 MB each).
PAIR_CHUNK = 50_000

#: Blocks a pair list of more than one chunk is cut into, each summed into its
#: own arrays; fixed, so that the result does not depend on the number of threads.
N_BLOCKS = 2

# stands in for r^2 = 0 in terms that divide by r^2: there v_ab . r_ab = 0
# too, so the pair contributes exactly zero instead of 0/0
_TINY_R2 = 1e-300


def continuity_pair(
    pair: PairData, grad_factor: np.ndarray, *, out: np.ndarray | None = None,
    scratch: np.ndarray | None = None,
) -> np.ndarray:
    """``v_ab . grad_a W_ab`` per pair (eq. 5: ``d rho_a/dt = sum_b m_b v_ab . grad_a W_ab``).

    Symmetric in ``a, b`` (both factors change sign), so particle ``b`` gets
    ``m_a`` times the same value.
    """
    rate = np.multiply(pair.dvx, pair.dx, out=out)
    # fused: rate += dvy * dy without a temporary (reuse grad_factor's shape)
    rate += np.multiply(pair.dvy, pair.dy, out=scratch) if scratch is not None else pair.dvy * pair.dy
    rate *= grad_factor
    return rate


def pressure_pair(
    pair: PairData, grad_factor: np.ndarray, p_over_rho2_a: np.ndarray, p_over_rho2_b: np.ndarray,
    *, out: tuple[np.ndarray, np.ndarray] | None = None,
) -> tuple[np.ndarray, np.ndarray]:
    """``G_ab = -(P_a/rho_a^2 + P_b/rho_b^2) grad_a W_ab`` (eq. 6), antisymmetric.

    Overwrites ``p_over_rho2_a`` (a per-chunk gather) with the pair scalar.
    """
    scalar = np.add(p_over_rho2_a, p_over_rho2_b, out=p_over_rho2_a)
    scalar *= grad_factor
    np.negative(scalar, out=scalar)
    out_x, out_y = out if out is not None else (None, None)
    return np.multiply(scalar, pair.dx, out=out_x), np.multiply(scalar, pair.dy, out=out_y)


def viscous_pair(term: ViscousTerm, pair: PairData) -> tuple[np.ndarray, np.ndarray]:
    """``G_ab`` of the viscous term (``Pi_a = sum_b m_b G_ab``, SPEC §4)."""
    return term.pair_term(pair)


class _Workspace:
    """Preallocated per-chunk buffers: every hot-loop operation writes into
    one of these (``out=``), so no chunk-sized array is allocated per step
    (fresh chunk-sized arrays cost page faults, measured 2x on the whole RHS).
    One per worker thread."""

    FLOAT_NAMES = ("scratch", "dx", "dy", "dvx", "dvy", "r2", "w", "grad", "rho_b",
                   "p_b", "rate", "tmp", "gx", "gy", "vgx", "vgy")

    def __init__(self, size: int) -> None:
        self.size = size
        for name in self.FLOAT_NAMES:
            setattr(self, name, np.empty(size))
        self.inside = np.empty(size, dtype=bool)
        self.local = np.empty(size, dtype=np.intp)
        self._views: dict[int, dict[str, np.ndarray]] = {}

    def view(self, n: int) -> dict[str, np.ndarray]:
        """The buffers cut to ``n`` (cached: a block has at most two chunk sizes)."""
        views = self._views.get(n)
        if views is None:
            names = self.FLOAT_NAMES + ("inside", "local")
            views = self._views[n] = {name: getattr(self, name)[:n] for name in names}
        return views


class _Chunk(NamedTuple):
    start: int
    stop: int
    a_particles: np.ndarray  # the distinct a of the chunk (ascending)
    run_starts: np.ndarray  # where each a-run starts, chunk-relative (reduceat)
    run_lengths: np.ndarray  # pairs per a-run (np.repeat of a-side values)
    b_lo: int
    b_hi: int


def default_threads() -> int:
    """Worker threads of :class:`RightHandSide` by default: ``min(2, cpu count)``."""
    return max(1, min(2, os.cpu_count() or 1))


class RightHandSide:
    """Rates ``d rho/dt`` (eq. 5) and ``d v/dt`` (eq. 6 plus ``Pi_a``) of every
    particle, given a half pair list within (at least) the kernel support.

    Pairs of the list farther apart than ``3h`` (the neighbour skin) get
    ``W = 0`` and contribute nothing. Rates of boundary particles are computed
    like any other; the solver discards them (SPEC §6).

    Threads: a pair list longer than one chunk is cut into :data:`N_BLOCKS`
    contiguous blocks of equal size (always that many, whatever ``threads``
    is); each block is summed into its own private arrays and the blocks are
    added in block order after the join. ``threads`` (default
    :func:`default_threads`) only decides how many blocks run at once, so 1
    and 2 threads give the same bits. NumPy releases the GIL in the gathers,
    ufuncs, ``reduceat``, ``bincount`` and fancy ``+=`` of the loop (measured
    from the threads' states: both runnable in ~90 % of samples); ``np.repeat``
    holds it, but is short. One evaluation at a time per object (the
    workspaces are reused).
    """

    def __init__(self, h: float, eos, viscous: ViscousTerm | None, *, chunk: int = PAIR_CHUNK,
                 threads: int | None = None):
        self.h = float(h)
        self.eos = eos
        self.viscous = viscous
        for name, value in (("chunk", chunk), ("threads", threads)):
            if value is not None and (isinstance(value, bool) or not isinstance(value, (int, np.integer))
                                      or value < 1):
                raise ValueError(f"{name} must be a whole number >= 1, got {value!r}")
        self.chunk = int(chunk)
        self.threads = default_threads() if threads is None else int(threads)
        self._viscous_out = viscous is not None and "out" in inspect.signature(viscous.pair_term).parameters
        self._bounds_key: tuple | None = None
        self._blocks: list[list[_Chunk]] = []
        self._work: list[_Workspace | None] = [None] * N_BLOCKS
        self._executor: ThreadPoolExecutor | None = None

    def _chunk_bounds(self, i: np.ndarray, j: np.ndarray, n: int) -> list[list[_Chunk]]:
        # the chunks of each block: depend only on the pair list (and chunk
        # size), so they are computed once per neighbour build. The list is
        # recognised by weak references (an id() can be reused by a new list)
        key = self._bounds_key
        if (key is None or key[0]() is not i or key[1]() is not j
                or key[2:] != (i.size, n, self.chunk)):
            blocks = []
            # a list of one chunk stays one block (cutting it would only change
            # its summation order); the cut is a function of the list alone
            n_blocks = N_BLOCKS if i.size > self.chunk else 1
            edges = [i.size * k // n_blocks for k in range(n_blocks + 1)]
            for lo, hi in zip(edges[:-1], edges[1:]):
                chunks = []
                for start in range(lo, hi, self.chunk):
                    stop = min(start + self.chunk, hi)
                    a = i[start:stop]
                    b = j[start:stop]
                    # a is sorted: its runs are contiguous, so the a-side sums are
                    # segment sums (np.add.reduceat, ~3x faster than a bincount over
                    # runs of equal indices, whose adds wait on each other) and the
                    # a-side values a repeat of per-particle values (~3x faster than
                    # a gather)
                    run_starts = np.flatnonzero(np.diff(a, prepend=-1))
                    run_lengths = np.diff(run_starts, append=a.size)
                    chunks.append(_Chunk(start, stop, a[run_starts].copy(), run_starts, run_lengths,
                                         int(b.min()), int(b.max()) + 1))
                blocks.append(chunks)
            self._blocks = blocks
            self._bounds_key = (weakref.ref(i), weakref.ref(j), i.size, n, self.chunk)
        return self._blocks

    def evaluate(self, x, y, vx, vy, rho, mass, i: np.ndarray, j: np.ndarray,
                 *, uniform_mass: float | None = None):
        """Return ``(drho_dt, ax, ay)`` for all particles.

        ``i, j``: sorted half pair list. ``uniform_mass``: the common mass when
        all particles have it (then the mass factor is applied per particle
        after the sums instead of per pair).
        """
        n = x.size
        fields = (np.ascontiguousarray(x, dtype=np.float64), np.ascontiguousarray(y, dtype=np.float64),
                  np.ascontiguousarray(vx, dtype=np.float64), np.ascontiguousarray(vy, dtype=np.float64),
                  np.ascontiguousarray(rho, dtype=np.float64))
        p_over_rho2 = self.eos.pressure(rho) / (rho * rho)
        mass = None if uniform_mass is not None else np.ascontiguousarray(mass, dtype=np.float64)
        blocks = self._chunk_bounds(i, j, n)
        jobs = [(k, chunks, fields, p_over_rho2, mass, j, n) for k, chunks in enumerate(blocks)]
        if self.threads > 1 and sum(bool(c) for c in blocks) > 1:
            # the calling thread takes the first block, the workers the others
            if self._executor is None:
                self._executor = ThreadPoolExecutor(max_workers=min(self.threads, N_BLOCKS) - 1,
                                                    thread_name_prefix="sphref-rhs")
            futures = [self._executor.submit(self._block_sums, *job) for job in jobs[1:]]
            sums = [self._block_sums(*jobs[0])] + [f.result() for f in futures]
        else:
            sums = [self._block_sums(*job) for job in jobs]
        # blocks added in block order: the same bits for any number of threads
        drho, ax, ay = sums[0]
        for block_drho, block_ax, block_ay in sums[1:]:
            drho += block_drho
            ax += block_ax
            ay += block_ay
        if uniform_mass is not None:
            drho *= uniform_mass
            ax *= uniform_mass
            ay *= uniform_mass
        return drho, ax, ay

    def _block_sums(self, k, chunks, fields, p_over_rho2, mass, j, n):
        """The rates from the pairs of one block, into arrays of its own."""
        drho = np.zeros(n)
        ax = np.zeros(n)
        ay = np.zeros(n)
        if not chunks:
            return drho, ax, ay
        x, y, vx, vy, rho = fields
        h2 = self.h * self.h
        norm = kernel.normalisation(self.h)
        support2 = kernel.support_radius(self.h) ** 2
        minus_inv_h2 = -1.0 / h2
        grad_scale = -2.0 / h2
        viscous = self.viscous
        safe_r2 = viscous is not None and viscous.divides_by_r2
        size = max(c.stop - c.start for c in chunks)
        if self._work[k] is None or self._work[k].size < size:
            self._work[k] = _Workspace(size)
        workspace = self._work[k]
        take, sub, mul, repeat, reduceat = np.take, np.subtract, np.multiply, np.repeat, np.add.reduceat
        for start, stop, a_particles, run_starts, run_lengths, b_lo, b_hi in chunks:
            b = j[start:stop]
            v = workspace.view(stop - start)
            tmp = v["tmp"]
            dx, dy, dvx, dvy = v["dx"], v["dy"], v["dvx"], v["dvy"]
            # mode="clip": the indices are valid, and "raise" buffers the output (1.5x slower)
            for field_values, diff in ((x, dx), (y, dy), (vx, dvx), (vy, dvy)):
                take(field_values, b, out=diff, mode="clip")
                sub(repeat(field_values[a_particles], run_lengths), diff, out=diff)
            r2, w = v["r2"], v["w"]
            mul(dx, dx, out=r2)
            mul(dy, dy, out=tmp)
            r2 += tmp
            mul(r2, minus_inv_h2, out=w)
            np.exp(w, out=w)
            w *= norm
            np.less_equal(r2, support2, out=v["inside"])
            w *= v["inside"]  # the skin's extra pairs: outside the support, W = 0
            rho_a = repeat(rho[a_particles], run_lengths)
            rho_b = take(rho, b, out=v["rho_b"], mode="clip")
            if safe_r2:
                r2_for_terms = np.maximum(r2, _TINY_R2, out=tmp)
            else:
                r2_for_terms = r2
            pair = PairData(dx, dy, dvx, dvy, r2_for_terms, w, rho_a, rho_b)
            grad_factor = mul(w, grad_scale, out=v["grad"])

            rate = continuity_pair(pair, grad_factor, out=v["rate"], scratch=v["scratch"])
            gx, gy = pressure_pair(pair, grad_factor, repeat(p_over_rho2[a_particles], run_lengths),
                                   take(p_over_rho2, b, out=v["p_b"], mode="clip"), out=(v["gx"], v["gy"]))
            if viscous is not None:
                if self._viscous_out:
                    vgx, vgy = viscous.pair_term(pair, out=(v["vgx"], v["vgy"]))
                else:
                    vgx, vgy = viscous_pair(viscous, pair)
                gx += vgx
                gy += vgy

            local = v["local"]
            nb = b_hi - b_lo
            if mass is not None:
                m_b = take(mass, b, out=tmp, mode="clip")
                # scratch, vgx and vgy are free here (their terms are summed in)
                sums_a = (reduceat(mul(rate, m_b, out=v["scratch"]), run_starts),
                          reduceat(mul(gx, m_b, out=v["vgx"]), run_starts),
                          reduceat(mul(gy, m_b, out=v["vgy"]), run_starts))
                m_a = repeat(mass[a_particles], run_lengths)
                rate *= m_a
                gx *= m_a
                gy *= m_a
            else:
                sums_a = (reduceat(rate, run_starts), reduceat(gx, run_starts),
                          reduceat(gy, run_starts))
            # a_particles are distinct, so the fancy += adds each sum once
            drho[a_particles] += sums_a[0]
            ax[a_particles] += sums_a[1]
            ay[a_particles] += sums_a[2]
            sub(b, b_lo, out=local)
            drho[b_lo:b_hi] += np.bincount(local, rate, nb)
            ax[b_lo:b_hi] -= np.bincount(local, gx, nb)
            ay[b_lo:b_hi] -= np.bincount(local, gy, nb)
        return drho, ax, ay
