"""Lamb--Oseen closed forms: constants, consistency between v_theta and omega, input checks."""

import math

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st
from scipy import integrate, optimize

from analytic import lamb_oseen as lo


def test_max_speed_constants_match_direct_maximisation():
    # Maximise f(x) = (1 - exp(-x^2))/x numerically; bounded Brent with xatol 1e-12
    # locates x* to ~1e-8 (flat maximum: error ~ sqrt(eps)), f to ~1e-16.
    res = optimize.minimize_scalar(
        lambda x: math.expm1(-x * x) / x,  # -f(x)
        bounds=(0.5, 2.0),
        method="bounded",
        options={"xatol": 1e-12},
    )
    assert lo.RADIUS_OF_MAX_SPEED == pytest.approx(res.x, abs=1e-7)
    assert lo.MAX_SPEED_FACTOR == pytest.approx(-res.fun, rel=1e-13)
    # And the rounded values quoted in docs/reference-solutions.md.
    assert round(lo.RADIUS_OF_MAX_SPEED, 6) == 1.120906
    assert round(lo.MAX_SPEED_FACTOR, 5) == 0.63817
    # x* satisfies the stationarity condition (1 + 2x^2) exp(-x^2) = 1 to round-off.
    x = lo.RADIUS_OF_MAX_SPEED
    assert (1 + 2 * x * x) * math.exp(-x * x) == pytest.approx(1.0, abs=1e-15)


def test_radius_of_max_speed_is_the_lambert_w_root_to_one_ulp():
    # x*^2 = u solves exp(u) = 1 + 2u, u = -W_{-1}(-exp(-1/2)/2) - 1/2; the
    # module finds it by Newton's method (no SciPy at import). The double
    # nearest the root is 1.1209064227785341 (50-digit Newton in decimal); the
    # two computations may round to neighbouring doubles, never further apart.
    from scipy.special import lambertw

    u = -2.0 * lambertw(-0.5 * math.exp(-0.5), k=-1).real
    closed_form = math.sqrt((u - 1.0) / 2.0)
    assert abs(lo.RADIUS_OF_MAX_SPEED - closed_form) <= math.ulp(closed_form)
    assert lo.RADIUS_OF_MAX_SPEED == 1.1209064227785341


@pytest.mark.parametrize("t", [0.0, 1.0, 10.0])
def test_max_speed_is_the_profile_maximum(t):
    speed, radius = lo.max_speed(t, q=0.5, r0=1.0, nu=0.1)
    r = np.linspace(0.0, 10.0, 200001)
    v = lo.tangential_velocity(r, t, q=0.5, r0=1.0, nu=0.1)
    # Sampling step 5e-5 near a quadratic maximum: the sampled max is below the
    # true one by at most ~|v''| (5e-5)^2 / 8 < 1e-9.
    assert v.max() <= speed * (1 + 1e-14)
    assert v.max() == pytest.approx(speed, abs=1e-9)
    assert r[np.argmax(v)] == pytest.approx(radius, abs=1e-4)
    assert speed == pytest.approx(
        0.63817 * 0.5 / math.sqrt(1 + 0.4 * t), rel=1e-5
    )  # the documented rounded constant


def test_velocity_at_the_axis_is_zero_without_nan():
    v = lo.tangential_velocity(np.array([0.0, 1e-300, 1e-8]), 0.0)
    assert np.all(np.isfinite(v))
    assert v[0] == 0.0
    # Near the axis the core rotates rigidly: v = q r0^2 r / s^2 (to O(r^3)).
    assert v[2] == pytest.approx(0.5 * 1e-8, rel=1e-12)


def test_vorticity_is_the_curl_of_the_velocity():
    # omega = (1/r) d(r v)/dr, by central differences with h = 1e-5: truncation
    # error ~ h^2 |(r v)'''| / 6 ~ 1e-10, round-off ~ eps / h ~ 1e-11.
    r = np.linspace(0.1, 6.0, 60)
    h = 1e-5
    for t in (0.0, 2.0):
        rv_plus = (r + h) * lo.tangential_velocity(r + h, t)
        rv_minus = (r - h) * lo.tangential_velocity(r - h, t)
        curl = (rv_plus - rv_minus) / (2 * h) / r
        np.testing.assert_allclose(curl, lo.vorticity(r, t), atol=1e-8)


def test_circulation_is_conserved_and_equals_2_pi_q_r0_squared():
    gamma = lo.circulation(q=0.5, r0=1.0)
    assert gamma == pytest.approx(math.pi, rel=1e-15)
    for t in (0.0, 1.0, 10.0):
        total = integrate.quad(lambda r, t=t: 2 * math.pi * r * float(lo.vorticity(r, t)), 0, np.inf)[0]
        # quad on a Gaussian: ~1e-12 relative.
        assert total == pytest.approx(gamma, rel=1e-10)
        # Far field v -> Gamma / (2 pi r) (exp(-r^2/s^2) ~ 1e-174 at r = 40).
        assert float(lo.tangential_velocity(40.0, t)) == pytest.approx(
            gamma / (2 * math.pi * 40.0), rel=1e-14
        )


@settings(max_examples=40, deadline=None)
@given(
    st.lists(st.floats(0.0, 50.0), min_size=1, max_size=6),
    st.lists(st.floats(0.0, 100.0), min_size=1, max_size=4),
)
def test_broadcasting_matches_scalar_evaluation(rs, ts):
    r = np.array(rs)[:, None]
    t = np.array(ts)[None, :]
    grid = lo.tangential_velocity(r, t)
    assert grid.shape == (len(rs), len(ts))
    for i, ri in enumerate(rs):
        for j, tj in enumerate(ts):
            # the same formula; NumPy evaluates exp/expm1 on arrays by its SIMD loops
            # and on one value by the C library, each within about 1 ulp of the
            # exact result, so the two may differ by a few ulp (seen: 1)
            scalar = float(lo.tangential_velocity(ri, tj))
            np.testing.assert_array_max_ulp(grid[i, j], scalar, maxulp=4)


@pytest.mark.parametrize(
    "call, name",
    [
        (lambda: lo.tangential_velocity(1.0, 1.0, nu=-0.1), "nu"),
        (lambda: lo.vorticity(1.0, 1.0, r0=0.0), "r0"),
        (lambda: lo.tangential_velocity(1.0, math.inf), "t"),
        (lambda: lo.tangential_velocity(1.0, -1.0), "t"),
        (lambda: lo.vorticity(-1.0, 1.0), "r"),
        (lambda: lo.max_speed(1.0, q=math.nan), "q"),
    ],
)
def test_nonsense_parameters_raise(call, name):
    with pytest.raises(ValueError, match=rf"^{name} must"):
        call()


def test_error_message_names_value_and_rule():
    with pytest.raises(ValueError, match=r"nu must be >= 0, got -0.1"):
        lo.tangential_velocity(1.0, 1.0, nu=-0.1)
