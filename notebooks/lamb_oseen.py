# ---
# jupyter:
#   jupytext:
#     formats: py:percent
#     text_representation:
#       extension: .py
#       format_name: percent
# ---

# %% [markdown]
# # A diffusing Lamb–Oseen vortex in weakly compressible SPH
#
# The Lamb–Oseen vortex is the simplest exact solution of the 2D
# Navier–Stokes equations with viscosity at work: a Gaussian patch of
# vorticity that spreads by diffusion alone. Its maximum speed falls as
# $0.63817\, q r_0^2 / s$ with $s^2 = r_0^2 + 4\nu t$, so an SPH viscous term
# can be judged by one curve. This notebook derives the solution and its
# constant 0.63817, sets up the WCSPH equations the solver integrates, runs
# the vortex with three viscous terms and measures the error against the
# particle spacing (the paper's §5.5, Table V).
#
# Reading time: about 15 minutes; it runs in about fifteen seconds and draws
# 3 figures. Open it in Jupyter (`jupytext --to ipynb notebooks/lamb_oseen.py`)
# or read the rendered page (`python notebooks/render.py`).

# %% tags=["parameters"]
# Parameters: the paper's circle D = 12.4 at dx = 0.2 is its Table V case 1 (3509 particles);
# its finest case is dx = 0.1 in D = 24.8 (50209 particles, minutes per run).
DOMAIN_SIZE = 12.4  # circle diameter D (m); D / dx must be an even whole number
DX = 0.2  # particle spacing of the three-term comparison (m)
TERMS = ("morris", "monaghan", "takeda")
CONVERGENCE_DX = (0.31, 0.2, 0.155)  # the Morris runs of the convergence plot (D/dx = 40, 62, 80)
END_TIME = 1.0  # s

# %% [markdown]
# ## 1. Deriving the solution
#
# In 2D the vorticity $\omega$ of an axisymmetric flow obeys the heat
# equation: the advection $\mathbf v\cdot\nabla\omega$ vanishes because
# $\mathbf v$ is azimuthal and $\omega$ depends on $r$ alone, so
# $\partial_t\omega = \nu\nabla^2\omega$. A Gaussian stays a Gaussian under
# the heat kernel, its variance growing by $2\nu t$ per direction:
# $$\omega(r,t) = \frac{\Gamma}{\pi s^2}\,e^{-r^2/s^2}, \qquad s^2 = r_0^2 + 4\nu t,$$
# with the circulation $\Gamma = \int\omega\,dA$ conserved. Stokes' theorem
# on the circle of radius $r$ gives the velocity,
# $2\pi r\,v_\theta = \int_0^r \omega\,2\pi r'\,dr' = \Gamma\,(1 - e^{-r^2/s^2})$:
# $$v_\theta(r,t) = \frac{\Gamma}{2\pi r}\big(1 - e^{-r^2/s^2}\big) = \frac{q r_0^2}{r}\big(1 - e^{-r^2/s^2}\big),
#   \qquad \Gamma = 2\pi q r_0^2 .$$
#
# **The constant 0.63817.** With $x = r/s$, $v_\theta = (q r_0^2/s)\,g(x)$,
# $g(x) = (1 - e^{-x^2})/x$. Setting $g'(x) = 0$:
# $2x^2 e^{-x^2} = 1 - e^{-x^2}$, i.e. $(1 + 2x^2)\,e^{-x^2} = 1$. With
# $u = 1 + 2x^2$ this is $u\,e^{-u/2} = e^{-1/2}$, or
# $(-u/2)\,e^{-u/2} = -\tfrac12 e^{-1/2}$, which the lower branch of Lambert's
# $W$ solves: $u = -2W_{-1}(-\tfrac12 e^{-1/2})$. Numerically
# $x^* = 1.1209$ and $g(x^*) = 0.63817$, so
# $$\max_r v_\theta(r,t) = 0.63817\,\frac{q r_0^2}{s(t)},\qquad r^* = 1.1209\,s(t).$$
# `analytic.lamb_oseen` computes both constants this way (nothing typed in).

