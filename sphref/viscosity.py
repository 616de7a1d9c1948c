"""The five SPH viscous terms of the study (SPEC §4), each a small object
applied to pairs.

Every term here can be written as a sum over neighbours ``b`` of ``a``::

    Pi_a = sum_b m_b G_ab,        G_ba = -G_ab,

with ``G_ab`` built from the pair's separation ``r_ab = r_a - r_b``, velocity
difference ``v_ab = v_a - v_b``, kernel value ``W_ab`` and the two densities.
That antisymmetry is what conserves linear momentum (``sum_a m_a Pi_a = 0``),
and it lets the solver visit each unordered pair once. Each class therefore
exposes one method, :meth:`pair_term`, returning the x and y parts of
``G_ab`` for arrays of pairs; :func:`acceleration` sums it into ``Pi_a``.

With the Gaussian kernel, ``grad_a W_ab = -(2/h^2) W_ab r_ab`` and
``r_ab . grad_a W_ab / r^2 = -2 W_ab / h^2`` (finite: no ``eta^2``
regulariser is needed). Derivations of the continuum limits are in
``notebooks/viscous_terms.py``.

Continuum limits (2D, constant viscosity, smooth velocity):

=================  =====================================  ==========================
key                term                                   continuum limit
=================  =====================================  ==========================
``monaghan``       Monaghan–Cleary–Gingold, eqs. 10–13    ``nu lap v + 2 nu grad div v``
``cleary``         Cleary, eqs. 15–16 (``xi = 4``)        same as ``monaghan``
``morris``         Morris, eqs. 17–18                     ``nu lap v``
``takeda``         Takeda, eqs. 20–21                     ``nu lap v + (nu/3) grad div v``
``takeda-shear``   Takeda shear part only, eq. 25         ``nu lap v``
=================  =====================================  ==========================
"""
from __future__ import annotations

from dataclasses import dataclass
from typing import Protocol

import numpy as np

from . import _checks, kernel, neighbours

#: Pairs processed per block in :func:`acceleration`: the pair arrays of one
#: block stay in cache (measured 1.6x faster than whole-array expressions).
PAIR_CHUNK = 200_000

#: Cleary's fitted constant, kept as an option (SPEC §4: likely a 3D value).
CLEARY_FITTED_XI = 4.9633


@dataclass
class PairData:
    """Per-pair quantities for a block of pairs ``(a, b)``.

    ``dx, dy``: ``r_ab``; ``dvx, dvy``: ``v_ab``; ``r2 = |r_ab|^2``;
    ``w = W(|r_ab|, h)``; ``rho_a, rho_b``: the two densities.
    """

    dx: np.ndarray
    dy: np.ndarray
    dvx: np.ndarray
    dvy: np.ndarray
    r2: np.ndarray
    w: np.ndarray
    rho_a: np.ndarray
    rho_b: np.ndarray


class ViscousTerm(Protocol):
    """What the solver needs of a viscous term."""

    key: str
    #: True when ``G_ab`` divides by ``r^2`` (pairs at ``r = 0`` must be dropped)
    divides_by_r2: bool

    def pair_term(self, pair: PairData) -> tuple[np.ndarray, np.ndarray]:
        """x and y parts of ``G_ab``, with ``Pi_a = sum_b m_b G_ab``.

        The terms of this module also take ``out=(gx, gy)``: two preallocated
        arrays of the pairs' shape to write into (the solver's hot loop; same
        bits as without ``out``)."""
        ...


