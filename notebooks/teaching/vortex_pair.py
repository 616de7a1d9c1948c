"""Exercises and figure helpers of ``notebooks/vortex_pair.py``.

:func:`cell_extent` gives an image of grid samples the extent that puts each
cell's centre on its sample point; :func:`speed_panels` returns the one
quantity the notebook's comparison figure shows for the spectral reference
and for the SPH particles (the speed, in m/s; the notebook says why speed and
not vorticity).
"""

from __future__ import annotations

import math
from typing import NamedTuple

import numpy as np
from scipy.interpolate import RegularGridInterpolator

from analytic import vortex_pair as spectral
from sphref._types import FloatArray
from sphref.particles import Particles

from . import Exercise

_CONFIG = spectral.REFERENCE_CONFIG


def cell_extent(x: FloatArray, y: FloatArray) -> tuple[float, float, float, float]:
    """``(left, right, bottom, top)`` for ``imshow(..., extent=...)`` of samples at the
    uniformly spaced points ``x`` (columns) and ``y`` (rows): each cell is one spacing
    wide and centred on its sample, so the extent reaches half a spacing beyond the
    first and the last point (``[x0 - dx/2, x1 + dx/2, y0 - dy/2, y1 + dy/2]``)."""
    edges = []
    for name, points in (("x", np.asarray(x, dtype=float)), ("y", np.asarray(y, dtype=float))):
        if points.ndim != 1 or points.size < 2:
            raise ValueError(f"{name} must be a 1-D array of at least two points, got shape {points.shape}")
        steps = np.diff(points)
        spacing = float(steps.mean())
        if not spacing > 0 or not np.allclose(steps, spacing, rtol=1e-9, atol=0.0):
            raise ValueError(f"{name} must be increasing and uniformly spaced")
        edges += [float(points[0]) - spacing / 2, float(points[-1]) + spacing / 2]
    return edges[0], edges[1], edges[2], edges[3]


class Panels(NamedTuple):
    """What the comparison figure shows, for both solutions: one quantity, one unit."""

    quantity: str
    unit: str
    reference: FloatArray  # on the spectral grid, [row = y, column = x]
    reference_at_particles: FloatArray  # the reference interpolated to the fluid particles
    sph: FloatArray  # at the fluid particles


def reference_velocity(vorticity: FloatArray, box: float) -> tuple[FloatArray, FloatArray]:
    """The free-space velocity ``(u, v)`` on the grid of a spectral vorticity snapshot
    (the reference's own Poisson solve and image correction)."""
    solver = spectral.SpectralVorticitySolver(vorticity, box=box, nu=_CONFIG.nu, dt=_CONFIG.dt)
    return solver.velocity()


def speed_panels(vorticity: FloatArray, grid: FloatArray, box: float, particles: Particles) -> Panels:
    """The speed of the spectral reference (from its vorticity snapshot on the grid
    ``grid x grid``) and of the SPH fluid particles, and the reference's speed
    interpolated (cubic) to the particles."""
    u, v = reference_velocity(vorticity, box)
    fluid = particles.fluid
    points = np.column_stack((particles.y[fluid], particles.x[fluid]))
    # the components are smooth; the speed has a kink where the velocity vanishes (the
    # stagnation points), so the components are interpolated and the speed taken after
    u_p, v_p = (RegularGridInterpolator((grid, grid), c, method="cubic")(points) for c in (u, v))
    sph = np.hypot(particles.vx[fluid], particles.vy[fluid])
    return Panels("speed", "m/s", np.hypot(u, v), np.hypot(u_p, v_p), sph)


def _circulation_total() -> float:
    """The pair's total circulation, the integral of its initial vorticity on the reference grid."""
    n, box = _CONFIG.n, _CONFIG.box
    x = -box / 2 + (box / n) * np.arange(n)
    omega = spectral.pair_initial_vorticity(
        x, q=_CONFIG.q, r0=_CONFIG.r0, half_separation=_CONFIG.half_separation
    )
    return float(omega.sum() * (box / n) ** 2)


