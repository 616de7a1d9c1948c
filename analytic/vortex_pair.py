"""Pseudo-spectral Navier--Stokes reference for the co-rotating vortex pair.

The pair (docs/scenes.md#vortex-pair) has no closed form (the paper compared
with an FEM code that is not available), so this module computes an
independent, converged reference and ships its time series to ``t = 14`` as
``analytic/data/vortex_pair_reference.csv`` (load it with ``reference()``).

Equations
---------
2D incompressible Navier--Stokes in vorticity--streamfunction form,

    d omega/dt + u . grad omega = nu lap omega,   -lap psi = omega,   u = (psi_y, -psi_x),

initial vorticity: two Lamb--Oseen vortices ``omega = (2 q / r0^2) exp(-|x - x_i|^2 / r0^2)``
(``q = 0.5``, ``r0 = 1``, i.e. ``v_theta = q r0^2 (1 - exp(-r^2/r0^2))/r``) centred at
``x = +-2.5`` (``b0 = 5``); each has circulation ``Gamma = 2 pi q r0^2 = pi`` and
``nu = pi/100`` so that ``Re = Gamma/nu = 100``, the paper's formula in its §5.6
(the choice of reading is discussed in docs/scenes.md#vortex-pair).

Numerical method
----------------
* Fourier pseudo-spectral in a periodic square box ``[-L/2, L/2)^2`` with
  ``N x N`` points, real FFTs (``scipy.fft.rfft2``), the 2/3 rule (modes with
  ``|k_x|`` or ``|k_y|`` above ``(2/3) k_Nyquist`` are zeroed in the initial
  field and in every nonlinear term, so the field stays band limited).
* Time: ETDRK4 of Cox & Matthews (2002), the exponential Runge--Kutta scheme
  that treats ``-nu |k|^2`` exactly, with the phi-functions evaluated by the
  contour-integral method of Kassam & Trefethen (2005).  Fixed step ``dt``.
* **Image correction** (default on).  A periodic box cannot hold a net
  circulation: the solver's streamfunction is that of ``omega`` minus its mean
  ``Gamma_tot/L^2``.  The periodic Green's function of the square box is
  ``G_p(x) = -(1/2pi) log|x| + |x|^2/(4 L^2) + const + O(|x|^4/L^4)`` (the
  quadratic term is the uniform background; the ``x^2 - y^2`` and ``xy`` terms
  vanish by the square's symmetry), so::

      psi_periodic = psi_free + (1/4L^2) int |x - y|^2 omega(y) dy + O(L^-4),

  i.e. the periodic velocity is the free-space velocity plus a rigid rotation
  at rate ``-Gamma_tot / (2 L^2)`` about the vorticity centroid.  This is the
  effect that periodic images slow the pair by ``pi b^2/L^2``
  (``Gamma_tot/(2L^2)`` over ``Gamma/(pi b^2)`` with ``Gamma_tot = 2 Gamma``).
  The solver subtracts it, using the exact free-space invariants
  ``Gamma_tot = int omega`` and ``M = int x omega`` of the initial field:

      u_free = u_periodic - (Gamma_tot y - M_y) / (2 L^2),
      v_free = v_periodic + (Gamma_tot x - M_x) / (2 L^2),

  both in the advection and in the diagnostics, leaving an ``O((b/L)^4)``
  residual.  This is valid while the vorticity is negligible at the box edge
  (checked: ``edge_vorticity`` in the output).  With the correction off the
  solver is the plain periodic one (used for the box-size study).

Diagnostics (per output time)
-----------------------------
``max_speed``
    maximum of ``|u_free|`` over the *continuous* spectral field: the grid
    maximum is refined by Newton iterations on the trigonometric interpolant
    (the grid maximum alone under-estimates it by ``O(dx^2)``, about 1 % at
    ``dx = 0.3``).
``x1, y1, x2, y2, separation, angle``
    centroids ``int_half x omega / int_half omega`` of the two halves of the
    plane cut by the line through the total centroid perpendicular to the
    principal axis of the vorticity second-moment tensor; ``separation`` is
    ``b = |x1 - x2|`` and ``angle`` the (unwrapped) direction of ``x1 - x2``.
``core_radius``
    second-moment radius ``a = sqrt(int_half |x - x_i|^2 omega / int_half omega)``
    averaged (in ``a^2``) over the two halves; ``a = r0`` for a Lamb--Oseen vortex
    of core size ``r0``.
``max_vorticity``, ``centre_curvature``
    maximum of ``omega`` (Newton-refined) and the largest eigenvalue of the
    Hessian of ``omega`` at the total centroid.
``merger`` (``merger_time()``)
    defined as the time at which the centre of the pair turns from a saddle
    of ``omega`` into its maximum -- the two vorticity maxima coalesce -- i.e. the
    first sign change of ``centre_curvature`` from positive to negative,
    located by linear interpolation between output times.
``energy_periodic``, ``enstrophy``, ``angular_impulse``
    ``(1/2) int |u_periodic|^2``, ``(1/2) int omega^2`` and
    ``int |x - x_c|^2 omega`` (free space: ``d/dt angular_impulse = 4 nu Gamma_tot``).

Sources: the paper ("WCSPH viscosity diffusion processes in vortex flows",
IJNMF 2011) section 5.6 for the set-up (docs/reference-solutions.md); Cox & Matthews,
J. Comput. Phys. 176 (2002); Kassam & Trefethen, SIAM J. Sci. Comput. 26 (2005).

Regenerate the shipped CSV (bit-for-bit, same platform and library versions):

    python -m analytic.vortex_pair --write-reference
"""