# %%
import math

import matplotlib.pyplot as plt
import numpy as np
from scipy import integrate, optimize

from analytic import lamb_oseen as exact
from sphref import diagnostics, scenes
from sphref.scenes import lamb_oseen

x_star = optimize.brentq(lambda x: (1 + 2 * x * x) * math.exp(-x * x) - 1.0, 0.5, 2.0)
print(f"x* by root finding: {x_star:.7f}   analytic.lamb_oseen: {exact.RADIUS_OF_MAX_SPEED:.7f}")
print(
    f"g(x*):              {(1 - math.exp(-(x_star**2))) / x_star:.7f}   analytic.lamb_oseen: {exact.MAX_SPEED_FACTOR:.7f}"
)

r = np.linspace(1e-6, 6.0, 600)
fig, (ax_v, ax_w) = plt.subplots(1, 2, figsize=(11, 4))
for t in (0.0, 2.0, 5.0, 10.0):
    ax_v.plot(r, exact.tangential_velocity(r, t), label=f"t = {t:g} s")
    ax_w.plot(r, exact.vorticity(r, t), label=f"t = {t:g} s")
t_locus = np.linspace(0.0, 10.0, 50)
ax_v.plot(
    exact.RADIUS_OF_MAX_SPEED * exact.core_size(t_locus),
    exact.max_speed(t_locus)[0],
    "k:",
    label="the maximum, r* = 1.1209 s(t)",
)
ax_v.set_ylabel("v_theta (m/s)")
ax_w.set_ylabel("vorticity (1/s)")
ax_v.set_title("velocity (q = 0.5 m/s, r0 = 1 m, nu = 0.1 m^2/s)")
ax_w.set_title("vorticity: a spreading Gaussian")
for ax in (ax_v, ax_w):
    ax.set_xlabel("r (m)")
    ax.legend(fontsize=8)
fig.tight_layout()

# %% [markdown]
# ## 2. The equations the solver integrates (docs/equations.md#wcsph-equations, the paper's eqs. 5–8)
#
# Each particle $a$ carries mass $m_a$, density $\rho_a$, velocity
# $\mathbf v_a$; with $\mathbf v_{ab} = \mathbf v_a - \mathbf v_b$,
# $$\frac{d\rho_a}{dt} = \sum_b m_b\, \mathbf v_{ab}\cdot\nabla_a W_{ab}, \qquad
#   \frac{d\mathbf v_a}{dt} = -\sum_b m_b\Big(\frac{P_a}{\rho_a^2} + \frac{P_b}{\rho_b^2}\Big)\nabla_a W_{ab} + \Pi_a,
#   \qquad \frac{d\mathbf r_a}{dt} = \mathbf v_a ,$$
# closed by the Tait equation of state
# $P = (\rho_{ref} c^2/\gamma)\,((\rho/\rho_{ref})^\gamma - 1)$ with a sound speed
# $c = 5$, ten times the vortex's peak speed, so density varies by well under
# 1 %. $\Pi_a$ is one of the viscous terms derived in `viscous_terms.py`.
# A kick–drift–kick leap-frog advances the particles, with
# $dt = \tfrac18 \min(h/c,\ h^2/\nu,\ \sqrt{h/|a|_{max}},\ h/|v|_{max})$.
#
# ## 3. The set-up
#
# A disc of concentric rings (the paper's circle of diameter $D = 12.4$ at
# $dx = 0.2$: 3509 particles, Table V case 1), four rows of boundary particles
# at rest, $q = 0.5$, $r_0 = 1$, $\nu = 0.1$ ($Re = 10$). The start density
# balances the vortex's pressure field ($dP/dr = \rho v_\theta^2/r$,
# exercise 3), so no sound waves are launched. Each run is made in memory
# (`sphref.scenes.simulation`), its maximum fluid speed measured by
# `sphref.diagnostics.summary` at each output time.


