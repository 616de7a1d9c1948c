"""Closed form of the Lamb--Oseen (diffusing Gaussian) vortex.

With core size ``s(t)^2 = r0^2 + 4 nu t`` (the Gaussian of width ``r0`` at
``t = 0`` diffused by the heat kernel):

    v_theta(r, t) = q r0^2 (1 - exp(-r^2 / s^2)) / r
    omega(r, t)   = (2 q r0^2 / s^2) exp(-r^2 / s^2)
    circulation   Gamma = 2 pi q r0^2

The speed ``v_theta`` is maximal where ``d/dx [(1 - exp(-x^2)) / x] = 0``
(``x = r/s``), i.e. ``(1 + 2 x^2) exp(-x^2) = 1``.  With ``u = 1 + 2 x^2`` this is
``(-u/2) exp(-u/2) = -exp(-1/2)/2``, so ``u = -2 W_{-1}(-1/(2 sqrt(e)))`` with
``W_{-1}`` the lower branch of the Lambert W function.  This gives
``x* = 1.1209064...`` and ``max v_theta = 0.6381726... q r0^2 / s`` (rounded
to 1.120906 and 0.63817 in docs/reference-solutions.md); both constants are
computed here, not typed in.

Source: the paper ("WCSPH viscosity diffusion processes in vortex flows",
IJNMF 2011), section 5.5 (eqs. 26-29) and Appendix A; docs/scenes.md#lamb-oseen.
"""

from __future__ import annotations

import math

import numpy as np

from ._types import ArrayLike, FloatArray
from ._validate import finite_scalar, nonnegative_array, nonnegative_scalar, positive_scalar

__all__ = [
    "RADIUS_OF_MAX_SPEED",
    "MAX_SPEED_FACTOR",
    "core_size",
    "circulation",
    "tangential_velocity",
    "vorticity",
    "max_speed",
]


def _radius_of_max_speed() -> float:
    """``x* = r*/s`` solving ``(1 + 2 x^2) exp(-x^2) = 1``.

    With ``u = x^2`` this is ``exp(u) = 1 + 2u``, whose positive root is
    ``-W_{-1}(-exp(-1/2)/2) - 1/2`` (Lambert W). Newton's method on
    ``f(u) = exp(u) - 1 - 2u`` from ``u = 1.5`` (right of the root, where
    ``f`` is convex and increasing) falls monotonically onto it; it stops
    when a step no longer shrinks, at the double nearest the root or one
    ulp from it. (Computed here rather than with ``scipy.special.lambertw``,
    so that importing this module does not load SciPy.)"""
    u = 1.5
    step = math.inf
    while True:
        new_step = (math.exp(u) - 1.0 - 2.0 * u) / (math.exp(u) - 2.0)
        if not abs(new_step) < abs(step):
            break
        u -= new_step
        step = new_step
    return math.sqrt(u)


#: Radius of the speed maximum in units of the core size ``s`` (1.1209064...).
RADIUS_OF_MAX_SPEED: float = _radius_of_max_speed()
#: ``max v_theta * s / (q r0^2) = (1 - exp(-x*^2)) / x*`` (0.6381726...).
MAX_SPEED_FACTOR: float = (1.0 - math.exp(-(RADIUS_OF_MAX_SPEED**2))) / RADIUS_OF_MAX_SPEED


def _check_parameters(q: float, r0: float, nu: float) -> tuple[float, float, float]:
    return finite_scalar("q", q), positive_scalar("r0", r0), nonnegative_scalar("nu", nu)


def core_size(t: ArrayLike, *, r0: float = 1.0, nu: float = 0.1) -> FloatArray:
    """``s(t) = sqrt(r0^2 + 4 nu t)``."""
    r0 = positive_scalar("r0", r0)
    nu = nonnegative_scalar("nu", nu)
    t_arr = nonnegative_array("t", t)
    return np.sqrt(r0**2 + 4.0 * nu * t_arr)


def circulation(*, q: float = 0.5, r0: float = 1.0) -> float:
    """Total circulation ``Gamma = 2 pi q r0^2`` (conserved: diffusion does not change it)."""
    q, r0, _ = _check_parameters(q, r0, 0.0)
    return 2.0 * math.pi * q * r0**2


def tangential_velocity(
    r: ArrayLike, t: ArrayLike, *, q: float = 0.5, r0: float = 1.0, nu: float = 0.1
) -> FloatArray:
    """``v_theta(r, t) = q r0^2 (1 - exp(-r^2/s^2)) / r``; ``r`` and ``t`` broadcast.

    At ``r = 0`` the limit is 0.  ``-expm1`` keeps full relative precision at
    small ``r`` where ``1 - exp(-x)`` would cancel.
    """
    q, r0, nu = _check_parameters(q, r0, nu)
    r_arr = nonnegative_array("r", r)
    s2 = core_size(t, r0=r0, nu=nu) ** 2
    r_arr, s2 = np.broadcast_arrays(r_arr, s2)
    x2 = r_arr**2 / s2
    with np.errstate(divide="ignore", invalid="ignore"):
        v = q * r0**2 * (-np.expm1(-x2)) / r_arr
    # Near r = 0: (1 - exp(-x^2))/r -> r/s^2 (the vortex core rotates rigidly).
    return np.where(r_arr > 0.0, v, 0.0 * q)


def vorticity(r: ArrayLike, t: ArrayLike, *, q: float = 0.5, r0: float = 1.0, nu: float = 0.1) -> FloatArray:
    """``omega(r, t) = (2 q r0^2 / s^2) exp(-r^2/s^2)``; ``r`` and ``t`` broadcast."""
    q, r0, nu = _check_parameters(q, r0, nu)
    r_arr = nonnegative_array("r", r)
    s2 = core_size(t, r0=r0, nu=nu) ** 2
    return 2.0 * q * r0**2 / s2 * np.exp(-(r_arr**2) / s2)


def max_speed(
    t: ArrayLike, *, q: float = 0.5, r0: float = 1.0, nu: float = 0.1
) -> tuple[FloatArray, FloatArray]:
    """Maximum of ``|v_theta|`` and the radius where it occurs: ``(0.63817 |q| r0^2/s, 1.120906 s)``."""
    q, r0, nu = _check_parameters(q, r0, nu)
    s = core_size(t, r0=r0, nu=nu)
    return MAX_SPEED_FACTOR * abs(q) * r0**2 / s, RADIUS_OF_MAX_SPEED * s
