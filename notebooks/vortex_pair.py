# ---
# jupyter:
#   jupytext:
#     formats: py:percent
#     text_representation:
#       extension: .py
#       format_name: percent
# ---

# %% [markdown]
# # The co-rotating vortex pair against a spectral reference
#
# Two Lamb–Oseen vortices of the same sign, five core radii apart, turn
# about each other while they diffuse, and eventually merge (the paper's
# §5.6). There is no closed form, and the paper's comparison code (a finite
# element solver) is not available, so sphref ships its own reference: a
# pseudo-spectral Navier–Stokes solution (`analytic.vortex_pair`). This
# notebook explains how that reference is computed, checks that it has
# converged by recomputing it at lower resolutions, and runs the SPH pair
# against it.
#
# Reading time: about 15 minutes; it runs in about fifteen seconds and draws
# 3 figures. Open it in Jupyter (`jupytext --to ipynb notebooks/vortex_pair.py`)
# or read the rendered page (`python notebooks/render.py`).

# %% tags=["parameters"]
# Parameters: the paper's SPH pair has 870591 particles (hours); DX = 0.5 is 3319.
END_TIME = 4.0  # s (the shipped reference goes to 14 s; the merger is near t = 54 s)
DX = 0.5  # SPH particle spacing (m); D / (2 DX) rings in the disc of diameter D = 30 m
TERM = "morris"
SPECTRAL_POINTS = (64, 96, 128, 160, 192)  # grid sizes N of the convergence check (box 80 m, the reference's)

# %% [markdown]
# ## 1. How the reference is computed
#
# **Equations.** Incompressible 2D Navier–Stokes in vorticity form:
# $$\partial_t\omega + \mathbf u\cdot\nabla\omega = \nu\nabla^2\omega,\qquad
#   -\nabla^2\psi = \omega,\qquad \mathbf u = (\partial_y\psi, -\partial_x\psi),$$
# from two Gaussians $\omega_0 = (2q/r_0^2)\,(e^{-|\mathbf x-\mathbf x_1|^2/r_0^2} + e^{-|\mathbf x-\mathbf x_2|^2/r_0^2})$
# at $x = \pm 2.5$, with $q = 0.5$, $r_0 = 1$ (circulation $\Gamma = \pi$ each) and
# $\nu = \pi/100$ ($Re = \Gamma/\nu = 100$).
#
# **Space: Fourier.** In a periodic box of side $L$ on $N\times N$ points,
# each Fourier mode $\hat\omega_{\mathbf k}$ is exact for a band-limited field:
# the Poisson equation is a division, $\hat\psi = \hat\omega/|\mathbf k|^2$,
# derivatives are multiplications by $i\mathbf k$, and only the product
# $\mathbf u\cdot\nabla\omega$ is formed on the grid. That product doubles the
# band, and what lies beyond the grid's Nyquist wavenumber would fold back
# (alias) onto resolved modes; zeroing the modes above $\tfrac23$ of the
# Nyquist wavenumber (the 2/3 rule) keeps the folded part out.
#
# **Time: ETDRK4.** The diffusion $-\nu|\mathbf k|^2\hat\omega$ is linear and
# stiff. The exponential fourth-order Runge–Kutta scheme of Cox and Matthews
# integrates it exactly, multiplying by $e^{-\nu|\mathbf k|^2 dt}$, and treats
# only the advection with the Runge–Kutta stages; its coefficients are
# evaluated by a contour integral (Kassam and Trefethen) to avoid
# cancellation. So the time step is set by accuracy, not stability.
#
# **The box.** A periodic box cannot hold a net circulation: the solver's
# streamfunction belongs to $\omega$ minus its mean, which adds a rigid
# rotation of the whole box at $-\Gamma_{tot}/(2L^2)$ about the vorticity
# centroid. `analytic.vortex_pair` subtracts it (the *image correction*),
# which leaves an error of order $(b/L)^4$; at $L = 80$ that is $10^{-5}$.
#
# **The maximum speed** is taken on the continuous spectral field (the grid
# maximum refined by Newton's method on the trigonometric interpolant), not
# on the grid points.

# %%
import math

import matplotlib.pyplot as plt
import numpy as np

from analytic import vortex_pair as spectral
from sphref import diagnostics, scenes
from sphref.scenes import vortex_pair

reference = spectral.reference()  # the shipped series, N = 256, L = 80, dt = 0.1, to t = 14 s
config = spectral.REFERENCE_CONFIG
print(
    f"the shipped reference: box {config.box} m, N = {config.n}, dt = {config.dt} s, to t = {config.t_end} s"
)
end = int(np.argmin(np.abs(reference["t"] - END_TIME)))


def angle_difference(a, b):
    """a - b for angles defined modulo pi (the pair is symmetric)."""
    return (a - b + math.pi / 2) % math.pi - math.pi / 2


