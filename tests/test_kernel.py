"""The truncated Gaussian kernel (docs/equations.md#kernel): normalisation,
support, the radial factors F and H, and the derivatives built from them.

Derivatives are checked against central finite differences of the next lower
derivative. A central difference of step ``e`` of a function ``f`` has
truncation error at most ``(e^2 / 6) max|f'''|`` and rounding error about
``eps max|f| / e``; the tolerances below are that bound (times a safety factor
of 4) with the maxima of the Gaussian's derivatives written out. With
``g(t) = exp(-t^2)``: ``max|g'''| = 3.904`` (at ``t ≈ 0.52``) and
``max|g''''| = 12`` (at ``t = 0``), so each partial derivative of order ``k``
of ``W`` is bounded by ``W(0) M_k / h^k`` (the kernel factorises into
``g(x/h) g(y/h)`` and ``|g|, |g'|, |g''| <= 2``).
"""

from __future__ import annotations

import math

import numpy as np
import pytest
from scipy import integrate

from sphref import kernel

EPS = np.finfo(np.float64).eps
#: max |g^(k)(t)| for g = exp(-t^2), k = 0..4 (g'' max is 2 at 0; g' max sqrt(2/e))
G_MAX = (1.0, math.sqrt(2.0 / math.e), 2.0, 3.904, 12.0)
SAFETY = 4.0
H_VALUES = (0.013, 0.5, 1.0, 1.33, 7.9)


def points_inside(h: float, n: int = 200, seed: int = 1) -> tuple[np.ndarray, np.ndarray]:
    """Random points with ``r < 2.9 h`` (finite differences must not cross the cut)."""
    rng = np.random.default_rng(seed)
    r = 2.9 * h * np.sqrt(rng.random(n))
    angle = 2 * np.pi * rng.random(n)
    return r * np.cos(angle), r * np.sin(angle)


def derivative_bound(order: int, h: float) -> float:
    """Bound on every partial derivative of ``W`` of total ``order`` (<= 4):
    ``W(0) max_{p+q=order} G_MAX[p] G_MAX[q] / h^order``."""
    best = max(G_MAX[p] * G_MAX[order - p] for p in range(order + 1) if p < 5 and order - p < 5)
    return kernel.normalisation(h) * best / h**order


def central_difference_tolerance(order: int, h: float, step: float) -> float:
    """Bound on ``|central FD of f - df|`` for ``f`` a kernel derivative of
    order ``order - 1``, whose third derivative has order ``order + 2``
    (times the safety factor)."""
    truncation = step * step / 6.0 * derivative_bound(order + 2, h)
    rounding = 4.0 * EPS * derivative_bound(order - 1, h) / step
    return SAFETY * (truncation + rounding)


@pytest.mark.parametrize("h", H_VALUES)
def test_integral_over_support_is_one(h):
    # 2D integral of a radial function: int_0^3h 2 pi r W(r) dr
    total, error = integrate.quad(
        lambda r: 2.0 * math.pi * r * float(kernel.value(r, h)),
        0.0,
        kernel.support_radius(h),
        epsabs=1e-15,
        epsrel=1e-14,
        limit=200,
    )
    assert error < 1e-13
    assert abs(total - 1.0) <= 1e-12


@pytest.mark.parametrize("h", H_VALUES)
def test_peak_value_is_the_stated_normalisation(h):
    expected = 1.0 / (math.pi * h * h * (1.0 - math.exp(-9.0)))
    assert float(kernel.value(0.0, h)) == pytest.approx(expected, rel=4 * EPS)
    assert kernel.normalisation(h) == pytest.approx(expected, rel=4 * EPS)


