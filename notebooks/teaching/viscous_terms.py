"""Exercises of ``notebooks/viscous_terms.py`` (see :mod:`teaching`).

The lattice answers are for the notebook's default parameters (spacing
0.05 in the unit disc, ``h = 1.33 dx``, the centre particle) and are
computed with the package's own terms (:mod:`sphref.viscosity`).
"""

from __future__ import annotations

import numpy as np
from scipy.optimize import brentq

from sphref import kernel, pairs, viscosity

from . import Exercise

#: The notebook's default parameters (``SPACING``, ``H_OVER_DX``).
SPACING = 0.05
H_OVER_DX = 1.33
#: The regulariser of exercise 2, as a fraction of h^2.
ETA2_OVER_H2 = 0.01


def _lattice():
    """The notebook's lattice disc, the shear field (y^2, 0) and its centre particle."""
    n_half = int(round(1.0 / SPACING))
    grid = np.arange(-n_half, n_half + 1) * SPACING
    gx, gy = (a.ravel() for a in np.meshgrid(grid, grid))
    inside = np.hypot(gx, gy) <= 1.0 + 1e-9
    x, y = gx[inside], gy[inside]
    centre = int(np.argmin(np.hypot(x, y)))
    return x, y, np.column_stack((y * y, 0 * y)), centre


def _centre_value(model: str, **options: float) -> float:
    x, y, shear, centre = _lattice()
    n = x.size
    value = viscosity.acceleration(
        model,
        np.column_stack((x, y)),
        shear,
        np.full(n, SPACING**2),
        np.ones(n),
        1.0,
        H_OVER_DX * SPACING,
        **options,
    )
    return float(value[centre, 0])


def _cleary_fitted_error() -> float:
    """CVT's relative error on (y^2, 0) with Cleary's fitted xi (exact: nu lap v = (2, 0))."""
    return _centre_value("cleary", xi=viscosity.CLEARY_FITTED_XI) / 2.0 - 1.0


def _added_errors() -> float:
    """The mistake: adding the xi change and the lattice error instead of multiplying the factors."""
    return (viscosity.CLEARY_FITTED_XI / 4.0 - 1.0) + (_centre_value("monaghan") / 2.0 - 1.0)


def _regularised_change() -> float:
    """Relative change of Morris' centre value on (y^2, 0) when r^2 becomes r^2 + eta^2 in F_ab's r^2."""
    x, y, shear, centre = _lattice()
    h = H_OVER_DX * SPACING
    r2 = (x - x[centre]) ** 2 + (y - y[centre]) ** 2
    neighbour = (r2 > 0) & (r2 <= kernel.support_radius(h) ** 2)
    weights = kernel.gradient_factor_from_r2(r2[neighbour], h) * (shear[neighbour, 0] - shear[centre, 0])
    regularised = np.sum(weights * r2[neighbour] / (r2[neighbour] + ETA2_OVER_H2 * h * h))
    return float(regularised / weights.sum() - 1.0)


def _diagonal_pair_rate(h_over_dx: float) -> float:
    """v_ab . G_ab of Takeda's term for a diagonal lattice pair, r_ab = (dx, dx), in the shear
    u = (gamma y, 0) (dx = gamma = mu = rho = 1): positive where the pair creates kinetic energy."""
    pair = pairs.from_separations([1.0], [1.0], [1.0], [0.0], [1.0], [1.0], h_over_dx)
    gx, gy = viscosity.make("takeda", 1.0).pair_term(pair)
    return float(pair.vx_ab[0] * gx[0] + pair.vy_ab[0] * gy[0])


def _diagonal_threshold() -> float:
    """The h/dx above which Takeda's diagonal pairs of the shear are anti-dissipative."""
    return float(brentq(_diagonal_pair_rate, 1.0, 2.0, xtol=1e-14))


cleary_xi = Exercise(
    name="cleary_xi",
    expected=_cleary_fitted_error,
    mistake=_added_errors,
    mistake_is="adding the xi change (+24 %) and MCGVT's lattice error instead of multiplying the factors",
    abs_tol=1e-3,
    why=(
        "the table gives MCGVT's error to 0.01 %, which moves the answer by about 1e-4, so 1e-3 "
        "absolute accepts that rounding; adding the two errors instead of multiplying is 1.5e-2 off"
    ),
    solution_text="""
CVT with constant density is MCGVT times xi/4 (its G_ab is proportional to xi), so on the same
lattice its value is (xi/4) (1 + e_MCGVT) times the exact one, and its relative error is
  (4.9633/4) (1 + e_MCGVT) - 1
with e_MCGVT the MCGVT entry of the (y^2, 0) column. The two factors multiply: adding
+24.08 % and e_MCGVT misses their product.
""",
)

eta_regulariser = Exercise(
    name="eta_regulariser",
    expected=_regularised_change,
    mistake=lambda: -ETA2_OVER_H2,
    mistake_is="taking every pair at r = h, so that the change is -eta^2/h^2",
    rel_tol=0.05,
    why=(
        "the first-order estimate the question asks for is 1.2 % off the exact ratio, so 5 % relative "
        "accepts it and two significant figures; taking every pair at r = h is 23 % off"
    ),
    solution_text="""
Each pair's weight F_ab (y_b^2 - y_a^2) is multiplied by r^2/(r^2 + eta^2) ~ 1 - eta^2/r^2, so
  relative change ~ -eta^2 * sum_b w_b / r_b^2 / sum_b w_b,     w_b = F_ab (y_b^2 - y_a^2),
a sum over the centre particle's lattice neighbours (r <= 3h). The weights are largest at
r of order h but the close pairs weigh 1/r^2 more, so the answer is not -eta^2/h^2; the exact
ratio of the two sums (r^2/(r^2+eta^2) instead of its expansion) is the number below.
""",
)

diagonal_pairs = Exercise(
    name="diagonal_pairs",
    expected=_diagonal_threshold,
    mistake=lambda: float(np.sqrt(2.0 * 6.0 / 7.0)),
    mistake_is="the threshold of a pair with v_ab perpendicular to r_ab, r < sqrt(7/6) h, for the diagonal pair",
    rel_tol=1e-3,
    why=(
        "the threshold is a closed-form number, so three decimals suffice and 1e-3 relative accepts "
        "them; the perpendicular-pair threshold applied to the diagonal pair is 7 % off"
    ),
    solution_text="""
For the diagonal pair r_ab = (dx, dx) the shear gives v_ab = gamma dx (1, 0): the angle between
v_ab and r_ab is 45 degrees, cos^2 phi = 1/2. Takeda's pair is anti-dissipative where
  r^2/h^2 < 7 / (6 + 2 cos^2 phi) = 1,
so with r^2 = 2 dx^2 the diagonal pairs create energy once 2 dx^2 < h^2, i.e. h/dx > sqrt(2).
At the paper's h = 1.33 dx they are still dissipative; the axial pairs (0, dx) already are not.
""",
)

EXERCISES = (cleary_xi, eta_regulariser, diagonal_pairs)
