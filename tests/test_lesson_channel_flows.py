"""The lesson-specific claims of notebooks/channel_flows.py that a test can catch
without its runs: the partial sums it draws are the series of analytic.couette,
its exact profile at offset 0 is the scenes' own (the no-slip planes half-way,
at y = 0 and L), and the exercises' right answers are the closed forms their
worked solutions derive.
"""

from __future__ import annotations

import math
import sys
from typing import Any

import numpy as np
import pytest
from _notebook_cells import NOTEBOOKS, namespace_of
from scipy import integrate

from analytic import couette, poiseuille
from sphref import scenes
from sphref.scenes import channel

NOTEBOOK = NOTEBOOKS / "channel_flows.py"
if str(NOTEBOOKS) not in sys.path:
    sys.path.insert(0, str(NOTEBOOKS))

from teaching import channel_flows as lesson  # noqa: E402


@pytest.fixture(scope="module")
def notebook() -> dict[str, Any]:
    """The notebook's namespace up to its runs (the series and the helper functions)."""
    # the run cell's functions, not its runs
    namespace = namespace_of(NOTEBOOK, lambda source: (source.split("runs = {")[0], "def run(" in source))
    assert "exact" in namespace and "runs" not in namespace
    return namespace


def test_the_partial_sums_are_the_analytic_series(notebook: dict[str, Any]) -> None:
    """At nu t / L^2 = 0.2 (where analytic.couette sums the series) 20 terms are its value (1e-12 v0:
    the 20th term is e^(-400 pi^2 0.2) small)."""
    t = 0.2 * notebook["L"] ** 2 / notebook["NU"]
    y = np.linspace(0.0, notebook["L"], 51)
    v0 = notebook["V0"]
    expected = couette.velocity(y, t, v0=v0, length=notebook["L"], nu=notebook["NU"], tol=1e-13 * v0)
    assert np.allclose(notebook["couette_partial_sum"](y, t, 20), expected, atol=1e-12 * v0)


@pytest.mark.parametrize("flow", ["couette", "poiseuille"])
def test_the_exact_profile_at_offset_zero_is_the_scenes(notebook: dict[str, Any], flow: str) -> None:
    """The scene's exact field (its no-slip planes half-way, y = 0 and L) and the notebook's series with
    no offset agree at the fluid particles (2e-12 of the peak: the same series, each to 1e-12 v0)."""
    kind = channel.CouetteParams if flow == "couette" else channel.PoiseuilleParams
    width = channel.WIDTH
    p = kind(dx=width / 20, h_over_dx=1.33, boundary_rows=scenes.min_wall_rows(1.33), period=0.6 * width)
    setup = scenes.prepare(scenes.get(flow), p)
    fluid = setup.particles.fluid
    x, y = setup.particles.x[fluid], setup.particles.y[fluid]
    t = 0.1
    scene_u, _ = setup.frame.exact_velocity(x, y, t)
    ours = notebook["exact"](flow, y, t)
    assert np.allclose(ours, scene_u, rtol=0, atol=2e-12 * float(np.max(np.abs(scene_u))))


def test_ninety_per_cent_is_reached_at_the_exercises_time() -> None:
    p = channel.PoiseuilleParams()
    t = lesson.poiseuille_ninety.value()
    middle = float(poiseuille.velocity(0.5 * p.width, t, force=p.body_force, length=p.width, nu=p.nu))
    steady = poiseuille.steady_max_velocity(force=p.body_force, length=p.width, nu=p.nu)
    assert math.isclose(middle / steady, 0.9, rel_tol=1e-10)
    # the worked answer's one-mode closed form a = ln(320 / pi^3), t = a L^2 / (pi^2 nu): the next
    # mode is e^(-8a) = 1e-8 of the first
    closed = math.log(320 / math.pi**3) * p.width**2 / (math.pi**2 * p.nu)
    assert math.isclose(t, closed, rel_tol=1e-6)


def test_the_wider_peak_is_the_steady_peaks_ratio() -> None:
    p = channel.PoiseuilleParams()
    d = lesson.OFFSET_OVER_L * p.width
    wide = poiseuille.steady_max_velocity(force=p.body_force, length=p.width + 2 * d, nu=p.nu)
    narrow = poiseuille.steady_max_velocity(force=p.body_force, length=p.width, nu=p.nu)
    assert math.isclose(lesson.wider_peak.value(), wide / narrow, rel_tol=1e-12)


def test_the_couette_offset_error_is_the_rms_by_quadrature() -> None:
    d = lesson.OFFSET_OVER_L

    def square(y: float) -> float:
        return ((y + d) / (1 + 2 * d) - y) ** 2

    rms = math.sqrt(integrate.quad(square, 0.0, 1.0)[0])
    assert math.isclose(lesson.couette_offset_error.value(), rms, rel_tol=1e-10)