# %%
def max_speed_run(p):
    """Run the Lamb–Oseen scene in memory; returns (t, max speed, particles, steps)."""
    setup = scenes.prepare(scenes.get("lamb-oseen"), p)
    simulation = scenes.simulation(setup, p)
    n_outputs = round(p.end_time / p.output_interval)
    rows = []
    result = simulation.run(
        p.end_time,
        p.output_interval * np.arange(n_outputs + 1),
        lambda sim: rows.append((sim.t, diagnostics.summary(sim.particles, setup.frame)["max_speed"])),
    )
    if not result.ok:
        raise RuntimeError(f"the run blew up: {result.blow_up}")  # reported, never hidden
    t, speed = (np.array(column) for column in zip(*rows, strict=True))
    return t, speed, simulation.particles, result.steps


def params(term, dx):
    return lamb_oseen.Params(
        domain="circle",
        domain_size=DOMAIN_SIZE,
        dx=dx,
        viscous_term=term,
        end_time=END_TIME,
        output_interval=END_TIME / 20,
    )


curves = {}
for term in TERMS:
    curves[term] = max_speed_run(params(term, DX))
    print(f"{term:<9} {curves[term][2].n} particles, {curves[term][3]} steps")

# %% [markdown]
# ## 4. Show: the maximum speed and the profile

# %%
t_exact = np.linspace(0.0, END_TIME, 101)
fig, (ax_s, ax_e, ax_p) = plt.subplots(1, 3, figsize=(15, 4))
ax_s.plot(t_exact, exact.max_speed(t_exact)[0], "k-", lw=2, label="exact, 0.63817 q r0^2 / s")
for term, (t, speed, _, _) in curves.items():
    ax_s.plot(t, speed, "--", label=term)
    ax_e.plot(t, 100 * (speed / exact.max_speed(t)[0] - 1.0), "o-", ms=3, label=term)
ax_s.set_ylabel("max speed (m/s)")
ax_s.set_title(f"maximum fluid speed, dx = {DX} m")
ax_e.axhline(0.0, color="k", lw=0.8)
ax_e.set_ylabel("max speed / exact - 1 (%)")
ax_e.set_title("its relative error")
for ax in (ax_s, ax_e):
    ax.set_xlabel("t (s)")
    ax.legend(fontsize=8)
_, _, end_particles, _ = curves["morris"]
fluid = end_particles.fluid
radius, _, v_theta = diagnostics.polar_velocity(
    end_particles.x[fluid], end_particles.y[fluid], end_particles.vx[fluid], end_particles.vy[fluid]
)
ax_p.plot(radius, v_theta, ".", ms=2, color="C0", label="Morris, every fluid particle")
r_line = np.linspace(0.0, DOMAIN_SIZE / 2, 300)
ax_p.plot(r_line, exact.tangential_velocity(r_line, END_TIME), "k-", label="exact")
ax_p.set_xlabel("r (m)")
ax_p.set_ylabel("v_theta (m/s)")
ax_p.set_title(f"the profile at t = {END_TIME:g} s")
ax_p.legend(fontsize=8, markerscale=4)
fig.tight_layout()

# %% [markdown]
# All three terms follow the exact decay within about a per cent. The error
# is mostly particle-scale velocity noise, which the maximum over particles
# picks up, plus each term's consistency error on this coarse layout; the
# particles that sit near $r^*$ sample the smooth maximum from below (hence
# the $-0.35\,\%$ at $t = 0$, before anything has run). The profile agrees
# except near the wall: the exact solution is for the unbounded plane, the
# run has boundary particles at rest at $r = D/2$, which brake the fluid next
# to them.
#
# ## 5. Measure: the error against the particle spacing