from __future__ import annotations

import argparse
import io
import math
import os
import sys
import time
from dataclasses import asdict, dataclass
from importlib import resources
from pathlib import Path
from typing import Any, Callable, Mapping, Sequence, overload

import numpy as np
from numpy.typing import NDArray
from scipy import fft as sfft

from ._types import ArrayLike, FloatArray
from ._validate import finite_array, finite_scalar, nonnegative_scalar, positive_int, positive_scalar

__all__ = [
    "PairConfig",
    "REFERENCE_CONFIG",
    "REFERENCE_COLUMNS",
    "SpectralVorticitySolver",
    "pair_initial_vorticity",
    "run_pair",
    "merger_time",
    "reference",
    "format_csv",
    "main",
]

# Threads per FFT.  scipy.fft splits a 2-D transform into batches of 1-D
# transforms, each computed identically whatever the thread count, so the
# results (and the shipped CSV) do not depend on this; it only sets the speed.
_FFT_WORKERS = max(1, min(4, os.cpu_count() or 1))


@dataclass(frozen=True)
class PairConfig:
    """All parameters of one vortex-pair run (the defaults are the shipped reference's)."""

    box: float = 80.0
    n: int = 256
    dt: float = 0.1
    t_end: float = 14.0
    output_interval: float = 0.1
    nu: float = math.pi / 100.0
    q: float = 0.5
    r0: float = 1.0
    half_separation: float = 2.5
    image_correction: bool = True

    def validated(self) -> "PairConfig":
        positive_scalar("box", self.box)
        n = positive_int("n", self.n)
        if n % 2 or n < 8:
            raise ValueError(f"n must be an even integer >= 8, got {self.n!r}")
        dt = positive_scalar("dt", self.dt)
        nonnegative_scalar("t_end", self.t_end)
        out = positive_scalar("output_interval", self.output_interval)
        ratio = out / dt
        if abs(ratio - round(ratio)) > 1e-9 * ratio:
            raise ValueError(f"output_interval must be a multiple of dt={dt}, got {self.output_interval!r}")
        nonnegative_scalar("nu", self.nu)
        finite_scalar("q", self.q)
        positive_scalar("r0", self.r0)
        nonnegative_scalar("half_separation", self.half_separation)
        return self


#: The configuration of the shipped reference (justified in benchmarks/ANALYTIC_RESULTS.md).
REFERENCE_CONFIG = PairConfig()