recomputed = {}
for n_points in SPECTRAL_POINTS:
    series = spectral.run_pair(
        spectral.PairConfig(box=config.box, n=n_points, t_end=END_TIME, output_interval=END_TIME),
        snapshot_times=(0.0, END_TIME) if n_points == max(SPECTRAL_POINTS) else (),
    )
    recomputed[n_points] = series
    speed_error = abs(series["max_speed"][-1] / reference["max_speed"][end] - 1.0)
    angle_error = abs(angle_difference(series["angle"][-1], reference["angle"][end]))
    print(
        f"N = {n_points:3d}: max speed at t = {END_TIME:g} s off the reference by {speed_error:.2e}, "
        f"the pair's angle by {angle_error:.2e} rad"
    )

# %% [markdown]
# ## 2. Show: the vorticity, and the SPH particles
#
# The SPH scene (`sphref.scenes.vortex_pair`) puts the same two vortices in
# a disc of diameter 30 built from rings, with four rings of boundary
# particles at rest, and starts from the exact incompressible pressure of
# the initial field (a Poisson solve), so that no sound waves are launched.

# %%
p = vortex_pair.Params(dx=DX, viscous_term=TERM, end_time=END_TIME, output_interval=END_TIME / 16)
setup = scenes.prepare(scenes.get("vortex-pair"), p)
simulation = scenes.simulation(setup, p)
rows = []
result = simulation.run(
    p.end_time,
    p.output_interval * np.arange(17),
    lambda sim: rows.append((sim.t, diagnostics.summary(sim.particles, setup.frame)["max_speed"])),
)
if not result.ok:
    raise RuntimeError(f"the run blew up: {result.blow_up}")  # reported, never hidden
sph_t, sph_speed = (np.array(column) for column in zip(*rows, strict=True))
print(f"SPH: {setup.particles.n} particles, {result.steps} steps")

finest = recomputed[max(SPECTRAL_POINTS)]
grid = finest["x"]
extent = (grid[0], grid[-1] + grid[1] - grid[0], grid[0], grid[-1] + grid[1] - grid[0])
fig, axes = plt.subplots(1, 3, figsize=(15, 4.6), layout="constrained")
for ax, t in zip(axes[:2], (0.0, END_TIME), strict=True):
    shown = ax.imshow(
        finest["snapshots"][t],
        origin="lower",
        extent=extent,
        cmap="viridis",
        vmin=0,
        vmax=1,
        interpolation="bilinear",
    )
    ax.set_title(f"spectral vorticity, t = {t:g} s (N = {max(SPECTRAL_POINTS)})")
fig.colorbar(shown, ax=axes[:2], label="vorticity (1/s)", shrink=0.8)
particles = simulation.particles
fluid = particles.fluid
speed = np.hypot(particles.vx[fluid], particles.vy[fluid])
dots = axes[2].scatter(particles.x[fluid], particles.y[fluid], c=speed, s=4, cmap="magma", vmin=0, vmax=0.4)
axes[2].plot(reference["x1"][end], reference["y1"][end], "c+", ms=14, mew=2, label="reference centres")
axes[2].plot(reference["x2"][end], reference["y2"][end], "c+", ms=14, mew=2)
axes[2].set_title(f"SPH ({TERM}, dx = {DX}) at t = {END_TIME:g} s")
axes[2].legend(loc="lower left", fontsize=8)
fig.colorbar(dots, ax=axes[2], label="speed (m/s)", shrink=0.8)
for ax in axes:
    ax.set_xlim(-6, 6)
    ax.set_ylim(-6, 6)
    ax.set_aspect("equal")
    ax.set_xlabel("x (m)")
axes[0].set_ylabel("y (m)")

# %% [markdown]
# ## 3. Measure: has the reference converged?
#
# Recomputed at coarser grids, the reference's maximum speed and the
# pair's angle at $t = $ `END_TIME` approach the shipped $N = 256$ values
# by about three decades between $N = 64$ and $N = 192$ — not
# monotonically (the maximum of an under-resolved field can land on
# either side), but faster than any power of $1/N$: the Gaussian cores
# have a Gaussian spectrum, $e^{-k^2 r_0^2/4}$, so each wavenumber a finer
# grid adds carries much less than the one before. (How the box size, the
# time step and $N$ were chosen for the shipped series:
# `benchmarks/ANALYTIC_RESULTS.md`.)

# %%
points = np.array(SPECTRAL_POINTS)
speed_errors = [
    abs(recomputed[n]["max_speed"][-1] / reference["max_speed"][end] - 1.0) for n in SPECTRAL_POINTS
]
angle_errors = [
    abs(angle_difference(recomputed[n]["angle"][-1], reference["angle"][end])) for n in SPECTRAL_POINTS
]
fig, ax = plt.subplots(figsize=(6.5, 4.2))
ax.semilogy(points, speed_errors, "o-", label="max speed, relative")
ax.semilogy(points, angle_errors, "s-", label="angle of the pair (rad)")
ax.set_xlabel(f"grid points N per side (box {config.box:g} m)")
ax.set_ylabel(f"difference from N = {config.n} at t = {END_TIME:g} s")
ax.set_title("convergence of the spectral reference")
ax.legend(fontsize=8)
fig.tight_layout()

