"""Exercises of ``notebooks/conservation.py``.

They are set for the notebook's default run: a free disc of radius
``RADIUS`` = 1 m, ``N_RINGS`` = 10 rings, ``NU`` = 0.1 m^2/s, Omega = 1/s,
h = 1.33 dr (``sphref.scenes.rigid_rotation.H_OVER_DR``).
"""

from __future__ import annotations

import math

import numpy as np
from scipy import integrate

from sphref import kernel, layouts, viscosity
from sphref.scenes import rigid_rotation

from . import Exercise

RADIUS = 1.0  # m, the disc of the rigid-rotation scene
N_RINGS = 10
NU = 0.1  # m^2/s
_CUT = 3.0  # kernel support in units of h


def _radial(function, upper: float = _CUT) -> float:
    value, _ = integrate.quad(function, 0.0, upper, epsabs=0.0, epsrel=1e-13, limit=200)
    return float(value)


def _f(s: float) -> float:
    return float(kernel.gradient_factor_from_r2(np.array(s * s), 1.0))


def _hf(s: float) -> float:
    return float(kernel.hessian_factor_from_r2(np.array(s * s), 1.0))


def continuum_spin_down_rate() -> float:
    """d ln L/dt of Morris' term for a rigid rotation if every particle had a full
    support, the sums replaced by integrals of sphref.kernel (1/s):
    dL/dt = nu Omega M int F r^2 dA and L = M R^2 Omega / 2."""
    moment = _radial(lambda s: 2.0 * math.pi * s * _f(s) * s * s)  # int F r^2 dA, h = 1 (it is h-free)
    return 2.0 * NU * moment / RADIUS**2


def initial_energy_over_momentum_rate() -> float:
    """(d ln K/dt) / (d ln L/dt) of Morris' term at t = 0 on the default disc."""
    disc = layouts.rings(N_RINGS, RADIUS / N_RINGS)
    positions = np.column_stack((disc.x, disc.y))
    velocities = np.column_stack((-disc.y, disc.x))  # Omega = 1
    h = rigid_rotation.H_OVER_DR * RADIUS / N_RINGS
    pi = viscosity.acceleration("morris", positions, velocities, disc.area, np.ones(disc.n_particles), NU, h)
    d_l = np.sum(disc.area * (disc.x * pi[:, 1] - disc.y * pi[:, 0]))
    d_k = np.sum(disc.area * np.sum(velocities * pi, axis=1))
    l_0 = np.sum(disc.area * (disc.x**2 + disc.y**2))
    k_0 = 0.5 * np.sum(disc.area * np.sum(velocities**2, axis=1))
    return float((d_k / k_0) / (d_l / l_0))


def edge_ratio() -> float:
    """Takeda's over Morris' viscous acceleration of a rigid rotation at a particle on the
    straight free surface of a half-plane (continuum, sphref.kernel's F and H, h = 1).

    For v_ab = A r_ab (A antisymmetric) Morris is 2 nu A sum_b V_b F r_ab and Takeda
    -nu A sum_b V_b (H r^2 + 7F/3) r_ab; each sum is minus its integral over the missing
    half, int_{s_y>0} phi(s) s_y dA = 2 int_0^3 phi(s) s^2 ds."""
    missing_f = 2.0 * _radial(lambda s: _f(s) * s * s)
    missing_h = 2.0 * _radial(lambda s: _hf(s) * s**4)
    morris = -2.0 * missing_f
    takeda = missing_h + 7.0 * missing_f / 3.0
    return takeda / morris


