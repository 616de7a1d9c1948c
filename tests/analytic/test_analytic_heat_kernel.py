"""Appendix A route (heat kernel + Biot--Savart) against the Lamb--Oseen closed form."""

import math

import numpy as np
import pytest

from analytic import heat_kernel as hk
from analytic import lamb_oseen as lo

NU = 0.1
TIMES = (0.0, 1.0, 10.0)


def _grid(h=0.1, half=16.0):
    # Half-width 16 > 6.1 s(10) = 13.6: the Gaussian at t = 10 is < 1e-16 at the edge.
    x = np.arange(-half, half + 0.5 * h, h)
    return x, x.copy()


@pytest.mark.parametrize("t", TIMES)
def test_max_speed_matches_closed_form(t):
    # Put the vortex centre at (-r*, 0) so that the grid node (0, 0) sits exactly
    # at the radius of maximum speed: the grid maximum is then the true maximum.
    speed, radius = lo.max_speed(t, nu=NU)
    x, y = _grid()
    X, Y = np.meshgrid(x, y)
    R = np.hypot(X + radius, Y)
    omega, u, v = hk.evolve(lo.vorticity(R, 0.0, nu=NU), x, y, t, nu=NU)
    # Brief's aim: 1e-6.  The route is spectrally exact for this well-resolved
    # Gaussian (no singular quadrature), so round-off (~1e-14 measured) is all
    # that remains; 1e-12 leaves margin for other FFT libraries.
    assert np.max(np.hypot(u, v)) == pytest.approx(speed, rel=1e-12)


def test_fields_match_closed_form_pointwise_at_several_times():
    x, y = _grid(h=0.2)
    X, Y = np.meshgrid(x, y)
    R = np.hypot(X, Y)
    omega, u, v = hk.evolve(lo.vorticity(R, 0.0, nu=NU), x, y, np.array(TIMES), nu=NU)
    assert omega.shape == (3,) + R.shape
    for i, t in enumerate(TIMES):
        scale = float(lo.max_speed(t, nu=NU)[0])
        exact_v = lo.tangential_velocity(R, t, nu=NU)
        # Same round-off argument as above (measured ~4e-16 relative to the max speed).
        assert np.max(np.abs(np.hypot(u[i], v[i]) - exact_v)) < 1e-12 * scale
        # Direction: counter-clockwise for q > 0, u . r = 0.
        assert np.max(np.abs(u[i] * X + v[i] * Y)) < 1e-12 * scale * R.max()
        np.testing.assert_allclose(omega[i], lo.vorticity(R, t, nu=NU), rtol=0, atol=1e-13)


def test_circulation_is_conserved():
    x, y = _grid(h=0.2)
    X, Y = np.meshgrid(x, y)
    # A non-axisymmetric initial field: an elliptical Gaussian patch.
    w0 = np.exp(-((X - 1.0) ** 2 / 2.0 + Y**2 / 0.5))
    gamma0 = hk.circulation(w0, x, y)
    omega = hk.diffuse(w0, x, y, np.array([0.5, 2.0, 8.0]), nu=NU)
    # The heat multiplier is exactly 1 at k = 0: conserved to round-off
    # (~1e-15 relative; the tails leaving the grid are < 1e-16 at t = 8).
    np.testing.assert_allclose(hk.circulation(omega, x, y), gamma0, rtol=1e-12)
    # Continuum value of the ellipse's circulation: pi sqrt(2 * 0.5) = pi;
    # the trapezoidal sum of a smooth compact Gaussian is spectrally accurate.
    assert gamma0 == pytest.approx(math.pi, rel=1e-12)


def test_two_vortices_diffuse_as_the_sum_of_the_two():
    # Linear diffusion: the pair's field equals the sum of the two Lamb-Oseen
    # closed forms, each centred on its own vortex (here q = 0.5 and q = -0.3).
    x, y = _grid(h=0.2)
    X, Y = np.meshgrid(x, y)
    R1 = np.hypot(X - 2.5, Y)
    R2 = np.hypot(X + 2.5, Y - 1.0)
    w0 = lo.vorticity(R1, 0, q=0.5, nu=NU) + lo.vorticity(R2, 0, q=-0.3, r0=0.8, nu=NU)
    for t in (1.0, 5.0):
        omega, u, v = hk.evolve(w0, x, y, t, nu=NU)
        v1 = lo.tangential_velocity(R1, t, q=0.5, nu=NU)
        v2 = lo.tangential_velocity(R2, t, q=-0.3, r0=0.8, nu=NU)
        with np.errstate(invalid="ignore", divide="ignore"):
            u_exact = np.nan_to_num(-v1 * Y / R1) + np.nan_to_num(-v2 * (Y - 1.0) / R2)
            v_exact = np.nan_to_num(v1 * (X - 2.5) / R1) + np.nan_to_num(v2 * (X + 2.5) / R2)
        w_exact = lo.vorticity(R1, t, q=0.5, nu=NU) + lo.vorticity(R2, t, q=-0.3, r0=0.8, nu=NU)
        # Round-off level agreement, as for the single vortex.
        np.testing.assert_allclose(omega, w_exact, rtol=0, atol=1e-13)
        np.testing.assert_allclose(u, u_exact, rtol=0, atol=1e-12)
        np.testing.assert_allclose(v, v_exact, rtol=0, atol=1e-12)


def test_biot_savart_of_a_given_field_matches_closed_form():
    x, y = _grid(h=0.2)
    X, Y = np.meshgrid(x, y)
    R = np.hypot(X, Y)
    u, v = hk.biot_savart(lo.vorticity(R, 3.0, nu=NU), x, y)
    np.testing.assert_allclose(np.hypot(u, v), lo.tangential_velocity(R, 3.0, nu=NU), rtol=0, atol=1e-12)


@pytest.mark.parametrize(
    "call, name",
    [
        (lambda x, w: hk.evolve(w, x, x, 1.0, nu=-0.1), "nu"),
        (lambda x, w: hk.evolve(w, x, x, -1.0, nu=0.1), "t"),
        (lambda x, w: hk.evolve(w, x, x, math.nan, nu=0.1), "t"),
        (lambda x, w: hk.evolve(w[:-1], x, x, 1.0, nu=0.1), "omega0"),
        (lambda x, w: hk.evolve(w, x[::-1], x, 1.0, nu=0.1), "x"),
        (lambda x, w: hk.evolve(w * math.inf, x, x, 1.0, nu=0.1), "omega0"),
    ],
)
def test_nonsense_inputs_raise(call, name):
    x = np.linspace(-3, 3, 16)
    w = np.ones((16, 16))
    with pytest.raises(ValueError, match=rf"^{name} must"):
        call(x, w)
