"""The lesson-specific claims of notebooks/shear_wave.py that a test can catch
without running the Taylor–Green runs: the operator the notebook measures is
the package's viscous term on the wave (the continuum Gaussian's closed form,
the long-wave law 1 - <r^2> k^2 / 8), and the exercises' right answers are the
closed forms their worked solutions derive.
"""

from __future__ import annotations

import math
import sys
from typing import Any

import numpy as np
import pytest
from _notebook_cells import NOTEBOOKS, namespace_of

from analytic import taylor_green as exact
from sphref import kernel

NOTEBOOK = NOTEBOOKS / "shear_wave.py"
if str(NOTEBOOKS) not in sys.path:
    sys.path.insert(0, str(NOTEBOOKS))

from teaching import shear_wave as lesson  # noqa: E402


@pytest.fixture(scope="module")
def notebook() -> dict[str, Any]:
    """The notebook's namespace after its operator analysis (no run)."""
    namespace = namespace_of(NOTEBOOK, lambda source: ("", True) if "def run(" in source else (source, False))
    assert "operator_ratio" in namespace and "runs" not in namespace
    return namespace


def test_the_gaussian_operator_is_the_continuum_closed_form(notebook: dict[str, Any]) -> None:
    """At h = 2.5 dx the lattice sum of Morris' term is the continuum's (1 - e^-x) / x, x = |k|^2 h^2 / 4,
    for the box's mode (1e-3: the aliasing at h = 2.5 dx is exp(-pi^2 6.25), the cut's share 1e-4)."""
    h = 2.5 * notebook["DX"]
    x = 2 * notebook["k_box"] ** 2 * h * h / 4
    ratio = notebook["operator_ratio"]("morris", "gaussian", 2.5)
    assert math.isclose(ratio, (1 - math.exp(-x)) / x, rel_tol=1e-3)


@pytest.mark.parametrize("key", list(kernel.KERNELS))
def test_the_long_wave_law_holds_for_every_kernel(notebook: dict[str, Any], key: str) -> None:
    """1 - K / |k|^2 = pi R^2 W(R) + <r^2> |k|^2 / 8 + O(k^4) (R the support radius; W(R) = 0 but
    for the truncated Gaussian): at |k| h = 0.2 the deficit is the law's to 2 % (the next term is
    O((kh)^2) = 4 % of the second times a coefficient below 1/4). The compact kernels at h = 5 dx:
    at 2 dx their lattice sum still departs from their integral by 1e-3, a quarter of the deficit
    (the cubic spline's, whose W'' jumps at q = 1, by 5 % of it up to 4 dx); the Gaussian at 2 dx:
    the lattice points on the cut circle, which change with h / dx, carry its jump there."""
    kh, q = 0.2, (2.0 if key == "gaussian" else 5.0)
    ratio = notebook["operator_ratio"]("morris", key, q, k=kh / (math.sqrt(2) * q * notebook["DX"]))
    smoothing = kernel.get(key)
    radius = smoothing.support_radius(1.0)
    edge = math.pi * radius**2 * float(kernel.value(np.array([radius]), 1.0, smoothing)[0])
    assert (edge > 1e-4) == (key == "gaussian")
    assert math.isclose(1 - ratio, edge + notebook["moments"][key] * kh**2 / 8, rel_tol=0.02)


def test_the_gaussian_second_moment_is_h_squared_less_the_cut() -> None:
    """<r^2> of the Gaussian cut at 3h: (1 - 10 e^-9) / (1 - e^-9) h^2 in closed form (quadrature: 1e-9)."""
    closed = (1 - 10 * math.exp(-9)) / (1 - math.exp(-9))
    assert math.isclose(lesson._moment("gaussian"), closed, rel_tol=1e-9)


def test_the_wendland_coefficient_is_five_seventy_seconds() -> None:
    """The worked answer: <r^2> = 5/9 h^2 for Wendland C2, a = 5/72 (quadrature: 1e-9)."""
    assert math.isclose(lesson.wendland_coefficient.value(), 5 / 72, rel_tol=1e-9)


def test_the_half_time_halves_the_exact_velocity() -> None:
    t = lesson.half_time.value()
    u, _ = exact.velocity(np.array([0.0]), np.array([0.25]), t, nu=0.01)
    assert math.isclose(abs(float(u[0])), 0.5, rel_tol=1e-12)


def test_the_gaussian_ratio_exercise_is_the_notebooks_operator(notebook: dict[str, Any]) -> None:
    """The exercise's continuum ratio at h = 0.08 m is the notebook's lattice operator at h = 2 dx
    (0.5 %: the lattice sum against the integral at h = 2 dx)."""
    assert math.isclose(lesson.SMOOTHING_LENGTH, 2.0 * notebook["DX"], rel_tol=1e-12)
    assert math.isclose(
        lesson.gaussian_ratio.value(), notebook["operator_ratio"]("morris", "gaussian", 2.0), rel_tol=5e-3
    )
