"""Spin-down of a fluid disc whose wall is stopped at ``t = 0`` (Batchelor 1967).

The disc of radius ``R`` rotates rigidly at ``Omega`` for ``t < 0``; at ``t = 0``
the wall stops.  The azimuthal velocity obeys
``dv/dt = nu (v_rr + v_r/r - v/r^2)`` with ``v(R, t) = 0``, ``v(r, 0) = Omega r``.
Expanding ``Omega r`` in the Fourier--Bessel series of ``J1`` (the
Dirichlet eigenfunctions), using ``int_0^R r^2 J1(l r/R) dr = R^3 J2(l)/l`` and
``int_0^R r J1(l r/R)^2 dr = R^2 J2(l)^2 / 2`` at a zero ``l`` of ``J1``:

    v(r, t) = 2 Omega R sum_{n>=1} J1(l_n r/R) / (l_n J2(l_n)) exp(-l_n^2 nu t / R^2)

with ``l_n`` the positive zeros of ``J1`` (docs/reference-solutions.md).  Sign:
the coefficient derivation above gives the ``+`` sign, and the test suite
checks numerically that ``v -> +Omega r`` inside the disc as ``t -> 0+`` (the
fluid starts rotating with the disc and spins *down*).

Convergence: at ``t = 0`` the series converges only like ``1/sqrt(n)`` (the
jump at the wall); for ``t > 0`` the exponential factor makes it converge fast,
so ``t <= 0`` is rejected.  Terms are added until a rigorous bound on the
remaining tail is below ``tol`` (see ``_terms_needed``).

Work bound: the terms needed grow like ``sqrt(ln(Omega R / tol) / tau) / pi``
with the dimensionless time ``tau = nu t / R^2``, without limit as ``tau -> 0``
(a tiny ``nu`` or ``t``, or a huge ``R``). At most :data:`MAX_TERMS` terms are
summed: inputs that need more (``tau`` below ``7.2e-9`` for ``2 Omega R = 2``
at ``tol = 1e-12``),
and an ``Omega R`` that overflows, raise ``ValueError`` before any sum
(:func:`terms_needed` says how many an input needs). Cost: finding the count
is ``O(terms)`` (the zeros of ``J1``, cached); the sum is ``O(points x terms)``.

Source: G. K. Batchelor, *An Introduction to Fluid Dynamics* (1967), the
diffusion of vorticity from a stopped cylinder; the paper's §5.4 (Monaghan's
spin-down test), docs/scenes.md#spin-down.
"""

from __future__ import annotations

import math

import numpy as np

from ._types import ArrayLike, FloatArray
from ._validate import finite_array, finite_scalar, positive_scalar

__all__ = ["tangential_velocity", "bessel_zeros", "slowest_decay_rate", "terms_needed", "MAX_TERMS"]

# |J1(x)| <= 0.5819 for all real x (its global maximum 0.58186... at x = 1.8412);
# 0.6 is a safe upper bound used only in the tail estimate.
_J1_BOUND = 0.6
# Terms are summed in blocks to bound memory (broadcast shape x block).
_BLOCK = 256

#: The most terms the series sums (the bound on its work, see the module
#: docstring): 20000 zeros of J1 take 0.3 s to find, and the series' sum is then
#: 20000 Bessel evaluations per point.
MAX_TERMS = 20_000

_zeros_cache: FloatArray = np.empty(0)


def bessel_zeros(count: int) -> FloatArray:
    """The first ``count`` positive zeros ``l_n`` of ``J1`` (cached, grown on demand)."""
    global _zeros_cache
    if count > _zeros_cache.size:
        from scipy.special import jn_zeros  # on first use: importing this module does not load SciPy

        _zeros_cache = jn_zeros(1, max(count, 2 * _zeros_cache.size, _BLOCK))
    return _zeros_cache[:count]


def slowest_decay_rate(*, radius: float = 1.0, nu: float) -> float:
    """Late-time decay rate ``l_1^2 nu / R^2`` of the slowest mode (``l_1 = 3.8317...``)."""
    radius = positive_scalar("radius", radius)
    nu = positive_scalar("nu", nu)
    return float(bessel_zeros(1)[0] ** 2 * nu / radius**2)


def terms_needed(*, t: float, omega: float = 1.0, radius: float = 1.0, nu: float, tol: float = 1e-12) -> int:
    """The terms :func:`tangential_velocity` sums for times ``>= t`` (at most
    :data:`MAX_TERMS`); ``ValueError`` for inputs that need more, or whose
    velocity scale ``2 |omega| radius`` or ``tau = nu t / radius^2`` is not finite."""
    omega = finite_scalar("omega", omega)
    radius = positive_scalar("radius", radius)
    nu = positive_scalar("nu", nu)
    tol = positive_scalar("tol", tol)
    t = positive_scalar("t", t)
    scale = 2.0 * abs(omega) * radius
    if not np.isfinite(scale):
        raise ValueError(
            f"2 |omega| radius = 2 * {abs(omega)!r} * {radius!r} overflows; allowed: a finite product"
        )
    if scale == 0.0:
        return 0
    return _terms_needed(scale, nu * t / (radius * radius), tol)


