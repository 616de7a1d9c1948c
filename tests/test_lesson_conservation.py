"""The lesson-specific claims of notebooks/conservation.py that a test can catch:
the identity its edge section rests on (Morris' term of a linear velocity is
2 nu A sum_b V_b grad_a W_ab, MCGVT's is zero), on a disordered cloud where
nothing cancels by symmetry, and the exercises' right answers against the
closed forms of their worked solutions.
"""

from __future__ import annotations

import math
import sys
from pathlib import Path

import numpy as np

from sphref import kernel, neighbours, viscosity

NOTEBOOKS = Path(__file__).resolve().parents[1] / "notebooks"
if str(NOTEBOOKS) not in sys.path:
    sys.path.insert(0, str(NOTEBOOKS))

from teaching import conservation as lesson  # noqa: E402


def _cloud(seed: int = 3, n: int = 400) -> tuple[np.ndarray, np.ndarray, np.ndarray, float]:
    rng = np.random.default_rng(seed)
    x, y = rng.uniform(-1.0, 1.0, size=(2, n))
    area = rng.uniform(0.5, 1.5, size=n) * 4.0 / n
    return x, y, area, 0.15


def _gradient_sum(x: np.ndarray, y: np.ndarray, area: np.ndarray, h: float) -> np.ndarray:
    i, j = neighbours.pairs_within(x, y, kernel.support_radius(h), half=False)
    rx, ry = x[i] - x[j], y[i] - y[j]
    weight = area[j] * kernel.gradient_factor_from_r2(rx * rx + ry * ry, h)
    n = x.size
    return np.column_stack(
        (np.bincount(i, weights=weight * rx, minlength=n), np.bincount(i, weights=weight * ry, minlength=n))
    )


def test_morris_of_a_rigid_rotation_is_two_nu_times_the_turned_gradient_of_a_constant() -> None:
    x, y, area, h = _cloud()
    nu, omega = 0.1, 1.7
    velocity = omega * np.column_stack((-y, x))
    pi = viscosity.acceleration("morris", np.column_stack((x, y)), velocity, area, np.ones(x.size), nu, h)
    g = _gradient_sum(x, y, area, h)
    turned = omega * np.column_stack((-g[:, 1], g[:, 0]))  # A G, A = Omega [[0, -1], [1, 0]]
    scale = np.abs(pi).max()
    assert scale > 0.1 * nu * omega / h, "the cloud's edge and disorder give an O(nu Omega / h) term"
    assert np.allclose(pi, 2.0 * nu * turned, rtol=0.0, atol=1e-12 * scale)


def test_mcgvt_of_a_rigid_rotation_is_zero_on_a_disordered_cloud() -> None:
    x, y, area, h = _cloud()
    velocity = np.column_stack((-y, x))
    pi = viscosity.acceleration("monaghan", np.column_stack((x, y)), velocity, area, np.ones(x.size), 0.1, h)
    assert np.abs(pi).max() < 1e-13


def test_the_exercises_are_the_closed_forms_of_their_solutions() -> None:
    e9 = math.exp(-9.0)
    c = (1 - 10 * e9) / (1 - e9)  # the cut kernel's <r^2>/h^2
    assert math.isclose(lesson.spin_down_rate.value(), -4 * c * lesson.NU / lesson.RADIUS**2, rel_tol=1e-9)
    assert math.isclose(lesson.energy_over_momentum.value(), 2.0, rel_tol=1e-12)
    assert math.isclose(lesson.edge_takeda_over_morris.value(), 1.0 / 3.0, rel_tol=0.02)


def test_the_derived_answers_pass_and_the_other_meaningful_numbers_fail() -> None:
    assert lesson.spin_down_rate.is_right(-4 * lesson.NU / lesson.RADIUS**2)
    assert lesson.energy_over_momentum.is_right(2.0)
    assert lesson.edge_takeda_over_morris.is_right(1.0 / 3.0)
    # the spin-down pair sum counted twice; Takeda's total braking relative to Morris' (5/6)
    assert not lesson.spin_down_rate.is_right(-8 * lesson.NU / lesson.RADIUS**2)
    assert not lesson.edge_takeda_over_morris.is_right(5.0 / 6.0)
