"""The smoothing kernel: a 2D Gaussian truncated at 3h and renormalised.

SPEC §2 (the paper's kernel choice)::

    W(r, h) = exp(-(r/h)^2) / (pi h^2 (1 - exp(-9)))     for r <= 3h, else 0

so that the truncated kernel still integrates to one over the plane. Its
derivatives follow from ``d/dr exp(-r^2/h^2) = -(2 r / h^2) exp(-r^2/h^2)``
(inside the support; the kernel jumps by ``W(3h) ≈ 1.2e-4 W(0)`` at the cut,
which is why the Takeda term keeps an error that does not vanish with h/dx):

    grad_a W_ab = -(2 / h^2) W_ab r_ab
    lap W_ab    = (4 r^2 / h^4 - 4 / h^2) W_ab                 (2D)
    hess W_ab   = (4 r_ab r_ab^T / h^4 - (2 / h^2) I) W_ab

with ``r_ab = r_a - r_b``. Functions take the pair separation as separate x
and y components (1-D arrays), the layout the pair loops use.
"""
from __future__ import annotations

import math

import numpy as np

#: Support radius in units of the smoothing length (SPEC §2).
SUPPORT_RADIUS_IN_H = 3.0

_TRUNCATED_MASS = 1.0 - math.exp(-SUPPORT_RADIUS_IN_H**2)


def normalisation(h: float) -> float:
    """Peak value ``W(0, h) = 1 / (pi h^2 (1 - exp(-9)))``."""
    return 1.0 / (math.pi * h * h * _TRUNCATED_MASS)


def support_radius(h: float) -> float:
    """Radius beyond which the kernel is zero, ``3h``."""
    return SUPPORT_RADIUS_IN_H * h


def value_from_r2(r2: np.ndarray, h: float) -> np.ndarray:
    """Kernel value from squared distance (the hot-path form: no square root)."""
    r2 = np.asarray(r2, dtype=np.float64)
    w = normalisation(h) * np.exp(-r2 / (h * h))
    return np.where(r2 <= support_radius(h) ** 2, w, 0.0)


def value(r: np.ndarray, h: float) -> np.ndarray:
    """Kernel value ``W(r, h)`` (SPEC §2), zero for ``r > 3h``."""
    r = np.asarray(r, dtype=np.float64)
    return value_from_r2(r * r, h)


def gradient(dx: np.ndarray, dy: np.ndarray, h: float) -> tuple[np.ndarray, np.ndarray]:
    """``grad_a W_ab = -(2/h^2) W_ab r_ab`` for separation ``r_ab = (dx, dy)``."""
    dx = np.asarray(dx, dtype=np.float64)
    dy = np.asarray(dy, dtype=np.float64)
    factor = -(2.0 / (h * h)) * value_from_r2(dx * dx + dy * dy, h)
    return factor * dx, factor * dy


def laplacian(r: np.ndarray, h: float) -> np.ndarray:
    """``lap W = (4 r^2/h^4 - 4/h^2) W`` in 2D, zero for ``r > 3h``."""
    r = np.asarray(r, dtype=np.float64)
    r2 = r * r
    return (4.0 * r2 / h**4 - 4.0 / h**2) * value_from_r2(r2, h)


def hessian(
    dx: np.ndarray, dy: np.ndarray, h: float
) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """Components ``(H_xx, H_xy, H_yy)`` of ``hess W = (4 r r^T/h^4 - 2 I/h^2) W``."""
    dx = np.asarray(dx, dtype=np.float64)
    dy = np.asarray(dy, dtype=np.float64)
    w = value_from_r2(dx * dx + dy * dy, h)
    inv_h2 = 1.0 / (h * h)
    four_inv_h4 = 4.0 * inv_h2 * inv_h2
    return (
        (four_inv_h4 * dx * dx - 2.0 * inv_h2) * w,
        four_inv_h4 * dx * dy * w,
        (four_inv_h4 * dy * dy - 2.0 * inv_h2) * w,
    )
