# ---
# jupyter:
#   jupytext:
#     formats: py:percent
#     text_representation:
#       extension: .py
#       format_name: percent
# ---

# %% [markdown]
# # What the viscous terms conserve: a free spinning disc
#
# A disc of fluid in rigid rotation, with no wall around it, has no viscous
# stress and no external torque: its angular momentum $L$ must stay
# constant, and so must its kinetic energy $K$, since a rigid rotation
# dissipates nothing. This notebook shows why the Monaghan–Cleary–Gingold
# term (MCGVT) keeps $L$ to round-off and takes no kinetic energy from the
# rotation (what $K$ does then is the pressure's small work as the free disc
# settles), while the Morris and Takeda terms brake the disc, first on paper
# and then in runs of the solver.
#
# Reading time: about 10 minutes; it runs in about ten seconds and draws 3 figures.
# Open it in Jupyter (`jupytext --to ipynb notebooks/conservation.py`) or read
# the rendered page (`python notebooks/render.py`).

# %% tags=["parameters"]
# Parameters: more rings refine the disc (cost ~ N_RINGS^3: particles x steps).
N_RINGS = 10  # fluid rings of the free disc (radius 1, dr = 1 / N_RINGS)
NU = 0.1  # nu (m^2/s): large, so the effect shows within a short run
END_TIME = 0.5  # s
TERMS = ("monaghan", "morris", "takeda")

# %% [markdown]
# ## The argument
#
# Every term is a sum of pair contributions $\Pi_a = \sum_b m_b G_{ab}$ with
# $G_{ba} = -G_{ab}$, so the total torque is
# $$\sum_a m_a\, \mathbf r_a \times \Pi_a
#   = \tfrac12 \sum_{a,b} m_a m_b\, (\mathbf r_a - \mathbf r_b) \times G_{ab}
#   = \tfrac12 \sum_{a,b} m_a m_b\, \mathbf r_{ab} \times G_{ab}.$$
# For MCGVT, $G_{ab} \propto \mathbf r_{ab}$: a central force, and
# $\mathbf r_{ab}\times\mathbf r_{ab} = 0$ pair by pair. For Morris,
# $G_{ab} = 2\mu F_{ab}\mathbf v_{ab}/(\rho_a\rho_b)$, and in a rotation
# $\mathbf v_{ab} = \Omega\,\hat z\times\mathbf r_{ab}$ is perpendicular to
# $\mathbf r_{ab}$: every pair exerts a torque
# $2\mu F_{ab}\Omega r_{ab}^2/(\rho_a\rho_b)$ of the same sign ($F < 0$),
# which spins the disc down even though a rigid rotation should feel no
# viscosity at all. Takeda's pair force has a part along $\mathbf v_{ab}$ too.
# (In the continuum the terms agree; the difference is a property of the
# discrete pair force.)
#
# The same pairs decide the energy. The viscous part of $dK/dt$ is
# $$\sum_a m_a \mathbf v_a\cdot\Pi_a = \tfrac12\sum_{a,b} m_a m_b\,\mathbf v_{ab}\cdot G_{ab},$$
# and in a rigid rotation $\mathbf v_{ab}\cdot G_{ab} \propto (\mathbf v_{ab}\cdot\mathbf r_{ab})^2 = 0$
# for MCGVT, but $\propto F_{ab}|\mathbf v_{ab}|^2 < 0$ for Morris: MCGVT
# leaves $K$ alone, Morris drains it.
#
# ## The picture at $t = 0$: the torque on each particle
#
# `sphref.viscosity.acceleration` evaluates $\Pi_a$; the torque per unit mass
# on particle $a$ is $(\mathbf r_a\times\Pi_a)_z$.

# %%
import math

import matplotlib.pyplot as plt
import numpy as np

from sphref import diagnostics, layouts, scenes, viscosity
from sphref.scenes import rigid_rotation