def _terms_needed(scale: float, tau_min: float, tol: float) -> int:
    """Smallest ``N`` such that the tail ``sum_{n>N} |term_n| <= tol`` for every ``tau >= tau_min``
    (``ValueError`` above :data:`MAX_TERMS`).

    ``|term_n| <= scale * B * p_n exp(-l_n^2 tau)`` with ``B`` bounding ``|J1|`` and
    ``p_n = 1/(l_n |J2(l_n)|)`` decreasing in ``n``.  The zeros of ``J1`` are spaced
    by more than ``pi``, so ``l_n^2 >= l_{N+1}^2 + 2 pi l_{N+1} (n - N - 1)`` and the
    tail is below the geometric sum
    ``scale B p_{N+1} exp(-l_{N+1}^2 tau) / (1 - exp(-2 pi l_{N+1} tau))``.
    """
    from scipy.special import jv

    n_checked = 0 if math.isfinite(tau_min) and tau_min > 0.0 else MAX_TERMS  # 0: underflowed
    while n_checked < MAX_TERMS:
        zeros = bessel_zeros(n_checked + _BLOCK)
        l_next = zeros[n_checked:]  # candidate l_{N+1} for N = n_checked, ...
        p_next = 1.0 / (l_next * np.abs(jv(2, l_next)))
        with np.errstate(over="ignore", divide="ignore"):
            tail = (
                scale
                * _J1_BOUND
                * p_next
                * np.exp(-(l_next**2) * tau_min)
                / -np.expm1(-2.0 * math.pi * l_next * tau_min)
            )
        ok = np.nonzero(tail <= tol)[0]
        if ok.size and n_checked + int(ok[0]) <= MAX_TERMS:
            return n_checked + int(ok[0])
        n_checked += _BLOCK
    raise ValueError(
        f"the series needs more than {MAX_TERMS} terms at tau = nu t / radius^2 = {tau_min:.3g} "
        f"(2 |omega| radius = {scale:.3g}, tol = {tol:.3g}); allowed: tau large enough for "
        f"{MAX_TERMS} terms (tau >= 7.2e-09 for 2 |omega| radius = 2 at tol = 1e-12)"
    )


def tangential_velocity(
    r: ArrayLike,
    t: ArrayLike,
    *,
    omega: float = 1.0,
    radius: float = 1.0,
    nu: float,
    tol: float = 1e-12,
) -> FloatArray:
    """Batchelor's series ``v(r, t)`` for ``0 <= r <= R`` and ``t > 0``; ``r`` and ``t`` broadcast.

    ``tol`` is an absolute bound on the truncation error (same units as the
    velocity).  Raises ValueError for ``t <= 0``, ``r`` outside ``[0, R]``,
    ``nu <= 0``, ``radius <= 0`` or ``tol <= 0``, and for inputs whose series
    needs more than :data:`MAX_TERMS` terms (:func:`terms_needed`).
    """
    omega = finite_scalar("omega", omega)
    radius = positive_scalar("radius", radius)
    nu = positive_scalar("nu", nu)
    tol = positive_scalar("tol", tol)
    r_arr = finite_array("r", r)
    t_arr = finite_array("t", t)
    if np.any(t_arr <= 0.0):
        raise ValueError(
            f"t must be > 0 everywhere (the series does not converge usefully at t <= 0), got {t!r}"
        )
    if np.any((r_arr < 0.0) | (r_arr > radius)):
        raise ValueError(f"r must lie in [0, radius={radius}], got {r!r}")
    r_arr, t_arr = np.broadcast_arrays(r_arr, t_arr)
    if r_arr.size == 0:
        return np.zeros(r_arr.shape)

    n_terms = terms_needed(t=float(t_arr.min()), omega=omega, radius=radius, nu=nu, tol=tol)
    if n_terms == 0:  # omega = 0: no flow
        return np.zeros(r_arr.shape)
    tau = nu * t_arr / (radius * radius)  # dimensionless time
    from scipy.special import j1, jv

    zeros = bessel_zeros(max(n_terms, 1))
    xi = (r_arr / radius)[..., None]
    tau_b = tau[..., None]
    total = np.zeros(r_arr.shape)
    for start in range(0, n_terms, _BLOCK):
        l_n = zeros[start : start + _BLOCK]
        coeff = 1.0 / (l_n * jv(2, l_n))
        # Plain float64 accumulation: each term is O(1) at most, so rounding
        # stays ~1e-16 * n_terms, far below any sensible tol.
        total += np.sum(j1(l_n * xi) * coeff * np.exp(-(l_n**2) * tau_b), axis=-1)
    return 2.0 * omega * radius * total