@pytest.mark.parametrize("h", H_VALUES)
def test_zero_beyond_three_h_and_positive_on_the_cut(h):
    radius = kernel.support_radius(h)
    assert radius == 3.0 * h
    outside = radius * np.array([1.0 + 4 * EPS, 1.001, 1.5, 10.0])
    assert np.all(kernel.value(outside, h) == 0.0)
    assert np.all(kernel.laplacian(outside, h) == 0.0)
    gx, gy = kernel.gradient(outside / math.sqrt(2), outside / math.sqrt(2), h)
    assert np.all(gx == 0.0) and np.all(gy == 0.0)
    hxx, hxy, hyy = kernel.hessian(outside, np.zeros_like(outside), h)
    assert np.all(hxx == 0.0) and np.all(hxy == 0.0) and np.all(hyy == 0.0)
    # the support is closed: r = 3h itself is inside (W = W(0) e^-9 there)
    on_cut = float(kernel.value(radius, h))
    assert on_cut == pytest.approx(kernel.normalisation(h) * math.exp(-9.0), rel=1e-13)
    assert float(kernel.value_from_r2(radius * radius, h)) == on_cut


def test_value_from_r2_matches_value():
    r = np.linspace(0.0, 3.5, 1001)
    assert np.array_equal(kernel.value(r, 1.0), kernel.value_from_r2(r * r, 1.0))


@pytest.mark.parametrize("h", H_VALUES)
def test_gradient_against_finite_differences(h):
    x, y = points_inside(h)
    step = 1e-4 * h
    fd_x = (kernel.value(np.hypot(x + step, y), h) - kernel.value(np.hypot(x - step, y), h)) / (2 * step)
    fd_y = (kernel.value(np.hypot(x, y + step), h) - kernel.value(np.hypot(x, y - step), h)) / (2 * step)
    gx, gy = kernel.gradient(x, y, h)
    tolerance = central_difference_tolerance(1, h, step)
    assert np.max(np.abs(gx - fd_x)) <= tolerance
    assert np.max(np.abs(gy - fd_y)) <= tolerance
    # the tolerance is far below the size of the gradient, so the test has teeth
    assert tolerance < 1e-6 * np.max(np.abs(gx))


@pytest.mark.parametrize("h", H_VALUES)
def test_hessian_against_finite_differences_of_the_gradient(h):
    x, y = points_inside(h, seed=2)
    step = 1e-4 * h
    gxp, gyp = kernel.gradient(x + step, y, h)
    gxm, gym = kernel.gradient(x - step, y, h)
    d_dx_gx, d_dx_gy = (gxp - gxm) / (2 * step), (gyp - gym) / (2 * step)
    gxp, gyp = kernel.gradient(x, y + step, h)
    gxm, gym = kernel.gradient(x, y - step, h)
    d_dy_gx, d_dy_gy = (gxp - gxm) / (2 * step), (gyp - gym) / (2 * step)
    hxx, hxy, hyy = kernel.hessian(x, y, h)
    tolerance = central_difference_tolerance(2, h, step)
    assert np.max(np.abs(hxx - d_dx_gx)) <= tolerance
    assert np.max(np.abs(hyy - d_dy_gy)) <= tolerance
    assert np.max(np.abs(hxy - d_dx_gy)) <= tolerance
    assert np.max(np.abs(hxy - d_dy_gx)) <= tolerance
    assert tolerance < 1e-6 * np.max(np.abs(hxx))


@pytest.mark.parametrize("h", H_VALUES)
def test_laplacian_against_five_point_stencil(h):
    # (f(x+e)+f(x-e)+f(y+e)+f(y-e)-4f)/e^2 = lap f + (e^2/12)(f_xxxx + f_yyyy) + ...
    # rounding: 8 eps max|f| / e^2
    x, y = points_inside(h, seed=3)
    step = 1e-3 * h
    value = lambda px, py: kernel.value(np.hypot(px, py), h)  # noqa: E731
    stencil = (
        value(x + step, y) + value(x - step, y) + value(x, y + step) + value(x, y - step) - 4 * value(x, y)
    ) / (step * step)
    tolerance = SAFETY * (
        2 * step * step / 12.0 * derivative_bound(4, h) + 8 * EPS * derivative_bound(0, h) / step**2
    )
    r = np.hypot(x, y)
    lap = kernel.laplacian(r, h)
    assert np.max(np.abs(lap - stencil)) <= tolerance
    assert tolerance < 1e-4 * np.max(np.abs(lap))


