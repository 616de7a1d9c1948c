# ---
# jupyter:
#   jupytext:
#     formats: py:percent
#     text_representation:
#       extension: .py
#       format_name: percent
# ---

# %% [markdown]
# # Rigid rotation and the wall: fixed or moving boundary particles
#
# A disc of fluid turning as a solid body inside a wall that turns with it
# is the simplest flow with an exact answer, $\mathbf v = \Omega\hat z\times\mathbf r$,
# and the first test of the paper (§5.3, Tables II–IV). Nothing should
# happen: no viscous stress, no change in time. What WCSPH makes of it
# depends on three things this notebook takes apart: the pressure the
# rotation needs, the viscous term, and how the wall is built — boundary
# particles that stay where they are while carrying the wall's velocity
# (*fixed*, the paper's fb) or that turn with the wall (*moving*, mpb).
#
# Reading time: about 10 minutes; it runs in about fifteen seconds and draws
# 2 figures. Open it in Jupyter (`jupytext --to ipynb notebooks/rigid_rotation_wall.py`)
# or read the rendered page (`python notebooks/render.py`).

# %% tags=["parameters"]
# Parameters: the paper's runs are N_RINGS = 22, 44, 88 to END_TIME = 4 pi (minutes to hours);
# the cost grows like N_RINGS^3 (particles x steps).
import math

N_RINGS = 10  # fluid rings (radius 1, dr = 1 / N_RINGS, h = 1.33 dr)
END_TIME = math.pi  # half a turn (s)
TERMS = ("monaghan", "morris")
SOUND_SPEED = 10.0  # c (m/s): ten times the fastest fluid speed, Omega R = 1

# %% [markdown]
# ## What the rotation needs: a pressure gradient
#
# In the rotating disc every particle accelerates towards the centre at
# $\Omega^2 r$, and only a pressure gradient can supply it:
# $$\frac{dp}{dr} = \rho\,\Omega^2 r \quad\Rightarrow\quad p(r) = p(0) + \tfrac12\rho\,\Omega^2 r^2 .$$
# Weakly compressible SPH gets pressure from density through the Tait
# equation $p = (\rho_{ref}c^2/\gamma)((\rho/\rho_{ref})^\gamma - 1)$, so
# $dp \approx c^2 d\rho$ and the disc needs a density that rises outward by
# $\Delta\rho/\rho \approx \Omega^2 r^2/(2c^2)$ — half a per cent at the rim
# for $c = 10$. The run starts from uniform density $\rho_0 = \rho_{ref} + 0.02$
# (the paper's Table II), so the fluid is not in balance: it settles by
# sending radial sound waves across the disc, and those waves are velocity
# errors.
#
# ## What is measured: eq. 23
#
# The paper's relative error of each particle,
# $$RE = \frac{\sqrt{v_r^2 + (v_\theta - \Omega r)^2}}{\Omega r},$$
# divides by the exact speed, so a small absolute error near the centre
# reads as a large RE (`sphref.diagnostics.rotation_error`; the particle
# that starts at the centre is left out).
#
# ## The wall
#
# Three rings of boundary particles outside the fluid take part in every
# sum with their prescribed velocity $\Omega r$, which imposes no-slip, and
# keep their start density. A *fixed* wall keeps its particles in place: the
# fluid slides past a wall whose particles never move, although they carry
# the wall's velocity. A *moving* wall turns its particles with the fluid,
# so fluid and wall keep their relative positions, as in a real solid-body
# rotation (`sphref.boundaries`).

# %%
import matplotlib.pyplot as plt
import numpy as np

from sphref import diagnostics, scenes
from sphref.scenes import rigid_rotation
from sphref.study import paper

SNAPSHOT_TIME = math.pi / 2  # a quarter turn: where the particles are drawn


def run(p):
    """Run the rigid rotation in memory: diagnostics and the density of each
    ring at each output time, the particles at the start, at SNAPSHOT_TIME
    and at the end."""
    setup = scenes.prepare(scenes.get("rigid-rotation"), p)
    simulation = scenes.simulation(setup, p)
    n_outputs = round(p.end_time / p.output_interval)
    times = np.append(p.output_interval * np.arange(n_outputs + 1), SNAPSHOT_TIME)
    rows, snapshots = [], {}

    def record(sim):
        fluid = sim.particles.fluid
        r = np.hypot(sim.particles.x[fluid], sim.particles.y[fluid])
        ring = np.clip(np.searchsorted(setup.frame.profile_edges, r) - 1, 0, p.n_rings)
        ring_density = np.bincount(ring, weights=sim.particles.rho[fluid], minlength=p.n_rings + 1)
        ring_density /= np.bincount(ring, minlength=p.n_rings + 1)
        rows.append(
            {"t": sim.t, "ring_density": ring_density, **diagnostics.summary(sim.particles, setup.frame)}
        )
        if min(abs(sim.t - t) for t in (0.0, SNAPSHOT_TIME, p.end_time)) < 1e-9:
            snapshots[round(sim.t, 9)] = sim.particles.copy()

    result = simulation.run(p.end_time, np.unique(times), record)
    if not result.ok:
        raise RuntimeError(f"the run blew up: {result.blow_up}")  # reported, never hidden
    series = {key: np.array([row[key] for row in rows]) for key in rows[0]}
    return series, snapshots, setup.frame, result


