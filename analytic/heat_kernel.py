"""The paper's Appendix A route: diffuse any initial vorticity, then Biot--Savart.

For 2D flow whose vorticity is only diffused (no advection; exact for
axisymmetric vortices such as Lamb--Oseen, where ``u . grad omega = 0``), the
vorticity at time ``t`` is the heat-kernel convolution::

    omega(x, t) = (1 / (4 pi nu t)) int exp(-|x - y|^2 / (4 nu t)) omega0(y) dy

and the velocity follows from the free-space Biot--Savart law::

    u(x) = (1 / 2 pi) int (-(x2 - y2), x1 - y1) / |x - y|^2 omega(y) dy.

Numerical method (FFT on a zero-padded grid):

* the heat kernel is applied exactly in Fourier space as ``exp(-nu |k|^2 t)``;
* the Biot--Savart integral is evaluated as a *linear* (non-periodic)
  convolution with the kernel truncated to a disc of radius ``L`` larger than
  every distance that matters (grid diagonal plus the diffusion spread).  The
  truncated kernel has the closed Fourier transform
  ``FT[(1/2pi) x/|x|^2 1_{|x|<L}](k) = -i k (1 - J0(|k| L)) / |k|^2``, smooth at
  ``k = 0`` (Vico, Greengard & Ferrando, J. Comput. Phys. 323, 2016), so the
  product ``u_hat = i (k2, -k1) (1 - J0(|k| L)) / |k|^2 exp(-nu |k|^2 t) omega0_hat``
  on a grid padded to more than ``grid + L + spread`` in each direction is the
  exact free-space answer, up to the aliasing of ``omega0`` (spectrally small
  for a smooth, well-resolved field) and the neglected vorticity outside the
  grid.  No singular quadrature is involved, which is why this route reaches
  round-off agreement with the Lamb--Oseen closed form (see the tests).

Assumptions: ``omega0`` is negligible on and beyond the grid edges, and the
grid is large enough that the diffused vorticity stays on it (its outputs are
returned on the input grid only).

Source: "WCSPH viscosity diffusion processes in vortex flows", IJNMF 2011,
Appendix A (eq. A1); docs/reference-solutions.md.
"""

from __future__ import annotations

import math
from typing import Any, Literal, overload

import numpy as np
from numpy.typing import NDArray
from scipy import fft as sfft
from scipy.special import j0

from ._types import ArrayLike, FloatArray
from ._validate import finite_array, nonnegative_array, nonnegative_scalar

__all__ = ["evolve", "diffuse", "biot_savart", "circulation"]

# exp(-x^2) < 1e-16 for x > sqrt(ln 1e16) = 6.07: the heat kernel is zero to
# double precision beyond 6.1 diffusion lengths sqrt(4 nu t).
_HEAT_KERNEL_REACH = 6.1


def _grid_spacing(name: str, coords: FloatArray) -> float:
    if coords.ndim != 1 or coords.size < 2:
        raise ValueError(f"{name} must be a 1-D array of at least 2 coordinates, got shape {coords.shape}")
    steps = np.diff(coords)
    h = float(steps.mean())
    if not h > 0.0 or np.max(np.abs(steps - h)) > 1e-9 * abs(h) * coords.size:
        raise ValueError(
            f"{name} must be uniformly spaced and increasing, got steps from "
            f"{float(steps.min())!r} to {float(steps.max())!r}"
        )
    return h


def _check_grid(omega0: ArrayLike, x: ArrayLike, y: ArrayLike) -> tuple[FloatArray, float, float]:
    w0 = finite_array("omega0", omega0)
    xs = finite_array("x", x)
    ys = finite_array("y", y)
    dx = _grid_spacing("x", xs)
    dy = _grid_spacing("y", ys)
    if w0.shape != (ys.size, xs.size):
        raise ValueError(f"omega0 must have shape (len(y), len(x)) = {(ys.size, xs.size)}, got {w0.shape}")
    return w0, dx, dy


def _padded_wavenumbers(
    nx: int, ny: int, dx: float, dy: float, reach: float
) -> tuple[int, int, NDArray[np.floating[Any]], NDArray[np.floating[Any]]]:
    """FFT sizes and wavenumbers of a grid padded to ``grid extent + 2 reach`` per direction."""
    nfx = sfft.next_fast_len(int(math.ceil(nx + 2.0 * reach / dx)) + 1, real=True)
    nfy = sfft.next_fast_len(int(math.ceil(ny + 2.0 * reach / dy)) + 1, real=True)
    kx = 2.0 * math.pi * np.fft.rfftfreq(nfx, d=dx)
    ky = 2.0 * math.pi * np.fft.fftfreq(nfy, d=dy)
    return nfx, nfy, kx[None, :], ky[:, None]


