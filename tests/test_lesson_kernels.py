"""The lesson-specific claims of notebooks/kernels.py that a test can catch
without its runs: the second derivative it draws is the kernel's own (W'' from
F and H against a finite difference of W), the Wendland C2 normalisation it
derives, the transforms' value at k = 0, and the exercises' right answers
against their worked closed forms.
"""

from __future__ import annotations

import math
import sys
from typing import Any

import numpy as np
import pytest
from _notebook_cells import NOTEBOOKS, namespace_of

from sphref import kernel

NOTEBOOK = NOTEBOOKS / "kernels.py"
if str(NOTEBOOKS) not in sys.path:
    sys.path.insert(0, str(NOTEBOOKS))

from teaching import kernels as lesson  # noqa: E402


@pytest.fixture(scope="module")
def notebook() -> dict[str, Any]:
    """The notebook's namespace after its first section (the kernels; no transform, no run)."""

    def code(source: str) -> tuple[str, bool]:
        if "def transform(" in source:
            return source.split("kh = np.linspace")[0], True  # the transform's functions, not its figure
        return source, False

    namespace = namespace_of(NOTEBOOK, code)
    assert "radial" in namespace and "runs" not in namespace and "spectra" not in namespace
    return namespace


@pytest.mark.parametrize("key", list(kernel.KERNELS))
def test_the_second_derivative_is_the_kernels(notebook: dict[str, Any], key: str) -> None:
    """W'' = F + H r^2 against a central difference of W (step 1e-4 h: error 1e-8 relative to W''s
    scale, 1e-6 allowed) at points away from the splines' knots and the support's edge."""
    r = np.array([0.3, 0.8, 1.3, 1.7])
    step = 1e-4
    w = lambda x: notebook["radial"](key, x)[0]  # noqa: E731
    difference = (w(r + step) - 2 * w(r) + w(r - step)) / step**2
    assert np.allclose(notebook["radial"](key, r)[2], difference, atol=1e-6)


def test_the_wendland_normalisation_derived_is_the_codes() -> None:
    """sigma = 1 / (2 pi 2/7) = 7 / (4 pi), the notebook's Beta-integral derivation."""
    assert math.isclose(
        1 / (2 * math.pi * 4 * (4 / 105 + 1 / 30)), kernel.WendlandC2().normalisation_2d, rel_tol=1e-14
    )


@pytest.mark.parametrize("key", list(kernel.KERNELS))
def test_the_transform_at_zero_is_the_integral(notebook: dict[str, Any], key: str) -> None:
    assert math.isclose(notebook["transform"](key, 0.0), 1.0, rel_tol=1e-9)


def test_the_cubic_inflection_is_two_thirds() -> None:
    assert math.isclose(lesson.cubic_inflection.value(), 2 / 3, rel_tol=1e-10)


def test_the_wendland_inflection_is_a_half() -> None:
    """f'' = -5 t^2 (1 - 2q) for Wendland C2 (t = 1 - q/2): zero at q = 1/2, the notebook's flagged runs."""
    assert math.isclose(lesson._inflection("wendland-c2"), 0.5, rel_tol=1e-10)


def test_the_equal_smoothing_ratio_is_the_closed_form() -> None:
    gaussian = (1 - 10 * math.exp(-9)) / (1 - math.exp(-9))
    assert math.isclose(lesson.equal_smoothing_pairs.value(), 4 / 9 * gaussian / (5 / 9), rel_tol=1e-9)


def test_the_cubic_transform_changes_sign_there() -> None:
    """The transform on either side of the answer (1e-3 in kh) has opposite signs, positive below."""
    zero = lesson.cubic_transform_zero.value()
    assert lesson._transform(zero - 1e-3) > 0 > lesson._transform(zero + 1e-3)
    assert all(lesson._transform(k) > 0 for k in np.linspace(0.1, zero - 0.05, 30))