disc = layouts.rings(N_RINGS, 1.0 / N_RINGS)
positions = np.column_stack((disc.x, disc.y))
velocities = np.column_stack((-disc.y, disc.x))  # Omega = 1
h = rigid_rotation.H_OVER_DR / N_RINGS
fig, axes = plt.subplots(1, len(TERMS), figsize=(4.2 * len(TERMS), 4.2), layout="constrained")
torque_scale = 4 * NU * 1.5  # the colour range: a few nu Omega
for ax, term in zip(axes, TERMS, strict=True):
    pi = viscosity.acceleration(term, positions, velocities, disc.area, np.ones(disc.n_particles), NU, h)
    torque = disc.x * pi[:, 1] - disc.y * pi[:, 0]
    shown = ax.scatter(disc.x, disc.y, c=torque, s=14, cmap="RdBu_r", vmin=-torque_scale, vmax=torque_scale)
    ax.set_aspect("equal")
    ax.set_title(f"{term}: total torque {np.sum(disc.area * torque):+.2e}")
    ax.set_xlabel("x (m)")
axes[0].set_ylabel("y (m)")
fig.colorbar(shown, ax=axes, label="torque per unit mass (r x Pi)_z  (m^2/s^2)", shrink=0.85)

# %% [markdown]
# MCGVT's torque is zero on every particle (white). Morris' sits on the
# two outer rings: inside, its discrete Laplacian of the linear velocity is
# nearly zero, as it should be, but at the free edge the missing neighbours
# make the sum act as if the fluid outside were at rest, and the edge is
# braked. Takeda's does the same, less strongly. The total, printed above
# each panel (per unit density), is the rate at which $L$ changes at the
# start; summed pair by pair, as in the identity above, it is
# $\mu\Omega\sum_{a,b} m_a V_b F_{ab} r_{ab}^2$, negative term by term
# (exercise 1 turns it into a rate).
#
# ## Running the free disc
#
# The rigid-rotation scene (`sphref.scenes.rigid_rotation`) with no boundary
# rows is a free disc. `delta_rho = 0` starts it at the reference density, so
# the pressure adds no outward push at the free edge; the run is driven by
# `sphref.scenes.simulation`, and `sphref.diagnostics.summary` measures $L$
# and $K$ at each output time (nothing is written to disk).

# %%
params = {
    term: rigid_rotation.Params(
        viscous_term=term,
        n_rings=N_RINGS,
        boundary_rows=0,
        nu=NU,
        delta_rho=0.0,
        end_time=END_TIME,
        output_interval=END_TIME / 40,
    )
    for term in TERMS
}


def run(scene_name, p):
    """Run a scene in memory; returns the diagnostics rows (dicts) at each output time."""
    setup = scenes.prepare(scenes.get(scene_name), p)
    simulation = scenes.simulation(setup, p)
    n_outputs = round((p.end_time - setup.start_time) / p.output_interval)
    times = setup.start_time + p.output_interval * np.arange(n_outputs + 1)
    rows = []

    def record(sim):
        rows.append({"t": sim.t, **diagnostics.summary(sim.particles, setup.frame)})

    result = simulation.run(p.end_time, times, record)
    if not result.ok:
        raise RuntimeError(f"{scene_name} blew up: {result.blow_up}")  # reported, never hidden
    return {key: np.array([row[key] for row in rows]) for key in rows[0]}


series = {term: run("rigid-rotation", p) for term, p in params.items()}

fig, (ax_l, ax_k) = plt.subplots(1, 2, figsize=(11, 4))
for term, s in series.items():
    ax_l.plot(s["t"], s["angular_momentum"] / s["angular_momentum"][0] - 1.0, label=term)
    ax_k.plot(s["t"], s["kinetic_energy"] / s["kinetic_energy"][0] - 1.0, label=term)
ax_l.set_ylabel("L(t) / L(0) - 1")
ax_k.set_ylabel("K(t) / K(0) - 1")
for ax in (ax_l, ax_k):
    ax.set_xlabel("t (s)")
    ax.grid(True, alpha=0.3)
    ax.legend(loc="lower left")
ax_l.set_title("angular momentum of the free disc")
ax_k.set_title("kinetic energy of the free disc")
fig.tight_layout()

# %% [markdown]
# ## The numbers
#
# On the plot MCGVT's line is flat at zero; on a logarithmic scale its
# drift is round-off:

# %%
fig, ax = plt.subplots(figsize=(6, 3.6))
for term, s in series.items():
    drift = np.abs(s["angular_momentum"] / s["angular_momentum"][0] - 1.0)
    ax.semilogy(s["t"][1:], np.maximum(drift[1:], 1e-17), label=term)
    print(
        f"{term:<9} largest relative change: L {drift.max():.3g}, "
        f"K {np.abs(s['kinetic_energy'] / s['kinetic_energy'][0] - 1).max():.3g}"
    )
ax.axhline(np.finfo(float).eps, color="grey", ls=":", lw=0.8, label="machine epsilon")
ax.set_xlabel("t (s)")
ax.set_ylabel("|L(t) / L(0) - 1|")
ax.legend(loc="center right")
fig.tight_layout()

# %% [markdown]
# ## Exercises
#
# Put your number in place of `None` and run the cell after the list.
#
# 1. **Morris' spin-down rate.** Sum Morris' pair torques
#    $\tfrac12\sum_{a,b} m_a m_b\,2\mu F_{ab}\Omega r_{ab}^2/\rho^2$ using the
#    first-moment condition of `kernel_consistency.py`
#    ($\sum_b V_b F_{ab}\, r_{ab}^2 = -\operatorname{tr}\mathsf M_1 = -2$ for an
#    interior particle) to find $dL/dt$ in terms of $\nu$, $\Omega$ and the
#    mass $M$; with $L = \tfrac12 M R^2\Omega$, give $d\ln L/dt$ for the
#    default run. The check compares with the measured initial slope (to
#    30 %: the particles near the free edge, with part of their support
#    empty, are braked less).
# 2. **Energy against momentum.** For a rigid rotation $K = L\Omega/2$ and
#    $L = I\Omega$. At $t = 0$, what is $(d\ln K/dt)/(d\ln L/dt)$ for Morris?
#    The check reads both slopes off the run (to 5 %).


# %%
def check(name, answer, computed, rel_tol=1e-3):
    """Compare an answer with the value the code computes (printed only once answered)."""
    if answer is None:
        print(f"{name}: not answered yet — replace None above and run this cell again")
    elif math.isclose(answer, computed, rel_tol=rel_tol):
        print(f"{name}: right ({answer:.6g})")
    else:
        print(f"{name}: {answer:.6g} is not it yet (off by {answer / computed - 1:+.1%})")


answer_1 = None  # d ln L / dt at t = 0 for Morris (1/s)
answer_2 = None  # (d ln K/dt) / (d ln L/dt) at t = 0 for Morris

morris = series["morris"]
slope_l = math.log(morris["angular_momentum"][1] / morris["angular_momentum"][0]) / morris["t"][1]
slope_k = math.log(morris["kinetic_energy"][1] / morris["kinetic_energy"][0]) / morris["t"][1]
check("exercise 1", answer_1, slope_l, rel_tol=0.3)
check("exercise 2", answer_2, slope_k / slope_l, rel_tol=0.05)

# %% [markdown]
# ## Checks
#
# The claims above, checked (the test suite runs this cell).

# %%
drift = {
    term: np.abs(s["angular_momentum"] / s["angular_momentum"][0] - 1.0).max() for term, s in series.items()
}
energy = {
    term: np.abs(s["kinetic_energy"] / s["kinetic_energy"][0] - 1.0).max() for term, s in series.items()
}
# MCGVT to round-off (L ~ 1, sums of ~1e4 pair torques in float64); Morris and Takeda visibly
assert drift["monaghan"] < 1e-12, drift
assert drift["morris"] > 1e-2 and drift["takeda"] > 1e-3, drift
# MCGVT's energy changes only through the pressure's small work (no viscous dissipation);
# Morris loses energy at twice the rate it loses angular momentum
assert energy["monaghan"] < 0.1 * energy["morris"], energy
assert math.isclose(slope_k / slope_l, 2.0, rel_tol=0.05), slope_k / slope_l
# the estimate of exercise 1, d ln L/dt = -4 nu / R^2, holds to 30 %
assert math.isclose(slope_l, -4 * NU, rel_tol=0.3), slope_l
print("all checks hold")