@dataclass(frozen=True)
class Monaghan:
    """Monaghan–Cleary–Gingold viscous term, MCGVT (the paper's eqs. 10–13).

    Artificial-viscosity form ``Pi_ab = -(alpha h c / rho_ab) v_ab.r_ab / r^2``
    with ``alpha h c = 8 nu`` in 2D (eq. 11), so::

        Pi_a = sum_b m_b (8 nu / rho_ab) (v_ab . r_ab / r^2) grad_a W_ab
             = -(16 nu / h^2) sum_b (m_b / rho_ab) (v_ab . r_ab / r^2) W_ab r_ab

    with ``rho_ab = (rho_a + rho_b) / 2`` and ``nu = mu / rho_ref``. Central
    pair forces: conserves angular momentum, and ``v_ab . r_ab = 0`` makes it
    vanish exactly for rigid rotation.
    """

    kinematic_viscosity: float
    smoothing_length: float
    key: str = "monaghan"
    divides_by_r2: bool = True

    def pair_term(self, pair: PairData, *, out: tuple[np.ndarray, np.ndarray] | None = None
                  ) -> tuple[np.ndarray, np.ndarray]:
        h = self.smoothing_length
        # 16 nu / h^2 / rho_ab = 32 nu / (h^2 (rho_a + rho_b))
        coefficient = -32.0 * self.kinematic_viscosity / (h * h)
        if out is not None:  # the same operations in the same order, into out
            return _central_into(out, pair, coefficient, np.add(pair.rho_a, pair.rho_b, out=out[1]))
        v_dot_r = pair.dvx * pair.dx + pair.dvy * pair.dy
        scalar = coefficient * v_dot_r * pair.w / (pair.r2 * (pair.rho_a + pair.rho_b))
        return scalar * pair.dx, scalar * pair.dy


@dataclass(frozen=True)
class Cleary:
    """Cleary's viscous term, CVT (the paper's eqs. 15–16).

    ::

        Pi_a = sum_b (xi m_b / (rho_a rho_b)) (4 mu_a mu_b / (mu_a + mu_b))
                     (v_ab . r_ab / r^2) grad_a W_ab

    For constant ``mu`` the harmonic factor is ``2 mu``, so with the Gaussian
    ``G_ab = -(4 xi mu / (h^2 rho_a rho_b)) (v_ab . r_ab / r^2) W_ab r_ab``.
    ``xi = 4 = d + 2`` gives MCGVT's continuum limit in 2D (and equals MCGVT
    when every density is ``rho_ref``); Cleary's fitted 4.9633 is an option.
    """

    dynamic_viscosity: float
    smoothing_length: float
    xi: float = 4.0
    key: str = "cleary"
    divides_by_r2: bool = True

    def pair_term(self, pair: PairData, *, out: tuple[np.ndarray, np.ndarray] | None = None
                  ) -> tuple[np.ndarray, np.ndarray]:
        h = self.smoothing_length
        coefficient = -4.0 * self.xi * self.dynamic_viscosity / (h * h)
        if out is not None:  # the same operations in the same order, into out
            return _central_into(out, pair, coefficient, np.multiply(pair.rho_a, pair.rho_b, out=out[1]))
        v_dot_r = pair.dvx * pair.dx + pair.dvy * pair.dy
        # rho_a * rho_b first: the product is then symmetric in (a, b) to the
        # bit, so G_ba = -G_ab exactly (r2 * rho_a * rho_b is not)
        scalar = coefficient * v_dot_r * pair.w / (pair.r2 * (pair.rho_a * pair.rho_b))
        return scalar * pair.dx, scalar * pair.dy


@dataclass(frozen=True)
class Morris:
    """Morris' viscous term, MVT (the paper's eqs. 17–18).

    ::

        Pi_a = sum_b (m_b (mu_a + mu_b) / (rho_a rho_b)) (r_ab . grad_a W_ab / r^2) v_ab
             = -sum_b (4 mu m_b / (rho_a rho_b h^2)) W_ab v_ab        (Gaussian, constant mu)

    A discrete ``nu lap v``; the pair force is parallel to ``v_ab``, not to
    ``r_ab``, so angular momentum is not conserved.
    """

    dynamic_viscosity: float
    smoothing_length: float
    key: str = "morris"
    divides_by_r2: bool = False

    def pair_term(self, pair: PairData, *, out: tuple[np.ndarray, np.ndarray] | None = None
                  ) -> tuple[np.ndarray, np.ndarray]:
        h = self.smoothing_length
        coefficient = -4.0 * self.dynamic_viscosity / (h * h)
        if out is None:
            scalar = coefficient * pair.w / (pair.rho_a * pair.rho_b)
            return scalar * pair.dvx, scalar * pair.dvy
        # the same operations in the same order, into out
        out_x, out_y = out
        rho_ab = np.multiply(pair.rho_a, pair.rho_b, out=out_y)
        scalar = np.multiply(pair.w, coefficient, out=out_x)
        scalar /= rho_ab
        np.multiply(scalar, pair.dvy, out=out_y)
        scalar *= pair.dvx
        return out_x, out_y


