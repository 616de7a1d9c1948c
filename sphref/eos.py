"""Equations of state for weakly compressible SPH (docs/equations.md#wcsph-equations).

- Tait (the paper's eq. 8): ``P = (rho_ref c^2 / gamma) ((rho / rho_ref)^gamma - 1)``,
  with ``gamma = 7`` (water-like) or ``gamma = 1``.
- Linear (eq. 22): ``P = c^2 rho``. Always positive: it carries a background
  pressure ``c^2 rho_ref``, which suppresses the tensile instability.

Each is a ``NamedTuple`` of its constants whose ``pressure`` is plain
arithmetic: NumPy evaluates it on arrays, a compiled backend on one density.

Start density: particles start at ``rho_0 = rho_ref + delta_rho``. With Tait and
``delta_rho = 0.02`` the start pressure is a positive background
``≈ 0.0212 c^2``; with ``delta_rho = 0`` the pressure goes negative in a vortex
core and the tensile instability can appear (the paper's Table III).
"""

from __future__ import annotations

import math
from typing import NamedTuple, TypeVar

from . import _checks
from ._types import FloatArray

#: a float (one particle, in a compiled loop) or an array of floats
Real = TypeVar("Real", float, FloatArray)

#: the largest whole Tait exponent raised by repeated multiplication
#: (:func:`whole_power`); a larger or fractional one takes the general power
WHOLE_POWER_MAX = 16


def whole_power(base: Real, exponent: int) -> Real:
    """``base ** exponent`` for a whole ``1 <= exponent``, as ``exponent - 1``
    multiplications from the left.

    One fixed sequence of correctly rounded multiplications, so NumPy on an
    array and a compiled loop on one value give the same bits on every host.
    A general power does not: NumPy's SIMD ``pow`` (AVX-512 hosts) is not
    correctly rounded and differs from the C library's, which Numba calls, in
    the last bit of about one value in twenty. Exact to within ``exponent - 1``
    roundings, ``(exponent - 1) eps/2`` relative."""
    result = base
    for _ in range(exponent - 1):
        result = result * base
    return result


class _TaitConstants(NamedTuple):
    sound_speed: float
    gamma: float = 7.0
    reference_density: float = 1.0


class Tait(_TaitConstants):
    """Tait equation of state, the paper's eq. 8 (a ``NamedTuple`` of its
    constants, checked when made: every backend evaluates :meth:`pressure`)."""

    __slots__ = ()

    def __new__(cls, sound_speed: float, gamma: float = 7.0, reference_density: float = 1.0) -> Tait:
        return super().__new__(
            cls,
            _checks.positive("sound_speed", sound_speed),
            _checks.positive("gamma", gamma),
            _checks.positive("reference_density", reference_density),
        )

    @property
    def key(self) -> str:
        return "tait"

    def pressure(self, density: Real) -> Real:
        """``P = (rho_ref c^2 / gamma) ((rho/rho_ref)^gamma - 1)``."""
        rho_ref = self.reference_density
        stiffness = rho_ref * self.sound_speed**2 / self.gamma
        ratio = density / rho_ref
        if self.gamma == 7.0:
            # repeated squaring: identical to ratio**7 in exact arithmetic,
            # about 5x cheaper than a general power in the hot path
            ratio2 = ratio * ratio
            powered = ratio2 * ratio2 * ratio2 * ratio
        elif self.gamma == 1.0:
            powered = ratio
        elif self.gamma == math.floor(self.gamma) and self.gamma <= WHOLE_POWER_MAX:
            # the same bits on every backend and host (whole_power's docstring)
            powered = whole_power(ratio, int(self.gamma))
        else:
            # a fractional exponent: backends agree to a few ulp, not to the bit
            powered = ratio**self.gamma
        return stiffness * (powered - 1.0)


class _LinearConstants(NamedTuple):
    sound_speed: float
    reference_density: float = 1.0


class Linear(_LinearConstants):
    """Linear equation of state ``P = c^2 rho``, the paper's eq. 22."""

    __slots__ = ()

    def __new__(cls, sound_speed: float, reference_density: float = 1.0) -> Linear:
        return super().__new__(
            cls,
            _checks.positive("sound_speed", sound_speed),
            _checks.positive("reference_density", reference_density),
        )

    @property
    def key(self) -> str:
        return "linear"

    def pressure(self, density: Real) -> Real:
        """``P = c^2 rho``."""
        return self.sound_speed**2 * density


EquationOfState = Tait | Linear

#: Keys accepted by :func:`make`.
KEYS = ("tait", "tait-gamma1", "linear")


def make(key: str, sound_speed: float, *, reference_density: float = 1.0) -> EquationOfState:
    """Equation of state by key: ``tait`` (gamma 7), ``tait-gamma1``, ``linear``."""
    _checks.choice("eos", key, KEYS)
    if key == "linear":
        return Linear(sound_speed, reference_density)
    return Tait(sound_speed, 7.0 if key == "tait" else 1.0, reference_density)


def initial_density(reference_density: float, delta_rho: float) -> float:
    """Start density ``rho_0 = rho_ref + delta_rho`` (docs/equations.md#wcsph-equations)."""
    rho0 = _checks.positive("reference_density", reference_density) + _checks.finite("delta_rho", delta_rho)
    if rho0 <= 0:
        raise ValueError(f"delta_rho must be > -reference_density ({-reference_density}), got {delta_rho!r}")
    return rho0
