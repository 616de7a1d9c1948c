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
same inputs, same bits).

With the Gaussian kernel (SPEC §2) ``grad_a W_ab = F_ab r_ab`` with
``F_ab = -(2/h^2) W_ab``, which every term below uses.

Cost: about 25 pairs per particle with ``h = 1.33 dx`` (half list, plus the
neighbour skin); roughly 30 ns per pair per step on one core.
"""
from __future__ import annotations

import numpy as np

from . import kernel
from .viscosity import PairData, ViscousTerm

#: Pairs per block: the block's pair arrays stay in cache (measured 1.6x
#: faster than whole-array expressions).
PAIR_CHUNK = 200_000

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
    (fresh 1.6 MB arrays cost page faults, measured 2x on the whole RHS)."""

    FLOAT_NAMES = ("x_a", "dx", "dy", "dvx", "dvy", "r2", "w", "grad", "rho_a", "rho_b",
                   "p_a", "p_b", "rate", "tmp", "gx", "gy")

    def __init__(self, size: int) -> None:
        for name in self.FLOAT_NAMES:
            setattr(self, name, np.empty(size))
        self.inside = np.empty(size, dtype=bool)
        self.local = np.empty(size, dtype=np.intp)

    def view(self, n: int) -> dict[str, np.ndarray]:
        names = self.FLOAT_NAMES + ("inside", "local")
        return {name: getattr(self, name)[:n] for name in names}


class RightHandSide:
    """Rates ``d rho/dt`` (eq. 5) and ``d v/dt`` (eq. 6 plus ``Pi_a``) of every
    particle, given a half pair list within (at least) the kernel support.

    Pairs of the list farther apart than ``3h`` (the neighbour skin) get
    ``W = 0`` and contribute nothing. Rates of boundary particles are computed
    like any other; the solver discards them (SPEC §6).
    """

    def __init__(self, h: float, eos, viscous: ViscousTerm | None, *, chunk: int = PAIR_CHUNK):
        self.h = float(h)
        self.eos = eos
        self.viscous = viscous
        self.chunk = int(chunk)
        self._bounds_key: tuple | None = None
        self._bounds: list[tuple] = []
        self._work: _Workspace | None = None

    def _chunk_bounds(self, i: np.ndarray, j: np.ndarray, n: int):
        # (start, stop, a particles, their run starts, b_lo, b_hi) per chunk: depends only on the
        # pair list, so it is computed once per neighbour build
        key = (id(i), id(j), i.size, n)
        if key != self._bounds_key:
            bounds = []
            for start in range(0, i.size, self.chunk):
                stop = min(start + self.chunk, i.size)
                a = i[start:stop]
                b = j[start:stop]
                # a is sorted: its runs are contiguous, so the a-side sums are
                # segment sums (np.add.reduceat, ~3x faster than a bincount over
                # runs of equal indices, whose adds wait on each other)
                run_starts = np.flatnonzero(np.diff(a, prepend=-1))
                bounds.append((start, stop, a[run_starts].copy(), run_starts,
                               int(b.min()), int(b.max()) + 1))
            self._bounds, self._bounds_key = bounds, key
        return self._bounds

    def evaluate(self, x, y, vx, vy, rho, mass, i: np.ndarray, j: np.ndarray,
                 *, uniform_mass: float | None = None):
        """Return ``(drho_dt, ax, ay)`` for all particles.

        ``i, j``: sorted half pair list. ``uniform_mass``: the common mass when
        all particles have it (then the mass factor is applied per particle
        after the sums instead of per pair).
        """
        n = x.size
        h2 = self.h * self.h
        norm = kernel.normalisation(self.h)
        support2 = kernel.support_radius(self.h) ** 2
        minus_inv_h2 = -1.0 / h2
        grad_scale = -2.0 / h2
        p_over_rho2 = self.eos.pressure(rho) / (rho * rho)
        viscous = self.viscous
        safe_r2 = viscous is not None and viscous.divides_by_r2
        if self._work is None or self._work.x_a.size < min(self.chunk, i.size):
            self._work = _Workspace(max(1, min(self.chunk, i.size)))
        take, sub, mul = np.take, np.subtract, np.multiply

        drho = np.zeros(n)
        ax = np.zeros(n)
        ay = np.zeros(n)
        reduceat = np.add.reduceat
        for start, stop, a_particles, run_starts, b_lo, b_hi in self._chunk_bounds(i, j, n):
            a = i[start:stop]
            b = j[start:stop]
            v = self._work.view(stop - start)
            x_a, tmp = v["x_a"], v["tmp"]
            dx, dy, dvx, dvy = v["dx"], v["dy"], v["dvx"], v["dvy"]
            for field_values, diff in ((x, dx), (y, dy), (vx, dvx), (vy, dvy)):
                take(field_values, a, out=x_a)
                take(field_values, b, out=diff)
                sub(x_a, diff, out=diff)
            r2, w = v["r2"], v["w"]
            mul(dx, dx, out=r2)
            mul(dy, dy, out=tmp)
            r2 += tmp
            mul(r2, minus_inv_h2, out=w)
            np.exp(w, out=w)
            w *= norm
            np.less_equal(r2, support2, out=v["inside"])
            w *= v["inside"]  # the skin's extra pairs: outside the support, W = 0
            rho_a, rho_b = take(rho, a, out=v["rho_a"]), take(rho, b, out=v["rho_b"])
            if safe_r2:
                r2_for_terms = np.maximum(r2, _TINY_R2, out=tmp)
            else:
                r2_for_terms = r2
            pair = PairData(dx, dy, dvx, dvy, r2_for_terms, w, rho_a, rho_b)
            grad_factor = mul(w, grad_scale, out=v["grad"])

            rate = continuity_pair(pair, grad_factor, out=v["rate"], scratch=x_a)
            gx, gy = pressure_pair(pair, grad_factor, take(p_over_rho2, a, out=v["p_a"]),
                                   take(p_over_rho2, b, out=v["p_b"]), out=(v["gx"], v["gy"]))
            if viscous is not None:
                vgx, vgy = viscous_pair(viscous, pair)
                gx += vgx
                gy += vgy

            local = v["local"]
            nb = b_hi - b_lo
            if uniform_mass is None:
                m_b = take(mass, b, out=tmp)
                sums_a = (reduceat(rate * m_b, run_starts), reduceat(gx * m_b, run_starts),
                          reduceat(gy * m_b, run_starts))
                m_a = take(mass, a, out=tmp)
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
        if uniform_mass is not None:
            drho *= uniform_mass
            ax *= uniform_mass
            ay *= uniform_mass
        return drho, ax, ay
