"""Diagnostics of a particle state at an output time (docs/scenes.md: what every scene measures).

Over the fluid particles: maximum speed and where, kinetic energy
``K = sum m |v|^2 / 2``, linear momentum ``sum m v``, angular momentum
``L = sum m (r - c) x v`` about the scene's centre ``c``, density range; for
a rotating scene with reference ``Omega`` the relative error of the paper's
eq. 23, ``RE = sqrt(v_r^2 + (v_theta - Omega r)^2) / (Omega r)`` (centre
particle excluded), maximum and where; and a radial profile of ``v_theta``
(bin means) about the centre.

**Field error** (:func:`velocity_error`), for a scene whose frame carries
its exact (or reference) velocity field ``v_e(x, y, t)``: over the fluid
particles ``a``, with ``e_a = v_a - v_e(x_a, y_a, t)``,

- relative L2: ``sqrt(sum m_a |e_a|^2 / sum m_a |v_e(x_a)|^2)`` (the
  kinetic-energy norm of the error over that of the exact field, both
  sampled at the particles: the mass-weighted sum is the particle
  quadrature of ``int rho |e|^2 dA``);
- relative Linf: ``max_a |e_a| / max_a |v_e(x_a)|``,

over the fluid particles where the scene's field is defined (finite).

Both compare values at the same points, so a start state that samples the
exact field at the particles has zero field error (round-off), unlike the
maximum speed, whose sampled maximum misses the continuous one.

Cost: O(N) per call, a handful of array passes (plus one evaluation of the
exact field at the fluid particles for the field error).
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from typing import Callable

import numpy as np

from ._types import ArrayLike, FloatArray, IndexArray
from .particles import Particles

#: Fluid particles closer than this fraction of the mean spacing to the
#: centre are excluded from RE (eq. 23 divides by Omega r).
_CENTRE_EXCLUSION = 1e-9

#: ``(x, y, t) -> (vx, vy)``: a scene's exact (or reference) velocity field
#: at the points ``(x, y)`` and time ``t`` (:func:`velocity_error`).
VelocityField = Callable[[FloatArray, FloatArray, float], tuple[FloatArray, FloatArray]]

#: The time-series columns of :func:`velocity_error`, in its order.
VELOCITY_ERROR_COLUMNS = ("velocity_error_l2", "velocity_error_linf")


@dataclass(frozen=True)
class Frame:
    """Where diagnostics measure from: the centre, an optional rigid
    rotation rate for eq. 23, and the radial profile bins."""

    centre: tuple[float, float] = (0.0, 0.0)
    rotation_rate: float | None = None
    profile_edges: FloatArray | None = None
    #: particles left out of eq. 23 by identity: the one that starts at the
    #: centre of a rings layout (Omega r ~ 0 makes its RE meaningless even
    #: after it has drifted off the exact centre)
    rotation_error_excludes: tuple[int, ...] = ()
    #: the scene's exact velocity field, for the field error (``None``: it has none)
    exact_velocity: VelocityField | None = None


def polar_velocity(
    x: FloatArray,
    y: FloatArray,
    vx: FloatArray,
    vy: FloatArray,
    centre: tuple[float, float] = (0.0, 0.0),
) -> tuple[FloatArray, FloatArray, FloatArray]:
    """``(r, v_r, v_theta)`` of points ``(x, y)`` moving at ``(vx, vy)`` about
    ``centre`` (the inverse of :func:`swirl_velocity`); both components are 0
    at the centre itself."""
    rx = x - centre[0]
    ry = y - centre[1]
    r = np.hypot(rx, ry)
    with np.errstate(invalid="ignore", divide="ignore"):
        v_theta = np.where(r > 0, (rx * vy - ry * vx) / r, 0.0)
        v_r = np.where(r > 0, (rx * vx + ry * vy) / r, 0.0)
    return r, v_r, v_theta


def _polar(
    p: Particles, fluid: IndexArray, frame: Frame
) -> tuple[FloatArray, FloatArray, FloatArray, FloatArray, FloatArray]:
    cx, cy = frame.centre
    r, v_r, v_theta = polar_velocity(p.x[fluid], p.y[fluid], p.vx[fluid], p.vy[fluid], frame.centre)
    return p.x[fluid] - cx, p.y[fluid] - cy, r, v_r, v_theta


def kinetic_energy(p: Particles, fluid: IndexArray | None = None) -> float:
    """``K = sum_fluid m |v|^2 / 2`` (the fluid particles, or those indexed by ``fluid``)."""
    fluid = p.fluid if fluid is None else fluid
    vx, vy = p.vx[fluid], p.vy[fluid]
    return 0.5 * float(np.sum(p.mass[fluid] * (vx * vx + vy * vy)))


def swirl_velocity(
    x: ArrayLike, y: ArrayLike, v_theta: FloatArray, centre: tuple[float, float] = (0.0, 0.0)
) -> tuple[FloatArray, FloatArray]:
    """Cartesian velocity ``(vx, vy)`` of an azimuthal flow ``v_theta(r)`` about
    ``centre``: ``v = v_theta (-y', x') / r`` with ``(x', y') = (x, y) - centre``;
    zero at the centre itself (where the direction is undefined)."""
    rx = np.asarray(x, dtype=np.float64) - centre[0]
    ry = np.asarray(y, dtype=np.float64) - centre[1]
    r = np.hypot(rx, ry)
    with np.errstate(invalid="ignore", divide="ignore"):
        vx = np.where(r > 0, -v_theta * ry / r, 0.0)
        vy = np.where(r > 0, v_theta * rx / r, 0.0)
    return vx, vy


def summary(p: Particles, frame: Frame = Frame(), fluid: IndexArray | None = None) -> dict[str, float]:
    """Scalar diagnostics of the fluid particles (see module docstring)."""
    fluid = p.fluid if fluid is None else fluid
    if fluid.size == 0:
        raise ValueError("fluid must hold at least one particle index, got none")
    m = p.mass[fluid]
    vx, vy = p.vx[fluid], p.vy[fluid]
    speed2 = vx * vx + vy * vy
    k = int(np.argmax(speed2))
    rx, ry, r, v_r, v_theta = _polar(p, fluid, frame)
    rho = p.rho[fluid]
    out = {
        "max_speed": math.sqrt(float(speed2[k])),
        "max_speed_x": float(p.x[fluid[k]]),
        "max_speed_y": float(p.y[fluid[k]]),
        "max_speed_r": float(r[k]),
        "kinetic_energy": kinetic_energy(p, fluid),
        "momentum_x": float(np.sum(m * vx)),
        "momentum_y": float(np.sum(m * vy)),
        "angular_momentum": float(np.sum(m * (rx * vy - ry * vx))),
        "rho_min": float(rho.min()),
        "rho_max": float(rho.max()),
    }
    if frame.rotation_rate is not None:
        re, where = rotation_error(p, frame, fluid)
        out["max_relative_error"] = float(re[where]) if where >= 0 else math.nan
        out["max_relative_error_r"] = float(r[where]) if where >= 0 else math.nan
    return out


def rotation_error(p: Particles, frame: Frame, fluid: IndexArray | None = None) -> tuple[FloatArray, int]:
    """Eq. 23 per fluid particle, ``RE = sqrt(v_r^2 + (v_theta - Omega r)^2) / (Omega r)``;
    returns ``(RE, index of its maximum)``; a particle at the centre, and the
    particles ``frame.rotation_error_excludes`` names, get ``nan`` (excluded)."""
    fluid = p.fluid if fluid is None else fluid
    if frame.rotation_rate is None:
        raise ValueError("rotation_error needs a frame with a rotation_rate (eq. 23's Omega), got None")
    omega = float(frame.rotation_rate)
    _, _, r, v_r, v_theta = _polar(p, fluid, frame)
    scale = np.max(r) if r.size else 1.0
    excluded = r <= _CENTRE_EXCLUSION * scale
    if frame.rotation_error_excludes:
        excluded |= np.isin(fluid, frame.rotation_error_excludes)
    with np.errstate(invalid="ignore", divide="ignore"):
        re = np.sqrt(v_r**2 + (v_theta - omega * r) ** 2) / np.abs(omega * r)
    re[excluded] = np.nan
    if np.all(np.isnan(re)):
        return re, -1
    return re, int(np.nanargmax(re))


def velocity_error(
    p: Particles, frame: Frame, t: float, fluid: IndexArray | None = None
) -> tuple[float, float]:
    """``(relative L2, relative Linf)`` error of the fluid velocity against
    ``frame.exact_velocity`` at time ``t`` (definitions: module docstring),
    over the fluid particles where that field is finite (a scene returns
    ``nan`` where its exact field does not describe the run, e.g. the
    Lamb–Oseen vortex near its walls); ``nan`` if there is none, or the
    exact field is zero on all of them."""
    fluid = p.fluid if fluid is None else fluid
    if frame.exact_velocity is None:
        raise ValueError("velocity_error needs a frame with an exact_velocity field, got None")
    ex, ey = frame.exact_velocity(p.x[fluid], p.y[fluid], float(t))
    inside = np.isfinite(ex) & np.isfinite(ey)  # the field is nan where the scene compares nothing
    if not np.any(inside):
        return math.nan, math.nan
    fluid, ex, ey = fluid[inside], ex[inside], ey[inside]
    dx = p.vx[fluid] - ex
    dy = p.vy[fluid] - ey
    m = p.mass[fluid]
    error2 = dx * dx + dy * dy
    exact2 = ex * ex + ey * ey
    norm2 = float(np.sum(m * exact2))
    top2 = float(np.max(exact2))
    l2 = math.sqrt(float(np.sum(m * error2)) / norm2) if norm2 > 0 else math.nan
    linf = math.sqrt(float(np.max(error2)) / top2) if top2 > 0 else math.nan
    return l2, linf


def radial_profile(
    p: Particles, frame: Frame, fluid: IndexArray | None = None
) -> tuple[FloatArray, FloatArray, IndexArray]:
    """``(bin centres, mean v_theta per bin, count per bin)`` about ``frame.centre``."""
    fluid = p.fluid if fluid is None else fluid
    if frame.profile_edges is None:
        raise ValueError("radial_profile needs a frame with profile_edges (the radial bins), got None")
    edges = frame.profile_edges
    _, _, r, _, v_theta = _polar(p, fluid, frame)
    nbins = edges.size - 1
    which = np.searchsorted(edges, r, side="right") - 1
    inside = (which >= 0) & (which < nbins)
    count = np.bincount(which[inside], minlength=nbins)
    total = np.bincount(which[inside], weights=v_theta[inside], minlength=nbins)
    with np.errstate(invalid="ignore", divide="ignore"):
        mean = np.where(count > 0, total / np.maximum(count, 1), np.nan)
    return 0.5 * (edges[1:] + edges[:-1]), mean, count


def ring_bin_edges(n_rings: int, spacing: float) -> FloatArray:
    """Radial profile bins centred on the rings ``k * spacing`` of a rings
    layout (edges half-way between rings), for :class:`Frame`."""
    return np.concatenate(([0.0], (np.arange(n_rings) + 0.5) * spacing, [(n_rings + 0.5) * spacing]))
