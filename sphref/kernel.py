"""The smoothing kernel: a 2D Gaussian truncated at 3h and renormalised
(the paper's kernel choice; docs/equations.md#kernel)::

    W(r, h) = exp(-(r/h)^2) / (pi h^2 (1 - exp(-9)))     for r <= 3h, else 0

so that the truncated kernel still integrates to one over the plane.

Every physics formula of the solver uses the kernel only through three
radial functions of ``r^2 = |r_ab|^2``, with ``r_ab = r_a - r_b``:

- the value ``W_ab`` (:func:`value_from_r2`);
- the gradient factor ``F_ab`` with ``grad_a W_ab = F_ab r_ab``
  (:func:`gradient_factor`; ``F = W'(r) / r``);
- the Hessian factor ``H_ab`` with ``hess W_ab = H_ab r_ab r_ab^T + F_ab I``
  (:func:`hessian_factor`; ``H = (W'' - W'/r) / r^2``), so that
  ``lap W_ab = H_ab r^2 + 2 F_ab`` in 2D.

Changing these three functions changes the kernel of the whole solver. For
the Gaussian (the worked example; ``d/dr exp(-r^2/h^2) = -(2 r/h^2)
exp(-r^2/h^2)`` inside the support)::

    F_ab = -(2 / h^2) W_ab,            grad_a W_ab = -(2 / h^2) W_ab r_ab
    H_ab =  (4 / h^4) W_ab,            hess W_ab   = (4 r_ab r_ab^T / h^4 - (2 / h^2) I) W_ab
                                       lap W_ab    = (4 r^2 / h^4 - 4 / h^2) W_ab

The kernel jumps by ``W(3h) ≈ 1.2e-4 W(0)`` at the cut, which is why the
Takeda term keeps an error that does not vanish with ``h/dx``
(docs/equations.md#viscous-terms).

Each of these is plain arithmetic on ``r^2``, ``W`` and ``h``, so the one
function serves every backend: NumPy evaluates it on arrays of pairs, Numba
compiles the same function as scalar code for its pair loop
(:mod:`sphref.backends`). The ``*_from_r2`` functions and :func:`value`,
:func:`gradient`, :func:`laplacian`, :func:`hessian` are conveniences on
arrays built from them.

The exponential is :func:`exp`: NumPy's ``exp`` on arrays. A compiled pair
loop evaluates it by :func:`series_exp` instead, the kernel's own compiled
evaluation: ``exp(x) = (exp(x/16))^16`` with ``exp(x/16)`` from its Taylor
series of degree :data:`EXP_DEGREE` about ``x/16 = EXP_CENTRE``, plain
multiplies and adds that a compiler turns into SIMD code (a scalar
``exp`` call costs about four times NumPy's vectorised one). For the ``x``
in ``[-9, 0]`` of the support, ``|x/16 - EXP_CENTRE| <= 0.29``, so the
truncation is below ``1e-18`` and the error is the rounding of the series
times 16 from the squarings, about ``1e-14`` relative at worst
(``tests/test_kernel.py`` measures it against ``numpy.exp`` over the whole
support).

Cost: one ``exp`` and three multiplies per pair for ``W``, one multiply per
factor.
"""

from __future__ import annotations

import math
from typing import TypeVar

import numpy as np

from ._types import ArrayLike, FloatArray

#: Support radius in units of the smoothing length.
SUPPORT_RADIUS_IN_H = 3.0

_TRUNCATED_MASS = 1.0 - math.exp(-(SUPPORT_RADIUS_IN_H**2))

#: :func:`series_exp` clamps its argument at this value: beyond the support
#: the kernel is multiplied by 0, and the clamp keeps the series (valid on
#: about ``[-10, 0]``) finite there. Inside the support the exponent is at
#: least ``-SUPPORT_RADIUS_IN_H^2 = -9``, so the clamp never changes ``W``.
EXPONENT_FLOOR = -16.0

#: centre of the series of ``exp(x/16)`` in :func:`series_exp`: the middle of ``[-9/16, 0]``
EXP_CENTRE = -9.0 / 32.0
#: degree of that series
EXP_DEGREE = 13
#: its coefficients ``exp(EXP_CENTRE) / k!``, highest degree first (for Horner)
EXP_COEFFICIENTS = tuple(math.exp(EXP_CENTRE) / math.factorial(k) for k in range(EXP_DEGREE, -1, -1))
_C = EXP_COEFFICIENTS

#: a float or an array of floats: the kernel's formulas take either
Real = TypeVar("Real", float, FloatArray)


def normalisation(h: float) -> float:
    """Peak value ``W(0, h) = 1 / (pi h^2 (1 - exp(-9)))``."""
    return 1.0 / (math.pi * h * h * _TRUNCATED_MASS)


def support_radius(h: float) -> float:
    """Radius beyond which the kernel is zero, ``3h``."""
    return SUPPORT_RADIUS_IN_H * h


def exp(x: Real) -> Real:
    """The kernel's exponential: NumPy's ``exp``. A compiled backend
    evaluates it by :func:`series_exp` (see the module docstring)."""
    return np.exp(x)  # type: ignore[no-any-return]  # NumPy's stub returns Any for a TypeVar


