"""Exercises of ``notebooks/spin_down.py`` (see :mod:`teaching`).

Every answer is for the notebook's default run, ``nr = 16`` fluid rings
with the scene's default viscosity, and is computed with the package
(:mod:`analytic.spin_down`, :mod:`sphref.scenes.spin_down`).
"""

from __future__ import annotations

from scipy.special import jn_zeros, jv

from analytic import spin_down as batchelor
from sphref.scenes import spin_down

from . import Exercise

#: The notebook's default ring count (its parameter ``N_RINGS``).
DEFAULT_RINGS = 16


def _wall_radius() -> float:
    return spin_down.wall_radius(spin_down.Params(n_rings=DEFAULT_RINGS))


def _nu() -> float:
    return spin_down.Params().nu


def _first_zero(order: int) -> float:
    return float(jn_zeros(order, 1)[0])


slowest_mode = Exercise(
    name="slowest_mode",
    expected=lambda: batchelor.slowest_decay_rate(radius=_wall_radius(), nu=_nu()),
    mistake=lambda: _first_zero(0) ** 2 * _nu() / _wall_radius() ** 2,
    mistake_is="the first zero of J_0 (2.405, the heat equation's disc mode) instead of J_1's",
    rel_tol=1e-3,
    why=(
        "l_1 to four decimals and R_WALL as printed fix the rate to about 1e-4 relative, so 1e-3 "
        "accepts them; the zero of J_0 instead of J_1 gives a rate 2.5 times too small"
    ),
    solution_text="""
The velocity is azimuthal, so its modes are J_1(k r) (order one: the -v/r^2 term), and the
wall condition v(R_WALL) = 0 puts k R_WALL at a zero of J_1: l_1 = 3.8317. The mode decays like
exp(-nu k^2 t), so the rate is l_1^2 nu / R_WALL^2. (The zero of J_0, 2.405, belongs to a
scalar diffusing in a disc with its edge held at zero, not to a velocity.)
""",
)

first_coefficient = Exercise(
    name="first_coefficient",
    expected=lambda: 2.0 / (_first_zero(1) * float(jv(2, _first_zero(1)))),
    mistake=lambda: 1.0 / (_first_zero(1) * float(jv(2, _first_zero(1)))),
    mistake_is="the orthogonality norm without its factor 1/2",
    rel_tol=1e-3,
    why=(
        "l_1 and J_2(l_1) to four figures fix the ratio to about 1e-4, so 1e-3 accepts them; "
        "a norm without its 1/2 gives half the answer"
    ),
    solution_text="""
Multiply Omega r = sum_n a_n J_1(l_n r/R) by r J_1(l_1 r/R) and integrate over 0..R:
  Omega R^3 J_2(l_1) / l_1 = a_1 R^2 J_2(l_1)^2 / 2,
so a_1 / (Omega R) = 2 / (l_1 J_2(l_1)), with l_1 = 3.8317 and J_2(l_1) = 0.4028.
""",
)

layer_time = Exercise(
    name="layer_time",
    expected=lambda: (_wall_radius() / 4.0) ** 2 / _nu(),
    mistake=lambda: (1.0 / 4.0) ** 2 / _nu(),
    mistake_is="the radius of the fluid (1) instead of the wall radius R_WALL",
    rel_tol=1e-3,
    why=(
        "R_WALL printed to six figures and nu exact fix t to 1e-6, so 1e-3 accepts three "
        "significant figures; the unit radius instead of R_WALL is 6 % off"
    ),
    solution_text="""
sqrt(nu t) = R_WALL / 4 gives t = R_WALL^2 / (16 nu). The no-slip surface, and so the radius
the layer grows from, is R_WALL = R + dr/2, not the last fluid ring's R = 1. The answer is of
the order of the comparison time 1.14 s: by then the layer is no longer thin, which is why the
whole profile, not just the wall region, tests the viscous term.
""",
)

EXERCISES = (slowest_mode, first_coefficient, layer_time)