# %% [markdown]
# ## 4. Measure: SPH against the reference

# %%
fig, (ax_s, ax_e) = plt.subplots(1, 2, figsize=(11, 4))
within = reference["t"] <= END_TIME + 1e-9
ax_s.plot(reference["t"][within], reference["max_speed"][within], "k-", lw=2, label="spectral reference")
ax_s.plot(sph_t, sph_speed, "o--", ms=3, label=f"SPH, {TERM}, dx = {DX}")
reference_at_sph = vortex_pair.reference_max_speed()(sph_t)
relative = sph_speed / reference_at_sph - 1.0
ax_e.plot(sph_t, 100 * relative, "o-", ms=3, color="C0")
ax_e.axhline(0.0, color="k", lw=0.8)
ax_s.set_ylabel("max speed (m/s)")
ax_s.set_title("maximum speed of the pair")
ax_s.legend()
ax_e.set_ylabel("SPH / reference - 1 (%)")
ax_e.set_title("relative error")
for ax in (ax_s, ax_e):
    ax.set_xlabel("t (s)")
fig.tight_layout()
print(f"largest relative error of the SPH max speed up to t = {END_TIME:g} s: {np.abs(relative).max():.2%}")

# %% [markdown]
# At $t = 0$ the SPH maximum is 0.4 % low: it is taken over particles and
# under-samples the smooth maximum by $O(dx^2)$. Then the SPH pair loses
# speed more slowly than the reference and is about 2 % high by $t = 4$ at
# this coarse spacing: the maximum over particles also picks up
# particle-scale velocity noise, and the viscous term's consistency error
# on the rings (`viscous_terms.py`) changes the effective viscosity. The
# SPH cores stay at the reference's centres (the crosses) over this time. The full comparison to
# $t = 14$ at finer spacings is the study cell
# `sphref reproduce --only vortex-pair`.
#
# ## Exercises
#
# Put your number in place of `None` and run the cell after the list.
#
# 1. **The turning rate.** Outside its core each vortex moves with the
#    other's velocity $\Gamma/(2\pi b)$, so the pair turns at
#    $\Omega = \Gamma/(\pi b^2)$. Give $\Omega$ (rad/s) for $\Gamma = \pi$,
#    $b = 5$. The check reads the reference's angle over its first second (to 5 %).
# 2. **The image correction.** Give the rate $\Gamma_{tot}/(2L^2)$ (rad/s) of
#    the spurious rotation a periodic box of side $L = 80$ adds.
# 3. **The 2/3 rule.** Give the largest wavenumber (1/m) that the $N = 64$
#    grid of the 80 m box keeps.


# %%
def check(name, answer, computed, rel_tol=1e-3):
    """Compare an answer with the value the code computes (printed only once answered)."""
    if answer is None:
        print(f"{name}: not answered yet — replace None above and run this cell again")
    elif math.isclose(answer, computed, rel_tol=rel_tol):
        print(f"{name}: right ({answer:.6g})")
    else:
        print(f"{name}: {answer:.6g} is not it yet (off by {answer / computed - 1:+.1%})")


answer_1 = None  # turning rate of the pair (rad/s)
answer_2 = None  # Gamma_tot / (2 L^2) (rad/s)
answer_3 = None  # largest kept wavenumber at N = 64 (1/m)

first_second = reference["t"] <= 1.0 + 1e-9
turning_rate = np.polyfit(reference["t"][first_second], np.unwrap(reference["angle"][first_second]), 1)[0]
check("exercise 1", answer_1, turning_rate, rel_tol=0.05)
total_circulation = 2 * 2 * math.pi * config.q * config.r0**2
check("exercise 2", answer_2, total_circulation / (2 * config.box**2))
check("exercise 3", answer_3, (2.0 / 3.0) * math.pi * 64 / config.box)

# %% [markdown]
# ## Checks
#
# The claims above, checked (the test suite runs this cell).

# %%
# the recomputed reference converges to the shipped one: two decades or more from the coarsest
# grid to the finest, and within 1e-4 at the finest
for errors in (speed_errors, angle_errors):
    assert errors[-1] < 1e-2 * errors[0] and errors[-1] < 1e-4, errors
# the point-vortex turning rate holds to 5 %
assert math.isclose(turning_rate, math.pi / (math.pi * 5.0**2), rel_tol=0.05), turning_rate
# the SPH maximum speed follows the reference to 5 % at dx = 0.5
assert np.abs(relative).max() < 0.05, np.abs(relative).max()
print("all checks hold")