runs = {}
for term in TERMS:
    for kind in ("fixed", "moving"):
        params = rigid_rotation.Params(
            viscous_term=term,
            n_rings=N_RINGS,
            boundary_kind=kind,
            sound_speed=SOUND_SPEED,
            end_time=END_TIME,
            output_interval=END_TIME / 64,
        )
        runs[(term, kind)] = run(params)
        print(
            f"{term:<9} {kind:<7} {runs[(term, kind)][3].steps} steps, "
            f"max RE at the end {runs[(term, kind)][0]['max_relative_error'][-1]:.3g}"
        )

# %% [markdown]
# ## Watch: where the particles go
#
# The particles that start on the positive $x$ axis are drawn red, and so
# are a few boundary particles that start there too. A quarter turn
# later the fluid has turned by $\Omega t$; the fixed wall has not moved,
# the moving one has turned with the fluid.

# %%
fig, axes = plt.subplots(1, 2, figsize=(10, 5), layout="constrained")
for ax, kind in zip(axes, ("fixed", "moving"), strict=True):
    series, snapshots, frame, _ = runs[(TERMS[0], kind)]
    start = snapshots[0.0]
    on_axis = (np.abs(start.y) < 1e-9) & (start.x > 0)
    p = snapshots[round(SNAPSHOT_TIME, 9)]
    fluid, boundary = p.fluid, p.boundary
    ax.scatter(p.x[fluid], p.y[fluid], s=6, color="C0", label="fluid")
    ax.scatter(p.x[boundary], p.y[boundary], s=6, color="0.6", label="boundary (wall)")
    ax.scatter(p.x[on_axis], p.y[on_axis], s=22, color="C3", label="started on the x axis")
    angle = SNAPSHOT_TIME
    ax.plot(
        [0, 1.4 * math.cos(angle)], [0, 1.4 * math.sin(angle)], "k:", lw=0.8, label="exact: turned by Omega t"
    )
    ax.set_aspect("equal")
    ax.set_title(f"{kind} wall, t = {SNAPSHOT_TIME:.2f} s ({TERMS[0]})")
    ax.set_xlabel("x (m)")
axes[0].set_ylabel("y (m)")
fig.legend(*axes[1].get_legend_handles_labels(), loc="lower center", ncol=4, fontsize=9, frameon=False)
fig.get_layout_engine().set(rect=(0, 0.06, 1, 0.94))

# %% [markdown]
# ## Show and measure: the error in time and along the radius

# %%
fig, (ax_t, ax_v, ax_rho) = plt.subplots(1, 3, figsize=(15, 4.2))
styles = {"fixed": "-", "moving": "--"}
for (term, kind), (series, snapshots, _, _) in runs.items():
    colour = f"C{TERMS.index(term)}"
    ax_t.semilogy(
        series["t"], series["max_relative_error"], styles[kind], color=colour, label=f"{term}, {kind}"
    )
    end = snapshots[round(END_TIME, 9)]
    r, v_r, v_theta = diagnostics.polar_velocity(end.x, end.y, end.vx, end.vy)
    fluid = end.fluid[r[end.fluid] > 0]
    ax_v.plot(
        r[fluid],
        v_theta[fluid] / r[fluid] - 1.0,
        ".",
        ms=2,
        color=colour,
        alpha=0.6 if kind == "fixed" else 0.3,
        label=f"{term}, {kind}",
    )
    if term == TERMS[0] and kind == "fixed":
        late = series["t"] >= END_TIME / 2
        ring_radius = np.arange(N_RINGS + 1) / N_RINGS
        for row in series["ring_density"][late]:
            ax_rho.plot(ring_radius, row, "-", color="C0", lw=0.5, alpha=0.25)
        mean_density = series["ring_density"][late].mean(axis=0)
        ax_rho.plot(ring_radius, mean_density, "o", color="C0", label="mean over the second half of the run")
ax_t.set_ylim(1e-4, 2.0)
ax_t.set_xlabel("t (s)")
ax_t.set_ylabel("max RE over the fluid (eq. 23)")
ax_t.set_title("largest relative error in time")
ax_t.legend(fontsize=8)
ax_v.axhline(0.0, color="k", lw=0.8)
ax_v.set_xlabel("r (m)")
ax_v.set_ylabel("v_theta / (Omega r) - 1")
ax_v.set_title(f"angular velocity error at t = {END_TIME:.2f} s")
ax_v.set_ylim(-0.15, 0.05)
ax_v.legend(fontsize=8, markerscale=4, loc="lower right")
# the balance, fitted: rho = rho(0) + b r^2, against b = rho(0) Omega^2 / (2 c^2)
curvature, rho_centre = np.polyfit(ring_radius**2, mean_density, 1)
r_line = np.linspace(0.0, 1.0, 50)
ax_rho.plot(
    r_line,
    rho_centre * (1 + r_line**2 / (2 * SOUND_SPEED**2)),
    "k-",
    label="balance: rho(0) (1 + Omega^2 r^2 / 2c^2)",
)
ax_rho.set_xlabel("r (m)")
ax_rho.set_ylabel("density (kg/m^2)")
ax_rho.set_title(f"ring densities ({TERMS[0]}, fixed; thin: each output)")
ax_rho.legend(fontsize=8, loc="upper left")
fig.tight_layout()