@dataclass(frozen=True)
class Takeda:
    """Takeda's viscous term, TVT (the paper's eqs. 20–21), or with
    ``shear_only=True`` its ``lap v`` part alone (eq. 25).

    ``(mu / rho_a) [lap v + (1/3) grad div v]_a`` from second kernel
    derivatives, written on differences so that it is antisymmetric::

        Pi_a = -(mu / rho_a) sum_b (m_b / rho_b) [lap W_ab v_ab + (1/3) (hess W_ab) v_ab]

    With the Gaussian (see :mod:`sphref.kernel`)::

        full:  -(mu/rho_a) sum_b (m_b/rho_b) W_ab [(4/h^4)(r^2 v_ab + (v_ab.r_ab) r_ab / 3)
                                                   - (14 / (3 h^2)) v_ab]
        shear: -(mu/rho_a) sum_b (m_b/rho_b) (4 W_ab / h^2) (r^2/h^2 - 1) v_ab

    The kernel's cut at ``3h`` leaves a consistency error (about -2 % on
    ``lap v`` for ``h = 1.33 dx``) that does not vanish as ``h/dx`` grows.
    """

    dynamic_viscosity: float
    smoothing_length: float
    shear_only: bool = False
    key: str = "takeda"
    divides_by_r2: bool = False

    def pair_term(self, pair: PairData, *, out: tuple[np.ndarray, np.ndarray] | None = None
                  ) -> tuple[np.ndarray, np.ndarray]:
        gx, gy = self._pair_term(pair)
        if out is None:
            return gx, gy
        np.copyto(out[0], gx)
        np.copyto(out[1], gy)
        return out

    def _pair_term(self, pair: PairData) -> tuple[np.ndarray, np.ndarray]:
        h = self.smoothing_length
        inv_h2 = 1.0 / (h * h)
        prefactor = -self.dynamic_viscosity * pair.w / (pair.rho_a * pair.rho_b)
        if self.shear_only:
            # lap W / W = 4 r^2/h^4 - 4/h^2
            scalar = prefactor * (4.0 * inv_h2) * (pair.r2 * inv_h2 - 1.0)
            return scalar * pair.dvx, scalar * pair.dvy
        # (lap W I + hess W / 3) v / W = (4/h^4)(r^2 v + (v.r) r / 3) - (14/(3h^2)) v
        along_v = prefactor * (4.0 * inv_h2 * inv_h2 * pair.r2 - (14.0 / 3.0) * inv_h2)
        along_r = prefactor * (4.0 / 3.0) * inv_h2 * inv_h2 * (
            pair.dvx * pair.dx + pair.dvy * pair.dy
        )
        return along_v * pair.dvx + along_r * pair.dx, along_v * pair.dvy + along_r * pair.dy


def _central_into(out, pair: PairData, coefficient: float, denominator_rho: np.ndarray):
    """``out = coefficient (v_ab . r_ab) W / (r^2 rho_term) r_ab`` for MCGVT and CVT, with
    ``denominator_rho`` (in ``out[1]``) their density factor: the operations of
    the allocating expression, in its order (same bits)."""
    out_x, out_y = out
    denominator_rho *= pair.r2  # r2 * rho_term
    v_dot_r = np.multiply(pair.dvx, pair.dx, out=out_x)
    v_dot_r += pair.dvy * pair.dy  # one temporary: both buffers are in use here
    v_dot_r *= coefficient  # coefficient * v_dot_r (commutative: same bits)
    v_dot_r *= pair.w
    v_dot_r /= denominator_rho
    np.multiply(v_dot_r, pair.dy, out=out_y)
    v_dot_r *= pair.dx
    return out_x, out_y


#: The keys of the five terms, as accepted by :func:`make` and :func:`acceleration`.
MODELS = ("monaghan", "cleary", "morris", "takeda", "takeda-shear")