@pytest.mark.parametrize("h", H_VALUES)
def test_laplacian_is_trace_of_hessian(h):
    x, y = points_inside(h, seed=4)
    hxx, _, hyy = kernel.hessian(x, y, h)
    lap = kernel.laplacian(np.hypot(x, y), h)
    scale = 4.0 * kernel.normalisation(h) / h**2
    assert np.max(np.abs(lap - (hxx + hyy))) <= 16 * EPS * scale


@pytest.mark.parametrize("h", H_VALUES)
def test_radial_factors_are_the_gaussian_closed_forms(h):
    """``F = -(2/h^2) W`` and ``H = (4/h^4) W`` (each one rounding of the
    product), zero outside the support; ``grad``, ``hess`` and ``lap`` are
    built from them (their finite-difference tests above check the factors)."""
    r = np.linspace(0.0, 3.5 * h, 701)
    r2 = r * r
    w = kernel.value_from_r2(r2, h)
    f = kernel.gradient_factor_from_r2(r2, h)
    hf = kernel.hessian_factor_from_r2(r2, h)
    np.testing.assert_allclose(f, -(2.0 / h**2) * w, rtol=4 * EPS, atol=0)
    np.testing.assert_allclose(hf, (4.0 / h**4) * w, rtol=4 * EPS, atol=0)
    outside = r2 > kernel.support_radius(h) ** 2
    assert outside.any() and np.all(f[outside] == 0.0) and np.all(hf[outside] == 0.0)
    # lap W = H r^2 + 2F = (4 r^2/h^4 - 4/h^2) W: few roundings on terms of size (4 r^2/h^4 + 4/h^2) W
    closed = (4.0 * r2 / h**4 - 4.0 / h**2) * w
    scale = (4.0 * r2 / h**4 + 4.0 / h**2) * w
    assert np.all(np.abs(kernel.laplacian(r, h) - closed) <= 8 * EPS * scale)


#: the series exponential's worst error over the support, measured on the
#: grid below as 14 units in the last place (2^-52 relative); the bound keeps
#: a factor of 2 for other compilers' operation orders
SERIES_EXP_ULPS = 32


def test_the_series_exponential_is_within_a_few_ulp_of_numpys_over_the_whole_support():
    """:func:`sphref.kernel.series_exp`, the kernel's compiled evaluation of
    ``exp``, against ``numpy.exp`` on every exponent the kernel meets
    (``-(r/h)^2`` for ``0 <= r <= 3.2 h``, the support and the skin), evaluated
    by NumPy here and compiled in ``tests/test_numba_backend.py``."""
    x = np.linspace(-(3.2**2), 0.0, 200_001)
    assert np.max(np.abs(kernel.series_exp(x) / np.exp(x) - 1.0)) <= SERIES_EXP_ULPS * EPS
    # and past the skin, down to the clamp: finite and positive (multiplied by 0 there)
    beyond = np.linspace(kernel.EXPONENT_FLOOR, -(3.2**2), 1001)
    assert np.all(np.isfinite(kernel.series_exp(beyond))) and np.all(kernel.series_exp(beyond) > 0)


def test_the_kernel_factors_are_the_same_functions_on_arrays_and_on_one_value():
    """Each formula serves arrays and single floats (a compiled loop calls it
    on one pair): the same bits either way."""
    h = 0.37
    r2 = np.random.default_rng(4).uniform(0.0, (3.2 * h) ** 2, 500)
    w = kernel.value_from_r2(r2, h)
    f = kernel.gradient_factor(r2, w, h)
    hf = kernel.hessian_factor(r2, w, h)
    for k in range(r2.size):
        one = float(r2[k])
        assert float(kernel.value_from_r2(one, h)) == w[k]
        assert kernel.gradient_factor(one, float(w[k]), h) == f[k]
        assert kernel.hessian_factor(one, float(w[k]), h) == hf[k]
    assert np.array_equal(kernel.gradient_factor_from_r2(r2, h), f)
    assert np.array_equal(kernel.hessian_factor_from_r2(r2, h, w=w), hf)
