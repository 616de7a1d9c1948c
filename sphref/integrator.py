"""Time step criteria and the leap-frog (docs/equations.md#time-step).

Step size (the paper's reference [18] set, ``h`` as the length scale)::

    dt = CFL * min(h / c, h^2 / nu, sqrt(h / |a|_max), h / |v|_max),   CFL = 1/8

:func:`time_step` returns the step and the name of the binding criterion.

The scheme is kick-drift-kick leap-frog with one right-hand-side evaluation
per step: the rates ``(a_n, drho_n)`` of the end of the previous step are
reused, and the new rates are evaluated at the drifted positions with
velocities and densities predicted to the end of the step::

    v_half   = v_n + dt/2 a_n,           rho_half = rho_n + dt/2 drho_n
    r_{n+1}  = r_n + dt v_half                                      (eq. 7)
    v*       = v_half + dt/2 a_n,        rho*     = rho_half + dt/2 drho_n
    a_{n+1}, drho_{n+1} = RHS(r_{n+1}, v*, rho*)                    (eqs. 5, 6)
    v_{n+1}  = v_half + dt/2 a_{n+1},    rho_{n+1} = rho_half + dt/2 drho_{n+1}

Positions are second order exactly as in velocity Verlet; the prediction
``v* - v_{n+1} = O(dt^2)`` perturbs each step by ``O(dt^3)``, so the scheme
stays second order globally (tests/test_solver_integrator.py measures it).
:func:`half_kick`, :func:`drift` and :func:`kick_in_place` are these
updates; :func:`kick_drift_predict` (the first three lines) and
:func:`final_kick` (the last) put them in the order above for
:meth:`sphref.solver.Simulation.step`, and :func:`max_squared_norm` gives
the step criteria their largest ``|a|`` and ``|v|``. Cost: a few O(N) array
updates per step. A backend may bring compiled versions of these (``updates``,
see :func:`sphref.backends.updates`) that give the same bits.
"""

from __future__ import annotations

import math

import numpy as np

from ._types import FloatArray

#: Courant factor of the step criteria.
CFL = 0.125

#: Names of the criteria, in the order of the formula above.
CRITERIA = ("sound", "viscous", "force", "velocity")


def time_step(
    h: float,
    sound_speed: float,
    nu: float,
    max_acceleration: float,
    max_speed: float,
    *,
    cfl: float = CFL,
) -> tuple[float, str]:
    """``(dt, criterion)``: the step above and which of its four limits binds.

    Limits with a zero denominator (no viscosity, fluid at rest) are infinite.
    """
    limits = (
        h / sound_speed,
        h * h / nu if nu > 0 else math.inf,
        math.sqrt(h / max_acceleration) if max_acceleration > 0 else math.inf,
        h / max_speed if max_speed > 0 else math.inf,
    )
    k = int(np.argmin(limits))
    return cfl * limits[k], CRITERIA[k]


# -- the leap-frog's updates -------------------------------------------------------


def half_kick(value: FloatArray, rate: FloatArray, dt: float) -> FloatArray:
    """``value + dt/2 rate`` as a new array (``v_half``, ``rho_half``, ``v*``, ``rho*``)."""
    return value + (0.5 * dt) * rate


def drift(position: FloatArray, velocity: FloatArray, dt: float) -> None:
    """``r_{n+1} = r_n + dt v_half`` (eq. 7), in place."""
    position += dt * velocity


def kick_in_place(value_half: FloatArray, rate: FloatArray, dt: float) -> FloatArray:
    """``v_{n+1} = v_half + dt/2 a_{n+1}`` (or ``rho``), in place; returns ``value_half``."""
    value_half += (0.5 * dt) * rate
    return value_half


def max_squared_norm(u: FloatArray, v: FloatArray) -> float:
    """``max_k (u_k^2 + v_k^2)`` (0 for empty arrays): the largest squared
    acceleration or speed of the step criteria."""
    return float(np.max(u * u + v * v)) if u.size else 0.0


def kick_drift_predict(
    x: FloatArray,
    y: FloatArray,
    vx: FloatArray,
    vy: FloatArray,
    rho: FloatArray,
    ax: FloatArray,
    ay: FloatArray,
    drho: FloatArray,
    dt: float,
) -> tuple[tuple[FloatArray, FloatArray, FloatArray], tuple[FloatArray, FloatArray, FloatArray]]:
    """The step up to the new rates: ``v_half = v_n + dt/2 a_n`` (and
    ``rho_half``), ``r_{n+1} = r_n + dt v_half`` (``x``, ``y`` in place), the
    prediction ``v* = v_half + dt/2 a_n`` (and ``rho*``). Returns
    ``((vx_half, vy_half, rho_half), (vx*, vy*, rho*))``, new arrays."""
    vx_half = half_kick(vx, ax, dt)
    vy_half = half_kick(vy, ay, dt)
    rho_half = half_kick(rho, drho, dt)
    drift(x, vx_half, dt)
    drift(y, vy_half, dt)
    predicted = (half_kick(vx_half, ax, dt), half_kick(vy_half, ay, dt), half_kick(rho_half, drho, dt))
    return (vx_half, vy_half, rho_half), predicted


def final_kick(
    halves: tuple[FloatArray, FloatArray, FloatArray],
    rates: tuple[FloatArray, FloatArray, FloatArray],
    dt: float,
) -> tuple[FloatArray, FloatArray, FloatArray]:
    """``v_{n+1} = v_half + dt/2 a_{n+1}`` (and ``rho``), in the arrays of
    ``halves`` (``(vx, vy, rho)`` halves; ``rates``: ``(ax, ay, drho)``)."""
    vx, vy, rho = (kick_in_place(value, rate, dt) for value, rate in zip(halves, rates, strict=True))
    return vx, vy, rho