def make(
    model: str, mu: float, h: float, *, xi: float = 4.0, rho_ref: float = 1.0
) -> ViscousTerm:
    """The viscous term ``model`` for constant dynamic viscosity ``mu``.

    ``monaghan`` uses the kinematic viscosity ``nu = mu / rho_ref``; ``cleary``
    uses ``xi``. Raises ``ValueError`` naming a bad argument.
    """
    _checks.choice("model", model, MODELS)
    mu = _checks.non_negative("mu", mu)
    h = _checks.positive("h", h)
    xi = _checks.positive("xi", xi)
    rho_ref = _checks.positive("rho_ref", rho_ref)
    if model == "monaghan":
        return Monaghan(mu / rho_ref, h)
    if model == "cleary":
        return Cleary(mu, h, xi)
    if model == "morris":
        return Morris(mu, h)
    if model == "takeda":
        return Takeda(mu, h)
    return Takeda(mu, h, shear_only=True, key="takeda-shear")


def acceleration(
    model: str,
    positions: np.ndarray,
    velocities: np.ndarray,
    masses: np.ndarray,
    densities: np.ndarray,
    mu: float,
    h: float,
    *,
    xi: float = 4.0,
    rho_ref: float = 1.0,
) -> np.ndarray:
    """Viscous acceleration ``Pi_a`` of every particle: the oracle entry point.

    Sums ``m_b G_ab`` of the term ``model`` (one of :data:`MODELS`) over all
    pairs with ``0 < r <= 3h``. Each unordered pair is visited once (the half
    list, sorted by ``i`` then ``j``): ``G_ab`` is added to ``a`` with weight
    ``m_b`` and, by the antisymmetry ``G_ba = -G_ab`` (bitwise for every term
    here), ``-G_ab`` to ``b`` with weight ``m_a``. The order is fixed, so the
    same inputs give the same bits. ``positions`` and
    ``velocities`` have shape ``(N, 2)``, ``masses`` and ``densities`` shape
    ``(N,)``; ``mu`` is the constant dynamic viscosity, ``nu = mu / rho_ref``.
    Returns an array of shape ``(N, 2)``. This signature is stable: faster
    codes are checked against it.
    """
    term = make(model, mu, h, xi=xi, rho_ref=rho_ref)
    positions = _checks.finite_array("positions", positions, (None, 2))
    n = positions.shape[0]
    velocities = _checks.finite_array("velocities", velocities, (n, 2))
    masses = _checks.positive_array("masses", masses, (n,))
    densities = _checks.positive_array("densities", densities, (n,))

    x, y = np.ascontiguousarray(positions[:, 0]), np.ascontiguousarray(positions[:, 1])
    vx, vy = np.ascontiguousarray(velocities[:, 0]), np.ascontiguousarray(velocities[:, 1])
    # half list: 1.9x faster than visiting both orders (measured, 10^5
    # particles); the result differs from the full-list sum only by summation
    # order (round-off)
    i_all, j_all = neighbours.pairs_within(x, y, kernel.support_radius(h), half=True)

    result_x = np.zeros(n)
    result_y = np.zeros(n)
    for start in range(0, i_all.size, PAIR_CHUNK):
        a = i_all[start : start + PAIR_CHUNK]
        b = j_all[start : start + PAIR_CHUNK]
        dx = x[a] - x[b]
        dy = y[a] - y[b]
        r2 = dx * dx + dy * dy
        apart = r2 > 0.0  # the oracle's sums run over 0 < r <= 3h
        if not apart.all():
            a, b, dx, dy, r2 = a[apart], b[apart], dx[apart], dy[apart], r2[apart]
        pair = PairData(
            dx=dx,
            dy=dy,
            dvx=vx[a] - vx[b],
            dvy=vy[a] - vy[b],
            r2=r2,
            w=kernel.value_from_r2(r2, h),
            rho_a=densities[a],
            rho_b=densities[b],
        )
        gx, gy = term.pair_term(pair)
        # per chunk, particle p receives first its pairs with smaller partners
        # (as b, partners ascending), then those with larger ones (as a)
        target = np.concatenate((b, a))
        mass_a, mass_b = masses[a], masses[b]
        result_x += np.bincount(target, weights=np.concatenate((-(mass_a * gx), mass_b * gx)), minlength=n)
        result_y += np.bincount(target, weights=np.concatenate((-(mass_a * gy), mass_b * gy)), minlength=n)
    return np.column_stack((result_x, result_y))
