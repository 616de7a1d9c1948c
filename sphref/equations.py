"""The WCSPH right-hand side (SPEC §3): continuity (eq. 5), the symmetric
pressure gradient (eq. 6) and a viscous term (SPEC §4), over a half pair list.

Each physical term is its own function of one chunk of pairs, returning the
pair quantity ``G_ab`` with ``G_ba = -G_ab`` (or, for the continuity
equation, the pair-symmetric ``v_ab . grad_a W_ab``), so one term can be
swapped without touching the others. :class:`RightHandSide` makes a single
pass over the pair list in chunks of :data:`PAIR_CHUNK` pairs; for each chunk
it gathers the pair data once, calls the three term functions and scatters
their sums onto both particles of each pair with ``np.bincount`` (fixed order:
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


def continuity_pair(pair: PairData, grad_factor: np.ndarray) -> np.ndarray:
    """``v_ab . grad_a W_ab`` per pair (eq. 5: ``d rho_a/dt = sum_b m_b v_ab . grad_a W_ab``).

    Symmetric in ``a, b`` (both factors change sign), so particle ``b`` gets
    ``m_a`` times the same value.
    """
    rate = pair.dvx * pair.dx
    rate += pair.dvy * pair.dy
    rate *= grad_factor
    return rate


def pressure_pair(
    pair: PairData, grad_factor: np.ndarray, p_over_rho2_a: np.ndarray, p_over_rho2_b: np.ndarray
) -> tuple[np.ndarray, np.ndarray]:
    """``G_ab = -(P_a/rho_a^2 + P_b/rho_b^2) grad_a W_ab`` (eq. 6), antisymmetric."""
    scalar = p_over_rho2_a + p_over_rho2_b
    scalar *= grad_factor
    np.negative(scalar, out=scalar)
    return scalar * pair.dx, scalar * pair.dy


def viscous_pair(term: ViscousTerm, pair: PairData) -> tuple[np.ndarray, np.ndarray]:
    """``G_ab`` of the viscous term (``Pi_a = sum_b m_b G_ab``, SPEC §4)."""
    return term.pair_term(pair)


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
        self._bounds: list[tuple[int, int, int, int, int, int]] = []

    def _chunk_bounds(self, i: np.ndarray, j: np.ndarray, n: int):
        # (start, stop, a_lo, a_hi, b_lo, b_hi) per chunk: depends only on the
        # pair list, so it is computed once per neighbour build
        key = (id(i), id(j), i.size, n)
        if key != self._bounds_key:
            bounds = []
            for start in range(0, i.size, self.chunk):
                stop = min(start + self.chunk, i.size)
                a = i[start:stop]
                b = j[start:stop]
                bounds.append((start, stop, int(a[0]), int(a[-1]) + 1, int(b.min()), int(b.max()) + 1))
            self._bounds, self._bounds_key = bounds, key
        return self._bounds

    def evaluate(self, x, y, vx, vy, rho, mass, i: np.ndarray, j: np.ndarray,
                 *, uniform_mass: float | None = None):
        """Return ``(drho_dt, ax, ay)`` for all particles.

        ``i, j``: sorted half pair list. ``uniform_mass``: the common mass when
        all particles have it (skips two gathers per pair).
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

        drho = np.zeros(n)
        ax = np.zeros(n)
        ay = np.zeros(n)
        for start, stop, a_lo, a_hi, b_lo, b_hi in self._chunk_bounds(i, j, n):
            a = i[start:stop]
            b = j[start:stop]
            dx = x[a]
            dx -= x[b]
            dy = y[a]
            dy -= y[b]
            r2 = dx * dx
            r2 += dy * dy
            w = r2 * minus_inv_h2
            np.exp(w, out=w)
            w *= norm
            w *= r2 <= support2  # the skin's extra pairs: outside the support, W = 0
            dvx = vx[a]
            dvx -= vx[b]
            dvy = vy[a]
            dvy -= vy[b]
            if safe_r2:
                r2_for_terms = np.maximum(r2, _TINY_R2)
            else:
                r2_for_terms = r2
            pair = PairData(dx, dy, dvx, dvy, r2_for_terms, w, rho[a], rho[b])
            grad_factor = w * grad_scale

            rate = continuity_pair(pair, grad_factor)
            gx, gy = pressure_pair(pair, grad_factor, p_over_rho2[a], p_over_rho2[b])
            if viscous is not None:
                vgx, vgy = viscous_pair(viscous, pair)
                gx += vgx
                gy += vgy

            a_local = a - a_lo
            b_local = b - b_lo
            na, nb = a_hi - a_lo, b_hi - b_lo
            if uniform_mass is not None:
                m = uniform_mass
                drho[a_lo:a_hi] += m * np.bincount(a_local, rate, na)
                drho[b_lo:b_hi] += m * np.bincount(b_local, rate, nb)
                ax[a_lo:a_hi] += m * np.bincount(a_local, gx, na)
                ax[b_lo:b_hi] -= m * np.bincount(b_local, gx, nb)
                ay[a_lo:a_hi] += m * np.bincount(a_local, gy, na)
                ay[b_lo:b_hi] -= m * np.bincount(b_local, gy, nb)
            else:
                m_a = mass[a]
                m_b = mass[b]
                drho[a_lo:a_hi] += np.bincount(a_local, rate * m_b, na)
                drho[b_lo:b_hi] += np.bincount(b_local, rate * m_a, nb)
                ax[a_lo:a_hi] += np.bincount(a_local, gx * m_b, na)
                ax[b_lo:b_hi] -= np.bincount(b_local, gx * m_a, nb)
                ay[a_lo:a_hi] += np.bincount(a_local, gy * m_b, na)
                ay[b_lo:b_hi] -= np.bincount(b_local, gy * m_a, nb)
        return drho, ax, ay