@overload
def _apply(
    w0: FloatArray, dx: float, dy: float, t: float, nu: float, velocity: Literal[False]
) -> FloatArray: ...
@overload
def _apply(
    w0: FloatArray, dx: float, dy: float, t: float, nu: float, velocity: Literal[True]
) -> tuple[FloatArray, FloatArray, FloatArray]: ...
def _apply(
    w0: FloatArray, dx: float, dy: float, t: float, nu: float, velocity: bool
) -> FloatArray | tuple[FloatArray, FloatArray, FloatArray]:
    """``omega`` at ``t`` (``velocity=False``), or ``(omega, u, v)``."""
    ny, nx = w0.shape
    spread = _HEAT_KERNEL_REACH * math.sqrt(4.0 * nu * t)
    # Largest distance between a target point and a (diffused) source point.
    kernel_radius = math.hypot(nx * dx, ny * dy) + spread
    # The padded period must exceed grid + kernel radius + spread so neither the
    # truncated Biot-Savart kernel nor the heat kernel wraps onto the grid.
    reach = kernel_radius + spread if velocity else spread
    nfx, nfy, kx, ky = _padded_wavenumbers(nx, ny, dx, dy, reach)
    k2 = kx**2 + ky**2
    w_hat = sfft.rfft2(w0, s=(nfy, nfx)) * np.exp(-nu * k2 * t)
    omega: FloatArray = sfft.irfft2(w_hat, s=(nfy, nfx))[:ny, :nx]
    if not velocity:
        return omega
    k = np.sqrt(k2)
    with np.errstate(divide="ignore", invalid="ignore"):
        green = (1.0 - j0(k * kernel_radius)) / k2
    green[0, 0] = 0.0  # limit k -> 0 of k (1 - J0(kL))/k^2 is 0
    u = sfft.irfft2(1j * ky * green * w_hat, s=(nfy, nfx))[:ny, :nx]
    v = sfft.irfft2(-1j * kx * green * w_hat, s=(nfy, nfx))[:ny, :nx]
    return omega, u, v


def _times(t: ArrayLike) -> tuple[FloatArray, bool]:
    t_arr = nonnegative_array("t", t)
    if t_arr.ndim > 1:
        raise ValueError(f"t must be a scalar or a 1-D array, got shape {t_arr.shape}")
    return np.atleast_1d(t_arr), t_arr.ndim == 0


def evolve(
    omega0: ArrayLike, x: ArrayLike, y: ArrayLike, t: ArrayLike, *, nu: float
) -> tuple[FloatArray, FloatArray, FloatArray]:
    """Vorticity and free-space velocity ``(omega, u, v)`` at time(s) ``t`` from ``omega0``.

    ``omega0[j, i]`` is the vorticity at ``(x[i], y[j])`` on a uniform grid.  For
    an array ``t`` the outputs gain a leading time axis.
    """
    w0, dx, dy = _check_grid(omega0, x, y)
    nu = nonnegative_scalar("nu", nu)
    times, scalar = _times(t)
    out = [_apply(w0, dx, dy, float(ti), nu, velocity=True) for ti in times]
    omega, u, v = (np.stack(parts) for parts in zip(*out, strict=True))
    if scalar:
        return omega[0], u[0], v[0]
    return omega, u, v


def diffuse(omega0: ArrayLike, x: ArrayLike, y: ArrayLike, t: ArrayLike, *, nu: float) -> FloatArray:
    """Heat-kernel diffusion of ``omega0`` to time(s) ``t`` (no velocity)."""
    w0, dx, dy = _check_grid(omega0, x, y)
    nu = nonnegative_scalar("nu", nu)
    times, scalar = _times(t)
    omega = np.stack([_apply(w0, dx, dy, float(ti), nu, velocity=False) for ti in times])
    return omega[0] if scalar else omega


def biot_savart(omega: ArrayLike, x: ArrayLike, y: ArrayLike) -> tuple[FloatArray, FloatArray]:
    """Free-space velocity ``(u, v)`` induced by ``omega`` on the grid (zero outside it)."""
    w0, dx, dy = _check_grid(omega, x, y)
    _, u, v = _apply(w0, dx, dy, 0.0, 0.0, velocity=True)
    return u, v


def circulation(omega: ArrayLike, x: ArrayLike, y: ArrayLike) -> FloatArray | float:
    """``Gamma = sum omega dx dy`` over the last two axes (spectrally accurate for smooth compact omega)."""
    w = finite_array("omega", omega)
    dx = _grid_spacing("x", finite_array("x", x))
    dy = _grid_spacing("y", finite_array("y", y))
    gamma: FloatArray | float = w.sum(axis=(-2, -1)) * dx * dy  # a NumPy scalar for a 2-D omega
    return gamma