def series_exp(x: Real) -> Real:
    """``exp(x)`` for ``x`` in about ``[-10, 0]``: ``(exp(x/16))^16`` with
    ``exp(x/16)`` from its Taylor series about :data:`EXP_CENTRE`, degree
    :data:`EXP_DEGREE`, by Horner (the kernel's compiled evaluation). Below
    :data:`EXPONENT_FLOOR` it returns ``exp(EXPONENT_FLOOR)``'s approximation,
    finite (the kernel multiplies it by 0 there)."""
    t = np.maximum(x, EXPONENT_FLOOR) * (1.0 / 16.0) - EXP_CENTRE
    # Horner written out, one line per coefficient: the same operations in the
    # same order for NumPy arrays and for Numba's scalars, no loop to unroll
    p = _C[0] * t + _C[1]
    p = p * t + _C[2]
    p = p * t + _C[3]
    p = p * t + _C[4]
    p = p * t + _C[5]
    p = p * t + _C[6]
    p = p * t + _C[7]
    p = p * t + _C[8]
    p = p * t + _C[9]
    p = p * t + _C[10]
    p = p * t + _C[11]
    p = p * t + _C[12]
    p = p * t + _C[13]
    p = p * p  # ^2
    p = p * p  # ^4
    p = p * p  # ^8
    return p * p  # type: ignore[no-any-return]  # ^16 (NumPy's stub: Any)


def value_from_r2(r2: Real, h: float) -> Real:
    """Kernel value ``W`` from the squared distance ``r2``, zero for ``r > 3h``
    (``r = 3h`` is inside)::

        W = exp(-r^2/h^2) / (pi h^2 (1 - exp(-9)))
    """
    inside = r2 <= support_radius(h) ** 2
    return exp(r2 * (-1.0 / (h * h))) * normalisation(h) * inside


def gradient_factor(r2: Real, w: Real, h: float) -> Real:
    """``F_ab`` with ``grad_a W_ab = F_ab r_ab``, from ``r^2`` and ``W_ab``;
    Gaussian: ``F = -(2/h^2) W``."""
    return w * (-2.0 / (h * h))


def hessian_factor(r2: Real, w: Real, h: float) -> Real:
    """``H_ab`` with ``hess W_ab = H_ab r_ab r_ab^T + F_ab I``, from ``r^2`` and
    ``W_ab``; Gaussian: ``H = (4/h^4) W``."""
    inv_h2 = 1.0 / (h * h)
    return w * (4.0 * inv_h2 * inv_h2)


def gradient_factor_from_r2(r2: FloatArray, h: float, *, w: FloatArray | None = None) -> FloatArray:
    """:func:`gradient_factor` for arrays; ``w``: ``value_from_r2(r2, h)`` if already computed."""
    return gradient_factor(r2, value_from_r2(r2, h) if w is None else w, h)


def hessian_factor_from_r2(r2: FloatArray, h: float, *, w: FloatArray | None = None) -> FloatArray:
    """:func:`hessian_factor` for arrays; ``w``: ``value_from_r2(r2, h)`` if already computed."""
    return hessian_factor(r2, value_from_r2(r2, h) if w is None else w, h)


def value(r: ArrayLike, h: float) -> FloatArray:
    """Kernel value ``W(r, h)``, zero for ``r > 3h``."""
    r = np.asarray(r, dtype=np.float64)
    return value_from_r2(r * r, h)


def gradient(x_ab: ArrayLike, y_ab: ArrayLike, h: float) -> tuple[FloatArray, FloatArray]:
    """``grad_a W_ab = F_ab r_ab`` for the separation ``r_ab = (x_ab, y_ab)``."""
    rx = np.asarray(x_ab, dtype=np.float64)
    ry = np.asarray(y_ab, dtype=np.float64)
    factor = gradient_factor_from_r2(rx * rx + ry * ry, h)
    return factor * rx, factor * ry


def laplacian(r: ArrayLike, h: float) -> FloatArray:
    """``lap W = H r^2 + 2 F`` in 2D (Gaussian: ``(4 r^2/h^4 - 4/h^2) W``), zero for ``r > 3h``."""
    r = np.asarray(r, dtype=np.float64)
    r2: FloatArray = r * r
    w = value_from_r2(r2, h)
    return hessian_factor_from_r2(r2, h, w=w) * r2 + 2.0 * gradient_factor_from_r2(r2, h, w=w)


def hessian(x_ab: ArrayLike, y_ab: ArrayLike, h: float) -> tuple[FloatArray, FloatArray, FloatArray]:
    """Components ``(H_xx, H_xy, H_yy)`` of ``hess W = H r r^T + F I``
    (Gaussian: ``(4 r r^T/h^4 - 2 I/h^2) W``)."""
    rx = np.asarray(x_ab, dtype=np.float64)
    ry = np.asarray(y_ab, dtype=np.float64)
    r2 = rx * rx + ry * ry
    w = value_from_r2(r2, h)
    f = gradient_factor_from_r2(r2, h, w=w)
    hf = hessian_factor_from_r2(r2, h, w=w)
    return hf * rx * rx + f, hf * rx * ry, hf * ry * ry + f