def _turning_rate() -> float:
    """The reference's turning rate over its first second: a straight-line fit to the pair's angle."""
    reference = spectral.reference()
    first_second = reference["t"] <= 1.0 + 1e-9
    return float(np.polyfit(reference["t"][first_second], np.unwrap(reference["angle"][first_second]), 1)[0])


SPECTRAL_N = 64  # the grid of the 2/3-rule exercise


def _kept_wavenumbers(n: int) -> FloatArray:
    """The wavenumbers k_x (1/m) of the modes the 2/3 rule keeps on an ``n``-point grid of the box."""
    x = -_CONFIG.box / 2 + (_CONFIG.box / n) * np.arange(n)
    solver = spectral.SpectralVorticitySolver(
        spectral.pair_initial_vorticity(x), box=_CONFIG.box, nu=_CONFIG.nu, dt=_CONFIG.dt
    )
    kx = np.abs(solver.kx[0])
    return np.asarray(kx[solver.mask[0] > 0], dtype=float)


turning_rate = Exercise(
    name="turning_rate",
    expected=_turning_rate,
    mistake=lambda: (_circulation_total() / 2) / (2 * math.pi * (2 * _CONFIG.half_separation) ** 2),
    mistake_is="dividing each vortex's speed Gamma / (2 pi b) by b instead of by its radius b/2",
    solution_text="""
Each vortex sits at the distance b/2 from the pair's centre and moves with the
velocity the other induces there, Gamma / (2 pi b). Its angular velocity about
the centre is that speed over b/2:
Omega = Gamma / (2 pi b) / (b/2) = Gamma / (pi b^2) = pi / (25 pi) = 0.04 rad/s.
The reference turns a quarter of a per cent slower: the cores are not points.
""",
    rel_tol=0.02,
    why="the point-vortex rate differs from the reference's by the cores' finite size, a quarter of a "
    "per cent; 2 % admits that and rounding, while the factor-2 slip fails",
)

image_rotation = Exercise(
    name="image_rotation",
    expected=lambda: _circulation_total() / (2 * _CONFIG.box**2),
    mistake=lambda: (_circulation_total() / 2) / (2 * _CONFIG.box**2),
    mistake_is="using one vortex's circulation Gamma instead of the pair's Gamma_tot = 2 Gamma",
    solution_text="""
Gamma_tot is the circulation of both vortices, 2 x 2 pi q r0^2 = 2 pi, and L = 80 m, so
Gamma_tot / (2 L^2) = 2 pi / 12800 = 4.9e-4 rad/s: about 1.2 % of the pair's own turning rate.
""",
    rel_tol=0.005,
    why="circulation and box are exact (the grid integral of the Gaussians is 2 pi to round-off); 0.5 % "
    "admits an answer rounded to three digits, the one-vortex slip is a factor 2",
)

kept_wavenumber = Exercise(
    name="kept_wavenumber",
    expected=lambda: float(_kept_wavenumbers(SPECTRAL_N).max()),
    mistake=lambda: math.pi * SPECTRAL_N / _CONFIG.box,
    mistake_is="taking the Nyquist wavenumber pi N / L, forgetting that the 2/3 rule zeroes the top third",
    solution_text="""
The grid's modes are k_x = m 2 pi / L with integer m up to the Nyquist m = N/2 = 32.
The 2/3 rule keeps |m| < (2/3)(N/2) = 21.3, so the largest kept mode is m = 21:
k = 21 x 2 pi / 80 m = 1.65 1/m (the cut-off (2/3) pi N / L = 1.68 1/m itself lies
between modes 21 and 22).
""",
    abs_tol=0.25 * 2 * math.pi / _CONFIG.box,
    why="the kept wavenumbers are 2 pi / L = 0.0785 1/m apart; a quarter of that tells neighbouring "
    "modes (and the cut-off between them) apart and admits rounding",
)

EXERCISES = (turning_rate, image_rotation, kept_wavenumber)