#: Columns of the shipped CSV, in order.
REFERENCE_COLUMNS = (
    "t",
    "max_speed",
    "separation",
    "core_radius",
    "x1",
    "y1",
    "x2",
    "y2",
    "angle",
    "max_vorticity",
    "centre_curvature",
    "energy_periodic",
    "enstrophy",
    "angular_impulse",
    "edge_vorticity",
)


#: the ETDRK4 coefficients ``(e, e2, q, f1, f2, f3)`` of :func:`_etdrk4_coefficients`
_Coefficients = tuple[FloatArray, FloatArray, FloatArray, FloatArray, FloatArray, FloatArray]
#: a field and its derivatives at a point: ``(f, f_x, f_y, f_xx, f_xy, f_yy)``
_Jet = tuple[float, float, float, float, float, float]
#: ``(x, y) -> (f, gradient, Hessian)`` of a scalar field at a point
_JetFunction = Callable[[float, float], tuple[float, FloatArray, FloatArray]]


def _etdrk4_coefficients(lin: FloatArray, dt: float, contour_points: int = 32) -> _Coefficients:
    """ETDRK4 coefficients for a diagonal linear operator ``lin`` (Kassam & Trefethen 2005).

    The phi-functions suffer cancellation for small ``dt*lin``; averaging them over
    a circle of radius 1 around each ``dt*lin`` in the complex plane (the
    Cauchy integral) evaluates them stably.  Done in row blocks to bound memory.
    """
    roots = np.exp(1j * math.pi * (np.arange(1, contour_points + 1) - 0.5) / contour_points)
    e = np.exp(dt * lin)
    e2 = np.exp(dt * lin / 2.0)
    q = np.empty_like(lin)
    f1 = np.empty_like(lin)
    f2 = np.empty_like(lin)
    f3 = np.empty_like(lin)
    rows = max(1, 2_000_000 // (lin.shape[1] * contour_points))
    for start in range(0, lin.shape[0], rows):
        lr = dt * lin[start : start + rows, :, None] + roots
        elr = np.exp(lr)
        q[start : start + rows] = dt * np.mean((np.exp(lr / 2.0) - 1.0) / lr, axis=-1).real
        f1[start : start + rows] = (
            dt * np.mean((-4.0 - lr + elr * (4.0 - 3.0 * lr + lr**2)) / lr**3, axis=-1).real
        )
        f2[start : start + rows] = dt * np.mean((2.0 + lr + elr * (-2.0 + lr)) / lr**3, axis=-1).real
        f3[start : start + rows] = (
            dt * np.mean((-4.0 - 3.0 * lr - lr**2 + elr * (4.0 - lr)) / lr**3, axis=-1).real
        )
    return e, e2, q, f1, f2, f3


class SpectralVorticitySolver:
    """2D incompressible NS in a periodic square box, vorticity form, ETDRK4 + 2/3 rule.

    ``omega0[j, i]`` is the vorticity at ``x[i] = -L/2 + i L/N``, ``y[j]`` likewise.
    With ``image_correction`` the advecting velocity is the free-space one to
    ``O((b/L)^4)`` (see the module docstring).
    """

    def __init__(
        self,
        omega0: ArrayLike,
        *,
        box: float,
        nu: float,
        dt: float,
        image_correction: bool = True,
    ) -> None:
        w0 = finite_array("omega0", omega0)
        if w0.ndim != 2 or w0.shape[0] != w0.shape[1] or w0.shape[0] % 2:
            raise ValueError(f"omega0 must be a square 2-D array with an even side, got shape {w0.shape}")
        self.box = positive_scalar("box", box)
        self.nu = nonnegative_scalar("nu", nu)
        self.dt = positive_scalar("dt", dt)
        self.image_correction = bool(image_correction)
        n = w0.shape[0]
        self.n = n
        self.dx = self.box / n
        self.x = -self.box / 2.0 + self.dx * np.arange(n)
        self.origin = -self.box / 2.0
        self.kx = (2.0 * math.pi / self.box) * np.fft.rfftfreq(n, d=1.0 / n)[None, :]
        self.ky = (2.0 * math.pi / self.box) * np.fft.fftfreq(n, d=1.0 / n)[:, None]
        self.k2 = self.kx**2 + self.ky**2
        self.inv_k2 = np.zeros_like(self.k2)
        self.inv_k2[self.k2 > 0] = 1.0 / self.k2[self.k2 > 0]
        # 2/3 rule: keep integer wavenumbers |m| < N/3 in each direction.
        m_cut = (2.0 / 3.0) * (n / 2.0) * (2.0 * math.pi / self.box)
        self.mask = ((np.abs(self.kx) < m_cut) & (np.abs(self.ky) < m_cut)).astype(float)
        self.w_hat = self._fft(w0) * self.mask
        self.time = 0.0
        self.steps = 0
        w_phys = self._ifft(self.w_hat)
        area = self.dx**2
        # Free-space invariants used by the image correction (exactly conserved by NS in the plane).
        self.gamma_total = float(w_phys.sum() * area)
        self.impulse = (
            float((w_phys * self.x[None, :]).sum() * area),
            float((w_phys * self.x[:, None]).sum() * area),
        )
        rate = 1.0 / (2.0 * self.box**2) if self.image_correction else 0.0
        # u_free = u_per + corr_u, v_free = v_per + corr_v with corr linear in (x, y).
        self._corr_u = -rate * (self.gamma_total * self.x[:, None] - self.impulse[1])  # depends on y
        self._corr_v = rate * (self.gamma_total * self.x[None, :] - self.impulse[0])  # depends on x
        self._corr_rate = rate * self.gamma_total
        self._coeffs = _etdrk4_coefficients(-self.nu * self.k2, self.dt)

    # -- transforms --------------------------------------------------------
    def _fft(self, field: FloatArray) -> NDArray[np.complex128]:
        spectrum: NDArray[np.complex128] = sfft.rfft2(field, workers=_FFT_WORKERS)
        return spectrum

    def _ifft(self, spectrum: NDArray[np.complex128]) -> FloatArray:
        field: FloatArray = sfft.irfft2(spectrum, s=(self.n, self.n), workers=_FFT_WORKERS)
        return field

    # -- fields ------------------------------------------------------------
    def vorticity(self) -> FloatArray:
        return self._ifft(self.w_hat)

    def periodic_velocity(self, w_hat: NDArray[np.complex128] | None = None) -> tuple[FloatArray, FloatArray]:
        w_hat = self.w_hat if w_hat is None else w_hat
        psi_hat = w_hat * self.inv_k2
        return self._ifft(1j * self.ky * psi_hat), self._ifft(-1j * self.kx * psi_hat)

    def velocity(self, w_hat: NDArray[np.complex128] | None = None) -> tuple[FloatArray, FloatArray]:
        """Velocity on the grid: free-space (to O(L^-4)) if the image correction is on."""
        u, v = self.periodic_velocity(w_hat)
        return u + self._corr_u, v + self._corr_v

    def _nonlinear(self, w_hat: NDArray[np.complex128]) -> NDArray[np.complex128]:
        u, v = self.velocity(w_hat)
        wx = self._ifft(1j * self.kx * w_hat)
        wy = self._ifft(1j * self.ky * w_hat)
        nonlinear: NDArray[np.complex128] = -self._fft(u * wx + v * wy) * self.mask
        return nonlinear

    # -- time stepping -----------------------------------------------------
    def step(self) -> None:
        e, e2, q, f1, f2, f3 = self._coeffs
        w = self.w_hat
        nw = self._nonlinear(w)
        a = e2 * w + q * nw
        na = self._nonlinear(a)
        b = e2 * w + q * na
        nb = self._nonlinear(b)
        c = e2 * a + q * (2.0 * nb - nw)
        nc = self._nonlinear(c)
        self.w_hat = e * w + nw * f1 + 2.0 * (na + nb) * f2 + nc * f3
        self.steps += 1
        self.time = self.steps * self.dt

    # -- point evaluation of the spectral interpolant ------------------------
    def _point_sums(
        self, spectra: Sequence[NDArray[np.complex128]], x: float, y: float, orders: Sequence[tuple[int, int]]
    ) -> list[list[float]]:
        """Values at ``(x, y)`` of the derivatives ``d^a/dx^a d^b/dy^b`` of each real field
        given by its rfft2."""
        ex = np.exp(1j * self.kx[0] * (x - self.origin))
        ey = np.exp(1j * self.ky[:, 0] * (y - self.origin))
        # rfft2 stores k_x >= 0 only: the conjugate half doubles every k_x > 0 column.
        weight = np.full(self.kx.shape[1], 2.0)
        weight[0] = 1.0
        if self.n % 2 == 0:
            weight[-1] = 1.0
        phase = ey[:, None] * (ex * weight)[None, :] / self.n**2
        out = []
        for spectrum in spectra:
            sp = spectrum * phase
            vals = []
            for a, b in orders:
                vals.append(float(np.sum(sp * (1j * self.kx) ** a * (1j * self.ky) ** b).real))
            out.append(vals)
        return out

    _ORDERS = ((0, 0), (1, 0), (0, 1), (2, 0), (1, 1), (0, 2))

    def _velocity_jet(self, x: float, y: float) -> tuple[_Jet, _Jet]:
        psi_hat = self.w_hat * self.inv_k2
        (u, ux, uy, uxx, uxy, uyy), (v, vx, vy, vxx, vxy, vyy) = self._point_sums(
            (1j * self.ky * psi_hat, -1j * self.kx * psi_hat), x, y, self._ORDERS
        )
        if self.image_correction:
            rate = 1.0 / (2.0 * self.box**2)
            u += -rate * (self.gamma_total * y - self.impulse[1])
            uy += -self._corr_rate
            v += rate * (self.gamma_total * x - self.impulse[0])
            vx += self._corr_rate
        return (u, ux, uy, uxx, uxy, uyy), (v, vx, vy, vxx, vxy, vyy)

    def _refine_max(
        self, jet: _JetFunction, x: float, y: float, max_iter: int = 30
    ) -> tuple[float, float, float]:
        """Newton iterations for a local maximum of a function given by ``jet(x, y) -> (f, g, H)``."""
        f0, _, _ = jet(x, y)
        best = (f0, x, y)
        for _ in range(max_iter):
            f, g, h = jet(x, y)
            if f > best[0]:
                best = (f, x, y)
            if np.all(np.linalg.eigvalsh(h) < 0):
                step = -np.linalg.solve(h, g)
            else:  # not concave here: a cautious gradient step
                step = g / (np.linalg.norm(g) + 1e-300) * 0.25 * self.dx
            length = np.linalg.norm(step)
            if length > self.dx:
                step *= self.dx / length
            x, y = x + step[0], y + step[1]
            if length < 1e-13 * self.box:
                break
        f, _, _ = jet(x, y)
        if f > best[0]:
            best = (f, x, y)
        return best

    def speed_squared_jet(self, x: float, y: float) -> tuple[float, FloatArray, FloatArray]:
        (u, ux, uy, uxx, uxy, uyy), (v, vx, vy, vxx, vxy, vyy) = self._velocity_jet(x, y)
        f = u * u + v * v
        g = 2.0 * np.array([u * ux + v * vx, u * uy + v * vy])
        h = 2.0 * np.array(
            [
                [ux * ux + u * uxx + vx * vx + v * vxx, ux * uy + u * uxy + vx * vy + v * vxy],
                [ux * uy + u * uxy + vx * vy + v * vxy, uy * uy + u * uyy + vy * vy + v * vyy],
            ]
        )
        return f, g, h

    def vorticity_jet(self, x: float, y: float) -> tuple[float, FloatArray, FloatArray]:
        ((w, wx, wy, wxx, wxy, wyy),) = self._point_sums((self.w_hat,), x, y, self._ORDERS)
        return w, np.array([wx, wy]), np.array([[wxx, wxy], [wxy, wyy]])

    def max_speed(self) -> tuple[float, float, float]:
        """``(max |u|, x, y)`` of the continuous spectral velocity (grid maximum refined by Newton)."""
        u, v = self.velocity()
        speed2 = u * u + v * v
        j, i = np.unravel_index(int(np.argmax(speed2)), speed2.shape)
        f, x, y = self._refine_max(self.speed_squared_jet, float(self.x[i]), float(self.x[j]))
        return math.sqrt(max(f, float(speed2[j, i]))), x, y

    # -- diagnostics -------------------------------------------------------
    def diagnostics(self) -> dict[str, float]:
        w = self.vorticity()
        area = self.dx**2
        xg = self.x[None, :]
        yg = self.x[:, None]
        gamma = w.sum() * area
        xc = (w * xg).sum() * area / gamma
        yc = (w * yg).sum() * area / gamma
        dxg, dyg = xg - xc, yg - yc
        inertia = (
            np.array(
                [
                    [(w * dxg * dxg).sum(), (w * dxg * dyg).sum()],
                    [(w * dxg * dyg).sum(), (w * dyg * dyg).sum()],
                ]
            )
            * area
        )
        axis = np.linalg.eigh(inertia)[1][:, -1]  # principal axis: the line through both vortices
        # Weight each cell by the exact fraction of its area on the positive side
        # of the cut (a sharp 0/1 mask would make the half-plane sums only O(dx)).
        fraction = _cell_fraction_beyond_line(dxg * axis[0] + dyg * axis[1], axis, self.dx)
        halves = []
        for weight in (fraction, 1.0 - fraction):
            wm = w * weight
            g_half = wm.sum() * area
            cx = (wm * xg).sum() * area / g_half
            cy = (wm * yg).sum() * area / g_half
            a2 = (wm * ((xg - cx) ** 2 + (yg - cy) ** 2)).sum() * area / g_half
            halves.append((cx, cy, a2))
        (x1, y1, a21), (x2, y2, a22) = halves
        speed, _, _ = self.max_speed()
        j, i = np.unravel_index(int(np.argmax(w)), w.shape)
        w_max, _, _ = self._refine_max(self.vorticity_jet, float(self.x[i]), float(self.x[j]))
        _, _, hess_centre = self.vorticity_jet(float(xc), float(yc))
        u_per, v_per = self.periodic_velocity()
        edge = max(np.abs(w[0, :]).max(), np.abs(w[:, 0]).max())
        return {
            "t": self.time,
            "max_speed": speed,
            "separation": math.hypot(x1 - x2, y1 - y2),
            "core_radius": math.sqrt(0.5 * (a21 + a22)),
            "x1": x1,
            "y1": y1,
            "x2": x2,
            "y2": y2,
            "angle": math.atan2(y1 - y2, x1 - x2),
            "max_vorticity": max(w_max, float(w.max())),
            "centre_curvature": float(np.linalg.eigvalsh(hess_centre)[-1]),
            "energy_periodic": 0.5 * float((u_per**2 + v_per**2).sum() * area),
            "enstrophy": 0.5 * float((w**2).sum() * area),
            "angular_impulse": float((w * (dxg**2 + dyg**2)).sum() * area),
            "edge_vorticity": float(edge),
        }


def _cell_fraction_beyond_line(distance: FloatArray, normal: FloatArray, h: float) -> FloatArray:
    """Area fraction of the square cell of side ``h`` centred at signed distance ``distance``
    on the side ``n . p > 0``.

    The projection of a uniform square onto the unit normal ``n`` is the sum of
    two uniform variables of half-widths ``a = |n_x| h/2``, ``b = |n_y| h/2``
    (``a >= b`` after sorting): a trapezoidal density whose CDF is piecewise
    quadratic.  The fraction is that CDF at ``distance``.
    """
    a, b = sorted((abs(float(normal[0])) * h / 2.0, abs(float(normal[1])) * h / 2.0), reverse=True)
    z = distance
    if b < 1e-12 * h:  # axis-aligned cut: uniform projection
        return np.clip(0.5 + z / (2.0 * a), 0.0, 1.0)
    lower = (z + a + b) ** 2 / (8.0 * a * b)
    middle = 0.5 + z / (2.0 * a)
    upper = 1.0 - (a + b - z) ** 2 / (8.0 * a * b)
    out = np.where(z <= -a + b, lower, np.where(z < a - b, middle, upper))
    return np.where(z <= -a - b, 0.0, np.where(z >= a + b, 1.0, out))


def pair_initial_vorticity(
    x: ArrayLike, *, q: float = 0.5, r0: float = 1.0, half_separation: float = 2.5
) -> FloatArray:
    """Two Lamb--Oseen vortices ``(2 q/r0^2) exp(-|x - x_i|^2/r0^2)`` at ``(+-half_separation, 0)``
    on the grid ``x x x``."""
    xs = finite_array("x", x)
    q = finite_scalar("q", q)
    r0 = positive_scalar("r0", r0)
    d = nonnegative_scalar("half_separation", half_separation)
    xg, yg = xs[None, :], xs[:, None]
    peak = 2.0 * q / r0**2  # omega(0) of v_theta = q r0^2 (1 - exp(-r^2/r0^2))/r
    return peak * (np.exp(-((xg - d) ** 2 + yg**2) / r0**2) + np.exp(-((xg + d) ** 2 + yg**2) / r0**2))


def _unwrap_angle(series: dict[str, FloatArray]) -> None:
    # The two halves are labelled by the principal axis' sign, which can flip
    # between samples; the pair is symmetric, so the angle is defined mod pi.
    angle = series["angle"]
    unwrapped = np.unwrap(angle, period=math.pi)
    flip = np.round((unwrapped - angle) / math.pi).astype(int) % 2 == 1
    for a, b in (("x1", "x2"), ("y1", "y2")):
        first, second = series[a].copy(), series[b].copy()
        series[a] = np.where(flip, second, first)
        series[b] = np.where(flip, first, second)
    series["angle"] = unwrapped


@overload
def run_pair(
    config: PairConfig = ..., *, snapshot_times: tuple[()] = ..., progress: bool = ...
) -> dict[str, FloatArray]: ...
@overload
def run_pair(
    config: PairConfig = ..., *, snapshot_times: tuple[float, ...], progress: bool = ...
) -> dict[str, Any]: ...
def run_pair(
    config: PairConfig = REFERENCE_CONFIG,
    *,
    snapshot_times: tuple[float, ...] = (),
    progress: bool = False,
) -> dict[str, Any]:
    """Run the vortex pair and return its diagnostics as a dict of arrays (one entry per output time).

    ``snapshot_times`` (multiples of ``output_interval``) add ``"snapshots"``: a
    dict ``t -> vorticity grid`` and ``"x"``: the grid coordinates (every
    other value is a float64 array, one entry per output time).
    """
    config = config.validated()
    solver = SpectralVorticitySolver(
        pair_initial_vorticity(
            -config.box / 2.0 + (config.box / config.n) * np.arange(config.n),
            q=config.q,
            r0=config.r0,
            half_separation=config.half_separation,
        ),
        box=config.box,
        nu=config.nu,
        dt=config.dt,
        image_correction=config.image_correction,
    )
    steps_per_output = int(round(config.output_interval / config.dt))
    n_outputs = int(math.floor(config.t_end / config.output_interval + 1e-9))
    snap_steps = {int(round(ts / config.dt)): ts for ts in snapshot_times}
    rows = [solver.diagnostics()]
    snapshots: dict[float, FloatArray] = {}
    if 0 in snap_steps:
        snapshots[snap_steps[0]] = solver.vorticity()
    start = time.perf_counter()
    for k in range(1, n_outputs + 1):
        for _ in range(steps_per_output):
            solver.step()
            if solver.steps in snap_steps:
                snapshots[snap_steps[solver.steps]] = solver.vorticity()
        rows.append(solver.diagnostics())
        if progress and (k % max(1, n_outputs // 20) == 0 or k == n_outputs):
            elapsed = time.perf_counter() - start
            print(
                f"  t = {solver.time:8.3f}  max|u| = {rows[-1]['max_speed']:.6f}"
                f"  b = {rows[-1]['separation']:.4f}  ({elapsed:.1f} s)",
                file=sys.stderr,
            )
    series: dict[str, Any] = {name: np.array([row[name] for row in rows]) for name in REFERENCE_COLUMNS}
    # Output times as exact multiples of the step (not accumulated sums).
    series["t"] = np.arange(n_outputs + 1) * steps_per_output * config.dt
    _unwrap_angle(series)
    if snapshot_times:
        series["snapshots"] = snapshots
        series["x"] = solver.x
    return series


def merger_time(series: Mapping[str, ArrayLike]) -> float:
    """First time the centre of the pair becomes a vorticity maximum (``centre_curvature`` turns negative).

    Linear interpolation between output samples; ``nan`` if it does not happen
    within the series.
    """
    t = np.asarray(series["t"], dtype=float)
    c = np.asarray(series["centre_curvature"], dtype=float)
    idx = np.nonzero((c[:-1] > 0.0) & (c[1:] <= 0.0))[0]
    if idx.size == 0:
        return float("nan")
    i = int(idx[0])
    return float(t[i] + (t[i + 1] - t[i]) * c[i] / (c[i] - c[i + 1]))


# -- the shipped CSV -----------------------------------------------------------
_CSV_NAME = "vortex_pair_reference.csv"
_FLOAT_FORMAT = "{:.12e}"  # fixed formatting so regeneration is byte-identical


def format_csv(series: Mapping[str, FloatArray], config: PairConfig) -> str:
    """The CSV text: ``#`` comment lines with the configuration, a header, then rows."""
    buf = io.StringIO()
    buf.write("# co-rotating Lamb-Oseen vortex pair, pseudo-spectral NS reference (analytic.vortex_pair)\n")
    buf.write("# regenerate: python -m analytic.vortex_pair --write-reference\n")
    buf.write("# config: " + ", ".join(f"{k}={v!r}" for k, v in asdict(config).items()) + "\n")
    buf.write(",".join(REFERENCE_COLUMNS) + "\n")
    for i in range(len(series["t"])):
        buf.write(",".join(_FLOAT_FORMAT.format(float(series[c][i])) for c in REFERENCE_COLUMNS) + "\n")
    return buf.getvalue()


def reference() -> dict[str, FloatArray]:
    """The shipped reference time series (to ``t = 14``) as a dict ``column name -> array``.

    Columns: see ``REFERENCE_COLUMNS``; at least ``t, max_speed, separation, core_radius``.
    """
    text = resources.files("analytic").joinpath("data").joinpath(_CSV_NAME).read_text()
    lines = [line for line in text.splitlines() if line and not line.startswith("#")]
    names = lines[0].split(",")
    data = np.loadtxt(lines[1:], delimiter=",", ndmin=2)
    return {name: data[:, i].copy() for i, name in enumerate(names)}


def _default_csv_path() -> Path:
    return Path(__file__).resolve().parent / "data" / _CSV_NAME


def main(argv: list[str] | None = None) -> int:
    parser = argparse.ArgumentParser(
        prog="python -m analytic.vortex_pair",
        description="Run the vortex-pair reference (default configuration = the shipped CSV).",
    )
    parser.add_argument("--write-reference", action="store_true", help=f"write analytic/data/{_CSV_NAME}")
    parser.add_argument("--output", type=Path, help="write the CSV here instead")
    parser.add_argument(
        "--check", action="store_true", help="regenerate and compare byte-for-byte with the shipped CSV"
    )
    parser.add_argument("--quiet", action="store_true")
    args = parser.parse_args(argv)
    start = time.perf_counter()
    series = run_pair(REFERENCE_CONFIG, progress=not args.quiet)
    text = format_csv(series, REFERENCE_CONFIG)
    elapsed = time.perf_counter() - start
    print(f"run time {elapsed:.1f} s; merger time within run: {merger_time(series)}", file=sys.stderr)
    if args.check:
        shipped = _default_csv_path().read_text()
        same = shipped == text
        print("identical to the shipped CSV" if same else "DIFFERS from the shipped CSV", file=sys.stderr)
        return 0 if same else 1
    target = args.output if args.output else (_default_csv_path() if args.write_reference else None)
    if target is None:
        sys.stdout.write(text)
    else:
        target.parent.mkdir(parents=True, exist_ok=True)
        target.write_text(text)
        print(f"wrote {target}", file=sys.stderr)
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