# %%
convergence = []
for dx in CONVERGENCE_DX:
    if dx == DX and "morris" in curves:
        t, speed, particles, _ = curves["morris"]
    else:
        t, speed, particles, _ = max_speed_run(params("morris", dx))
    convergence.append(np.abs(speed / exact.max_speed(t)[0] - 1.0).max())
    print(
        f"dx = {dx:5.3f}: {particles.n:5d} particles, largest relative error of the max speed {convergence[-1]:.3%}"
    )
spacing = np.array(CONVERGENCE_DX)
order, log_constant = np.polyfit(np.log(spacing), np.log(convergence), 1)

fig, ax = plt.subplots(figsize=(5.5, 4))
ax.loglog(spacing, convergence, "o-", label=f"Morris, fitted order {order:.2f}")
ax.loglog(spacing, np.exp(log_constant) * spacing**order, "k:", lw=0.8, label="fit")
ax.set_xlabel("particle spacing dx (m)")
ax.set_ylabel(f"max over t <= {END_TIME:g} s of |max speed / exact - 1|")
ax.set_title(f"Lamb–Oseen in a circle, D = {DOMAIN_SIZE} m")
ax.legend()
fig.tight_layout()

# %% [markdown]
# The error falls as the spacing shrinks. At larger $D$ and longer times
# (the paper's Table V, `sphref reproduce --only table-v`) the boundary and
# the noise of the particles matter more; `work_precision.py` puts such
# errors against their cost.
#
# ## Exercises
#
# Put your number in place of `None` and run the cell after the list.
#
# 1. **The constant.** Solve $(1 + 2x^2)e^{-x^2} = 1$ (by Newton's method
#    or Lambert's $W$) and give $g(x^*) = (1 - e^{-x^{*2}})/x^*$.
# 2. **Where the maximum is.** Give $r^*$ at $t = 10$ s for the default
#    vortex ($r_0 = 1$, $\nu = 0.1$).
# 3. **The pressure deficit.** The balanced start needs
#    $P(\infty) - P(0) = \rho\int_0^\infty v_\theta^2/r\,dr$. Show that for
#    $t = 0$, $r_0 = 1$ this is $\rho q^2\ln 2$ and give the number for
#    $q = 0.5$, $\rho = 1$.


# %%
def check(name, answer, computed, rel_tol=1e-3):
    """Compare an answer with the value the code computes (printed only once answered)."""
    if answer is None:
        print(f"{name}: not answered yet — replace None above and run this cell again")
    elif math.isclose(answer, computed, rel_tol=rel_tol):
        print(f"{name}: right ({answer:.6g})")
    else:
        print(f"{name}: {answer:.6g} is not it yet (off by {answer / computed - 1:+.1%})")


answer_1 = None  # g(x*)
answer_2 = None  # r* at t = 10 s (m)
answer_3 = None  # the pressure deficit (Pa m, 2D)

check("exercise 1", answer_1, exact.MAX_SPEED_FACTOR, rel_tol=1e-4)
check("exercise 2", answer_2, exact.RADIUS_OF_MAX_SPEED * float(exact.core_size(10.0)))
deficit, _ = integrate.quad(lambda s: float(exact.tangential_velocity(s, 0.0)) ** 2 / s, 1e-12, np.inf)
check("exercise 3", answer_3, deficit)

# %% [markdown]
# ## Checks
#
# The claims above, checked (the test suite runs this cell).

# %%
assert math.isclose(x_star, exact.RADIUS_OF_MAX_SPEED, rel_tol=1e-9)
assert math.isclose(deficit, 0.5**2 * math.log(2.0), rel_tol=1e-6)
# each term follows the exact decay to 2 % at dx = 0.2 (tests/test_study_lamb_oseen.py holds the
# same case to the same bound)
for term, (t, speed, _, _) in curves.items():
    error = np.abs(speed / exact.max_speed(t)[0] - 1.0).max()
    assert error < 0.02, (term, error)
# the error falls as the spacing shrinks
assert convergence[-1] < convergence[0], convergence
print("all checks hold")
