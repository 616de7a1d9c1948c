"""The vortex-pair notebook's figure helpers (notebooks/teaching/vortex_pair.py):
the image extent centres each cell on its sample point, and the comparison
panels show one quantity for both solutions (the speed), so that the SPH
particles' own values match the reference where the two flows are the same,
at t = 0."""

import sys
from pathlib import Path

import numpy as np
import pytest

sys.path.insert(0, str(Path(__file__).resolve().parents[1] / "notebooks"))

from teaching import vortex_pair as lesson  # noqa: E402

from analytic import vortex_pair as spectral  # noqa: E402
from sphref import paraview, scenes  # noqa: E402
from sphref.scenes import vortex_pair  # noqa: E402


def test_the_extent_centres_every_cell_on_its_sample_point():
    x = -40.0 + 80.0 / 8 * np.arange(8)
    y = 1.0 + 0.5 * np.arange(5)
    left, right, bottom, top = lesson.cell_extent(x, y)
    # imshow splits the extent into len(x) x len(y) equal cells; their centres are the samples
    column_centres = left + (np.arange(x.size) + 0.5) * (right - left) / x.size
    row_centres = bottom + (np.arange(y.size) + 0.5) * (top - bottom) / y.size
    np.testing.assert_allclose(column_centres, x, rtol=0, atol=1e-12)
    np.testing.assert_allclose(row_centres, y, rtol=0, atol=1e-12)
    assert (left, right) != (x[0], x[-1] + (x[1] - x[0])), "not the edge-at-the-sample extent"


def test_the_extent_centres_the_image_pixels_matplotlib_draws():
    """An image whose only bright cell is the sample at (x[2], y[6]) is drawn around that
    point: matplotlib reads the bright value within 0.4 spacing of it on either side
    (the extent with the cell's edge at the sample would read its neighbour left of it)."""
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    from matplotlib.backend_bases import MouseEvent

    x = np.linspace(-2.0, 2.0, 9)
    d = x[1] - x[0]
    field = np.zeros((x.size, x.size))
    field[6, 2] = 1.0  # row = y, column = x
    fig, ax = plt.subplots()
    image = ax.imshow(field, origin="lower", extent=lesson.cell_extent(x, x), interpolation="nearest")
    fig.canvas.draw()

    def shown_at(px, py):
        sx, sy = ax.transData.transform((px, py))
        return image.get_cursor_data(MouseEvent("motion_notify_event", fig.canvas, sx, sy))

    try:
        for ox, oy in [(0, 0), (-0.4, 0), (0.4, 0), (0, -0.4), (0, 0.4)]:
            assert shown_at(x[2] + ox * d, x[6] + oy * d) == 1.0, (ox, oy)
        for ox, oy in [(-0.6, 0), (0.6, 0), (0, -0.6), (0, 0.6)]:
            assert shown_at(x[2] + ox * d, x[6] + oy * d) == 0.0, (ox, oy)
    finally:
        plt.close(fig)


@pytest.mark.parametrize("bad", [np.array([0.0]), np.array([0.0, 1.0, 3.0]), np.array([1.0, 0.0])])
def test_the_extent_refuses_samples_that_are_not_a_uniform_grid(bad):
    with pytest.raises(ValueError):
        lesson.cell_extent(bad, np.arange(3.0))


def test_both_panels_show_the_speed_and_agree_where_the_flows_are_the_same():
    """At t = 0 the SPH particles carry the exact pair velocity and the spectral
    snapshot is the exact pair vorticity: the two panels' values at the
    particles then agree to the grid's interpolation error (< 1e-3 of the peak
    speed at N = 192), which they would not if one showed vorticity (off by
    the whole field, 0.6 1/s against 0.4 m/s)."""
    n = 192
    grid = -spectral.REFERENCE_CONFIG.box / 2 + spectral.REFERENCE_CONFIG.box / n * np.arange(n)
    omega = spectral.pair_initial_vorticity(grid)
    params = vortex_pair.Params(dx=0.5)
    particles = scenes.prepare(scenes.get("vortex-pair"), params).particles
    panels = lesson.speed_panels(omega, grid, spectral.REFERENCE_CONFIG.box, particles)
    assert (panels.quantity, panels.unit) == ("speed", "m/s")
    peak = panels.reference.max()
    assert np.abs(panels.sph - panels.reference_at_particles).max() < 1e-3 * peak
    np.testing.assert_allclose(
        panels.sph, np.hypot(particles.vx[particles.fluid], particles.vy[particles.fluid]), rtol=0, atol=0
    )
    curl = paraview.sph_vorticity(
        particles.x, particles.y, particles.vx, particles.vy, particles.rho, particles.mass, 0.665
    )[particles.fluid]
    assert np.abs(curl - panels.reference_at_particles).max() > 0.3 * peak  # another quantity


def test_the_point_vortex_answers_pass_and_the_cut_off_between_modes_does_not():
    """The worked answers of the exercises pass; the 2/3 cut-off (2/3) pi N / L, which lies
    between the kept mode 21 and the zeroed mode 22, is not the largest kept mode."""
    import math

    gamma = 2 * math.pi * spectral.REFERENCE_CONFIG.q * spectral.REFERENCE_CONFIG.r0**2
    assert lesson.turning_rate.is_right(gamma / (math.pi * 5.0**2))
    assert lesson.image_rotation.is_right(2 * gamma / (2 * 80.0**2))
    assert lesson.kept_wavenumber.is_right(21 * 2 * math.pi / 80.0)
    assert not lesson.kept_wavenumber.is_right((2 / 3) * math.pi * 64 / 80.0)
    assert not lesson.kept_wavenumber.is_right(22 * 2 * math.pi / 80.0)