# %%
print(f"max RE at t = {END_TIME:.2f} s and where (nr = {N_RINGS}):")
for (term, kind), (series, _, _, _) in runs.items():
    print(
        f"  {term:<9} {kind:<7} {series['max_relative_error'][-1]:.3g} at r = {series['max_relative_error_r'][-1]:.3f}"
    )
print("the paper's Table II (nr = 22, t = 4 pi, Tait, delta_rho = 0.02), for scale:")
for row in paper.TABLE_II:
    if row.n_rings == 22 and row.model in TERMS:
        print(
            f"  {row.model:<9} {row.boundary:<7} {row.max_relative_error:.3g} at r = {row.radius_of_max:.3f}"
        )

# %% [markdown]
# What to read off:
#
# * The settling of the pressure is the large early error: the first
#   sound waves give RE of tens of per cent on the innermost ring, which
#   then decays.
# * MCGVT ends below $10^{-2}$, Morris ten times higher: MCGVT is
#   exactly zero for a rigid rotation (`viscous_terms.py`), Morris' discrete
#   Laplacian of the rotation is not, and on the rings its error brakes the
#   inner fluid — the angular-velocity profile sags near the centre.
# * The wall kind hardly matters for these numbers, as in the paper's
#   Table II (fb and mpb agree to two or three digits): the error lives at
#   the centre, far from the wall.
# * Averaged over the second half of the run, the ring densities rise
#   outward as the balance requires, with ring-to-ring steps of a few
#   $10^{-3}$ on top: the pressure gradient's particle sum is not exact on
#   rings (`kernel_consistency.py`), so the fluid settles where the
#   *discrete* forces balance. The thin lines (each output) show what is
#   left of the sound waves.
#
# ## Exercises
#
# Put your number in place of `None` and run the cell after the list.
#
# 1. **The pressure balance.** Predict $\rho(R) - \rho(0)$ at the fluid's
#    rim $R = 1$ for the default run. The check fits $\rho(0) + b r^2$ to
#    the ring densities of the MCGVT run with the fixed wall, averaged over
#    the second half of the run (to 30 %: the sound waves are still there).
# 2. **The cost of a turn.** The time step is limited by sound,
#    $dt = 0.125\,h/c$ (`sphref.integrator`). Predict the number of steps of
#    one run (the output times shorten a few steps; to 3 %).


# %%
def check(name, answer, computed, rel_tol=1e-3):
    """Compare an answer with the value the code computes (printed only once answered)."""
    if answer is None:
        print(f"{name}: not answered yet — replace None above and run this cell again")
    elif math.isclose(answer, computed, rel_tol=rel_tol):
        print(f"{name}: right ({answer:.6g})")
    else:
        print(f"{name}: {answer:.6g} is not it yet (off by {answer / computed - 1:+.1%})")


answer_1 = None  # rho(R) - rho(0) (kg/m^2)
answer_2 = None  # number of steps of one run

check("exercise 1", answer_1, curvature * 1.0**2, rel_tol=0.3)  # b R^2, from the fit above
check("exercise 2", answer_2, runs[(TERMS[0], "fixed")][3].steps, rel_tol=0.03)

# %% [markdown]
# ## Checks
#
# The claims above, checked (the test suite runs this cell).

# %%
final = {key: value[0]["max_relative_error"][-1] for key, value in runs.items()}
# MCGVT ends well below Morris, for either wall
for kind in ("fixed", "moving"):
    assert final[("monaghan", kind)] < 0.3 * final[("morris", kind)], final
# the wall kind changes the final max RE by less than 10 %
for term in TERMS:
    assert abs(final[(term, "fixed")] / final[(term, "moving")] - 1.0) < 0.1, final
# the density rises outward by the balance's Omega^2 R^2 / (2 c^2) to 30 %
assert math.isclose(curvature, rho_centre / (2 * SOUND_SPEED**2), rel_tol=0.3), curvature
# exercise 2: the sound limit binds, END_TIME / (0.125 h / c) steps plus a few to land on outputs
sound_limited = END_TIME / (0.125 * rigid_rotation.H_OVER_DR / N_RINGS / SOUND_SPEED)
assert math.isclose(runs[(TERMS[0], "fixed")][3].steps, sound_limited, rel_tol=0.03)
print("all checks hold")