spin_down_rate = Exercise(
    name="spin_down_rate",
    expected=continuum_spin_down_rate,
    mistake=lambda: -2.0 * NU / RADIUS**2,
    mistake_is="L = M R^2 Omega, the 1/2 of a disc's moment of inertia forgotten",
    solution_text=r"""
Each unordered pair exerts the torque $2\mu F_{ab}\Omega r_{ab}^2 m_a m_b/\rho^2$; summed over
ordered pairs with the $\tfrac12$: $dL/dt = \mu\Omega \sum_a m_a \sum_b V_b F_{ab} r_{ab}^2/\rho$.
With a full support, $\sum_b V_b F_{ab} r_{ab}^2 = -\mathrm{tr}\,\mathsf M_1 = -2$ (up to the cut's
$1.1\times10^{-3}$), so $dL/dt = -2\nu\Omega M$. With $L = \tfrac12 M R^2\Omega$:
$d\ln L/dt = -4\nu/R^2 = -0.4$ /s for $\nu = 0.1$ m$^2$/s, $R = 1$ m. The run brakes less,
because the particles near the free edge have part of their support empty.
""",
    why=(
        "the cut changes the estimate by 1.1e-3 relative; the typical slips are factors of two "
        "(the 1/2 of the pair sum, the 1/2 of the moment of inertia): 1 % relative"
    ),
    rel_tol=1e-2,
)

energy_over_momentum = Exercise(
    name="energy_over_momentum",
    expected=initial_energy_over_momentum_rate,
    mistake=lambda: 1.0,
    mistake_is="K and L taken to decay at the same relative rate",
    solution_text=r"""
At $t = 0$ every particle moves rigidly, $\mathbf v_a = \Omega\,\hat z\times\mathbf r_a$, so
$\mathbf v_a\cdot\Pi_a = \Omega\,(\mathbf r_a\times\Pi_a)_z$ particle by particle: $dK/dt = \Omega\, dL/dt$
(the viscous part; the pressure is zero at the start density). With $K = L\Omega/2$,
$d\ln K/dt = \Omega\,(dL/dt)/(L\Omega/2) = 2\, d\ln L/dt$: the ratio is exactly 2, on any layout.
""",
    why=(
        "an identity at t = 0: the two sums agree to the round-off of ~1e4 pair terms (1e-13), "
        "so 1e-9 relative"
    ),
    rel_tol=1e-9,
)

edge_takeda_over_morris = Exercise(
    name="edge_takeda_over_morris",
    expected=edge_ratio,
    mistake=lambda: 1.0,
    mistake_is="the two terms taken to agree at the edge because both tend to nu lap v in the bulk",
    solution_text=r"""
For $\mathbf v_{ab} = \mathsf A\mathbf r_{ab}$ ($\mathsf A$ antisymmetric, $\mathbf r\cdot\mathsf A\mathbf r = 0$):
Morris $= 2\nu\mathsf A\sum_b V_b F\,\mathbf r_{ab}$; Takeda, with $\nabla^2 W = H r^2 + 2F$ and
$(\nabla\nabla W)\mathsf A\mathbf r = F\mathsf A\mathbf r$, is $-\nu\mathsf A\sum_b V_b (H r^2 + 7F/3)\,\mathbf r_{ab}$.
Each sum is minus the integral over the missing half ($s_y > 0$). With $W = e^{-s^2/h^2}/(\pi h^2)$:
$\int W s_y\,dA = h/(2\sqrt\pi)$, $\int W s^2 s_y\,dA = 3h^3/(4\sqrt\pi)$. Morris:
$(4\nu/h^2)\cdot h/(2\sqrt\pi) = 2\nu/(\sqrt\pi h)$; Takeda: $\nu[(4/h^4)\,3h^3/(4\sqrt\pi) - (14/3h^2)\,h/(2\sqrt\pi)]
= (2/3)\,\nu/(\sqrt\pi h)$, in the same direction. The ratio is $1/3$ (the cut at $3h$ lowers it by 1.1 %).
At depth $d$ it is $1/3 + d^2/h^2$: Takeda brakes less at the surface but over a deeper layer, and in
total $5/6$ as much as Morris.
""",
    why=(
        "the cut at 3h lowers the ratio by 1.1 % (Takeda's is a difference of two larger moments), "
        "so 2 % relative accepts the Gaussian's closed form and rejects 5/6 or 1"
    ),
    rel_tol=0.02,
)

EXERCISES = (spin_down_rate, energy_over_momentum, edge_takeda_over_morris)
