"""The leap-frog's updates of one value (docs/equations.md#time-step): the
formulas :mod:`sphref.integrator`'s kick-drift-kick step is made of.

Each is plain arithmetic, so every backend runs the same function: NumPy on
whole arrays, a compiled backend on one particle's value at a time
(:class:`sphref.backends.Backend`'s ``kick_drift_predict`` and
``final_kick``). ``half_dt`` is ``dt / 2``.
"""

from __future__ import annotations

from typing import TypeVar

from ._types import FloatArray

#: a float (one particle, in a compiled loop) or an array of floats
Real = TypeVar("Real", float, FloatArray)


def half_kick(value: Real, rate: Real, half_dt: float) -> Real:
    """``value + dt/2 rate``: ``v_half = v_n + dt/2 a_n``, the prediction
    ``v* = v_half + dt/2 a_n`` and ``v_{n+1} = v_half + dt/2 a_{n+1}`` (``rho`` likewise)."""
    return value + half_dt * rate


def drift(position: Real, velocity: Real, dt: float) -> Real:
    """``r_{n+1} = r_n + dt v_half`` (eq. 7)."""
    return position + dt * velocity
