# ---
# jupyter:
#   jupytext:
#     formats: py:percent
#     text_representation:
#       extension: .py
#       format_name: percent
# ---

# %% [markdown]
# # The tensile instability and the background pressure
#
# Weakly compressible SPH computes pressure from density, and its pressure
# force between two particles is a pair force along the line joining them.
# When the pressure is negative — the fluid is in tension — that force
# pulls neighbours together, and on the usual kernels it pulls them into
# pairs and clumps: the *tensile instability*. The cure every WCSPH code
# uses is a positive background pressure, set here by the start density
# $\rho_0 = \rho_{ref} + \Delta\rho$ and the equation of state. This
# notebook derives when a particle arrangement is unstable, watches the
# instability happen in the rotating disc (the paper's Table III), and maps
# where it appears against $\Delta\rho$, the equation of state and $h/dx$ —
# and what a wall thinner than the kernel support adds to the map.
#
# Reading time: about 15 minutes; it runs in about a minute and draws
# 3 figures. Open it in Jupyter (`jupytext --to ipynb notebooks/tensile_instability.py`)
# or read the rendered page (`python notebooks/render.py`).

# %% tags=["parameters"]
# Parameters: the paper's Table III is nr = 22, 44, 88 to t = 4 pi; cost ~ N_RINGS^3 x cases.
import math

N_RINGS = 10  # fluid rings of the disc (radius 1)
END_TIME = 2.0  # s (a third of a turn: the pairs form within it)
DELTA_RHO = (-0.01, 0.0, 0.01, 0.02)  # start density offsets of the map (kg/m^2)
H_OVER_DX = (1.0, 1.33, 2.0)  # smoothing lengths of the map
TERM = "monaghan"  # MCGVT: exact for rigid rotation, so every error here is the pressure's
THIN_WALL_ROWS = 3  # the paper's wall, run again at h = 2 dx (where 6 rows fill the support)

# %% [markdown]
# ## 1. Why tension makes particles pair
#
# The pressure part of the momentum equation,
# $$\frac{d\mathbf v_a}{dt} = -\sum_b m_b\Big(\frac{P_a}{\rho_a^2} + \frac{P_b}{\rho_b^2}\Big)\nabla_a W_{ab},
#   \qquad \nabla_a W_{ab} = W'(r_{ab})\,\hat{\mathbf r}_{ab},$$
# is a sum of central pair forces. In a uniform state ($P_a = P_b = P$) the
# force of $b$ on $a$ is $-(2mP/\rho^2)\,W'(r)\,\hat{\mathbf r}_{ab}$; since
# $W' < 0$ it pushes the pair apart when $P > 0$ and pulls it together when
# $P < 0$. Stability asks what happens when $a$ moves a little, $\xi$,
# towards $b$: the repulsion changes by $(2mP/\rho^2)\,W''(r)\,\xi$. It must
# grow for the arrangement to resist, so a neighbour at distance $r$ is stable when
# $$P\,W''(r) > 0 .$$
# (This is the one-neighbour form of Swegle's criterion.) For the Gaussian,
# $W'' = (4r^2/h^4 - 2/h^2)\,W$, which changes sign at $r = h/\sqrt2 = 0.707h$.
# At the paper's $h = 1.33\,dx$ the nearest neighbours sit at $dx = 0.75h$,
# just beyond that point, where $W'' > 0$: positive pressure is stable and
# negative pressure is not. At $h = 2\,dx$ the nearest neighbours sit at
# $0.5h$, where $W'' < 0$, and it is the other way round for them — but the
# next neighbours, at $\sqrt2\,dx$ and $2\,dx$, see $W'' > 0$, so the whole
# neighbourhood decides. The map below measures it.
#
# ## 2. Where the pressure comes from
#
# The Tait equation (eq. 8), $P = (\rho_{ref}c^2/\gamma)\big((\rho/\rho_{ref})^\gamma - 1\big)$
# with $\gamma = 7$, is zero at $\rho_{ref}$. Starting at
# $\rho_0 = \rho_{ref} + \Delta\rho$ gives the fluid a background pressure
# $P_0 \approx c^2\Delta\rho$. A flow that needs low pressure somewhere
# — the centre of the rotating disc, $P(r) = P(0) + \tfrac12\rho\Omega^2 r^2$ —
# goes into tension there unless $P_0$ is large enough. The linear equation
# of state (eq. 22), $P = c^2\rho$, has the huge background $c^2\rho_{ref}$
# and is never in tension; but the pressure gradient's particle sum is not
# exact (`kernel_consistency.py`), and its error grows with the background
# pressure, so too much of it costs accuracy.

# %%
import matplotlib.pyplot as plt
import numpy as np
from scipy import integrate, optimize
from scipy.spatial import cKDTree

from sphref import diagnostics, eos, kernel, scenes
from sphref.scenes import rigid_rotation
from sphref.study import paper

h = 1.0
r = np.linspace(0.0, 3.0, 301)
w = kernel.value(r, h)
second_derivative = kernel.hessian(r, np.zeros_like(r), h)[0]  # d^2W/dx^2 on the x axis = W''(r)
fig, (ax_w, ax_p) = plt.subplots(1, 2, figsize=(11, 3.8))
ax_w.plot(r, w * math.pi, label=r"$\pi h^2 W$")
ax_w.plot(r, second_derivative * math.pi, label=r"$\pi h^4 W''$")
ax_w.axhline(0.0, color="k", lw=0.6)
for ratio, colour in zip(H_OVER_DX, ("C3", "C2", "C4"), strict=True):
    ax_w.axvline(1.0 / ratio, color=colour, ls=":", label=f"nearest neighbour at h = {ratio} dx")
ax_w.set_xlabel("r / h")
ax_w.set_ylabel("kernel and its second derivative (scaled)")
ax_w.set_title("where W'' changes sign: r = h / sqrt(2)")
ax_w.legend(fontsize=8)
density = np.linspace(0.98, 1.04, 200)
for key in ("tait", "tait-gamma1"):  # linear: P = c^2 rho = 100 here, off the scale
    ax_p.plot(density, eos.make(key, 10.0).pressure(density), label=key)
for offset in DELTA_RHO:
    ax_p.axvline(1.0 + offset, color="0.7", lw=0.6)
ax_p.axhline(0.0, color="k", lw=0.6)
ax_p.set_ylim(-3, 5)
ax_p.set_xlabel("density (kg/m^2); grey: the start densities of the map")
ax_p.set_ylabel("pressure (Pa m, 2D), c = 10 m/s")
ax_p.set_title("Tait (gamma 7) and gamma 1; linear P = c^2 rho = 100 is off the scale", fontsize=10)
ax_p.legend(fontsize=8)
fig.tight_layout()

# %% [markdown]
# ## 3. Watch it happen, and map it
#
# The rotating disc of `rigid_rotation_wall.py` (MCGVT, which is exact for
# a rigid rotation, so every error here comes from the pressure), run for
# a third of a turn at each start density and smoothing length of the map, and
# with the other two equations of state. Every case has a wall that fills
# the kernel support, `ceil(3 h / dx)` rows (`scenes.min_wall_rows`: 3 at
# $h = dx$, 4 at $1.33\,dx$, 6 at $2\,dx$; a scene refuses a thinner one
# unless `allow_thin_wall`). The $h = 2\,dx$ cases run once more with the
# paper's three rows, allowed thin: a fluid particle at the wall then finds
# no neighbours in the outer half of its support. Each case is judged by
# what it ends as:
#
# * **blew up** — a blow-up check of the solver stopped it (density band,
#   non-finite values, a particle escaping, kinetic energy growth);
# * **paired** — it finished, but some fluid particles have closed to less
#   than half a spacing of a neighbour: the tensile instability;
# * **inaccurate** — finished unpaired, but eq. 23's max RE at the end is
#   above 5 %;
# * **stable** — none of these.
#
# At the scale of the paper's studies the sweep machinery of `sphref sweep`
# makes such maps (`sphref sweep stability --quick --out DIR`, then
# `sphref chart stability DIR`); here a loop over direct runs of the scene,
# in memory, does the same at a small size.

# %%
PAIRED_BELOW = 0.5  # nearest-neighbour distance, in spacings, that counts as paired
INACCURATE_ABOVE = 0.05  # eq. 23 max RE at the end


def nearest_neighbour(particles, spacing):
    """The smallest distance between two fluid particles, in units of the spacing."""
    fluid = particles.fluid
    points = np.column_stack((particles.x[fluid], particles.y[fluid]))
    distance, _ = cKDTree(points).query(points, k=2)
    return float(distance[:, 1].min() / spacing)


def run_case(**options):
    """One disc run, with the wall that fills the kernel support unless ``options`` set the rows."""
    rows = scenes.min_wall_rows(options.get("h_over_dx", 1.33))
    p = rigid_rotation.Params(
        viscous_term=TERM,
        n_rings=N_RINGS,
        end_time=END_TIME,
        output_interval=END_TIME / 16,
        **{"boundary_rows": rows, **options},
    )
    setup = scenes.prepare(scenes.get("rigid-rotation"), p)
    simulation = scenes.simulation(setup, p)
    spacing = 1.0 / N_RINGS
    history = []

    def record(sim):
        history.append(
            (
                sim.t,
                nearest_neighbour(sim.particles, spacing),
                diagnostics.summary(sim.particles, setup.frame)["max_relative_error"],
            )
        )

    result = simulation.run(p.end_time, p.output_interval * np.arange(17), record)
    t, closest, rotation_error = (np.array(column) for column in zip(*history, strict=True))
    if not result.ok:
        verdict = "blew up"
    elif closest[-1] < PAIRED_BELOW:
        verdict = "paired"
    elif rotation_error[-1] > INACCURATE_ABOVE:
        verdict = "inaccurate"
    else:
        verdict = "stable"
    return {
        "verdict": verdict,
        "t": t,
        "closest": closest,
        "re": rotation_error,
        "particles": simulation.particles,
        "result": result,
    }


cases = {}
for ratio in H_OVER_DX:
    for offset in DELTA_RHO:
        cases[("tait", offset, ratio)] = run_case(delta_rho=offset, h_over_dx=ratio)
for key in ("tait-gamma1", "linear"):
    cases[(key, 0.0 if key == "linear" else 0.02, 1.33)] = run_case(
        eos=key, delta_rho=0.0 if key == "linear" else 0.02, h_over_dx=1.33
    )
thin = {  # h = 2 dx with the paper's three rows: thinner than the support's six
    offset: run_case(delta_rho=offset, h_over_dx=2.0, boundary_rows=THIN_WALL_ROWS, allow_thin_wall=True)
    for offset in DELTA_RHO
}
for offset, case in thin.items():
    print(
        f"{'tait':<12} delta_rho {offset:+.2f}  h/dx 2.00, thin wall ({THIN_WALL_ROWS} rows): "
        f"{case['verdict']:<10} closest pair {case['closest'][-1]:.2f} dr, max RE {case['re'][-1]:.3g}"
    )
for (key, offset, ratio), case in cases.items():
    end = case["result"]
    print(
        f"{key:<12} delta_rho {offset:+.2f}  h/dx {ratio:4.2f}: {case['verdict']:<10} "
        f"closest pair {case['closest'][-1]:.2f} dr, max RE {case['re'][-1]:.3g}"
        + ("" if end.ok else f"  ({end.blow_up.reason} at t = {end.blow_up.time:.2f})")
    )

# %%
fig, axes = plt.subplots(1, 4, figsize=(16, 4.4), layout="constrained")
watched = [("tait", offset, 1.33) for offset in (0.02, 0.0, -0.01)]
for ax, key in zip(axes[:3], watched, strict=True):
    particles = cases[key]["particles"]
    fluid = particles.fluid
    ax.scatter(particles.x[particles.boundary], particles.y[particles.boundary], s=4, color="0.7")
    ax.scatter(particles.x[fluid], particles.y[fluid], s=6, color="C0")
    ax.set_xlim(-0.6, 0.6)
    ax.set_ylim(-0.6, 0.6)
    ax.set_aspect("equal")
    ax.set_xlabel("x (m)")
    ax.set_title(f"delta_rho = {key[1]:+.2f}, t = {END_TIME:.2f} s\n{cases[key]['verdict']}", fontsize=10)
axes[0].set_ylabel("y (m) (the centre of the disc)")
for key in watched:
    axes[3].plot(cases[key]["t"], cases[key]["closest"], "o-", ms=3, label=f"delta_rho = {key[1]:+.2f}")
axes[3].axhline(PAIRED_BELOW, color="k", ls=":", lw=0.8, label="paired below")
axes[3].set_xlabel("t (s)")
axes[3].set_ylabel("closest pair of fluid particles / dr")
axes[3].set_title("the pairs forming")
axes[3].legend(fontsize=8)

# %% [markdown]
# With $\Delta\rho = 0.02$ the rings stay rings. With $\Delta\rho = 0$ the
# disc's centre goes into tension as the pressure settles, and the inner
# rings pair up within a fraction of a turn — what the paper reports for
# its Table III. With $\Delta\rho = -0.01$ the whole disc is in tension and
# the particles clump everywhere. The solver's blow-up checks do not catch
# this: nothing diverges, the answer is just wrong. The map over the
# parameters:

# %%
marks = {"stable": ("o", "C2"), "inaccurate": ("s", "C1"), "paired": ("X", "C3"), "blew up": ("*", "k")}
fig, (ax_map, ax_eos) = plt.subplots(1, 2, figsize=(12, 4.4), gridspec_kw={"width_ratios": (3, 1.4)})
THIN_ROW = 2.6  # where the thin-wall row sits on the map's h/dx axis
rows_on_map = [(o, r, c) for (k, o, r), c in cases.items() if k == "tait"]
rows_on_map += [(o, THIN_ROW, c) for o, c in thin.items()]
for offset, y, case in rows_on_map:
    marker, colour = marks[case["verdict"]]
    ax_map.scatter(offset, y, marker=marker, color=colour, s=160)
    ax_map.annotate(
        f"{case['re'][-1]:.2g}",
        (offset, y),
        textcoords="offset points",
        xytext=(0, -20),
        ha="center",
        fontsize=8,
    )
eos_cases = [("tait", 0.02, 1.33), ("tait-gamma1", 0.02, 1.33), ("linear", 0.0, 1.33)]
for index, key in enumerate(eos_cases):
    marker, colour = marks[cases[key]["verdict"]]
    ax_eos.scatter(index, 0, marker=marker, color=colour, s=160)
    ax_eos.annotate(
        f"{cases[key]['re'][-1]:.2g}",
        (index, 0),
        textcoords="offset points",
        xytext=(0, -20),
        ha="center",
        fontsize=8,
    )
ax_map.set_xticks(DELTA_RHO)
ax_map.set_yticks(
    [*H_OVER_DX, THIN_ROW], [f"{r:g}" for r in H_OVER_DX] + [f"2, thin wall ({THIN_WALL_ROWS} rows)"]
)
ax_map.axhline(0.5 * (H_OVER_DX[-1] + THIN_ROW), color="0.6", lw=0.8, ls="--")
ax_map.set_xlabel("start density offset delta_rho (kg/m^2), Tait")
ax_map.set_ylabel("h / dx (wall: ceil(3 h/dx) rows, or thin)")
ax_map.set_title(
    f"{paper.PAPER_NAMES[TERM]}, rigid rotation, nr = {N_RINGS}, t = {END_TIME:.2f} s "
    "(number: max RE at the end)"
)
ax_map.margins(0.15)
ax_eos.set_xticks(range(len(eos_cases)), [f"{k}\ndelta_rho {o:g}" for k, o, _ in eos_cases], fontsize=8)
ax_eos.set_yticks([])
ax_eos.set_xlim(-0.6, len(eos_cases) - 0.4)
ax_eos.set_title("the equation of state, h = 1.33 dx")
handles = [plt.Line2D([], [], marker=m, color=c, ls="", ms=10, label=name) for name, (m, c) in marks.items()]
fig.legend(handles=handles, loc="lower center", ncol=4, frameon=False)
fig.tight_layout(rect=(0, 0.08, 1, 1))

# %% [markdown]
# What to read off (at this small size; the built-in stability sweep
# checks it over more terms and resolutions):
#
# * At the paper's $h = 1.33\,dx$ a positive background ($\Delta\rho \ge 0.01$)
#   keeps the disc stable and $\Delta\rho \le 0$ pairs it, as the
#   one-neighbour criterion predicts; at $h = dx$ the same, less violently.
# * At $h = 2\,dx$ with a wall that fills the support (6 rows) a positive
#   background ($\Delta\rho \ge 0.01$) keeps the disc stable too, and
#   $\Delta\rho = 0$ leaves it inaccurate rather than paired. With the
#   paper's three rows the same cases end inaccurate (error above 5 %, the
#   closest particles at about $0.7\,dr$): that failure is the thin wall's,
#   not the tensile instability's — the outer half of the support of a
#   particle at the wall is empty.
# * The linear equation of state is never in tension, but its background
#   pressure of $c^2\rho_{ref}$ magnifies the pressure gradient's
#   discretisation error (the paper's Table IV).
# * The paper's Table III (Tait, $\Delta\rho = 0$) at $n_r = 22$, for scale:

# %%
for row in paper.TABLE_III:
    if row.n_rings == 22:
        print(
            f"  {paper.PAPER_NAMES[row.model]:<5} {row.boundary or '?':<7} max RE {row.max_relative_error:.4g} "
            f"at r = {row.radius_of_max:.4f}"
        )

# %% [markdown]
# ## Exercises
#
# Put your number in place of `None` and run the cell after the list.
#
# 1. **The sign change.** Give the $r/h$ at which the Gaussian's $W''$
#    changes sign.
# 2. **The background pressure.** Give the Tait pressure at
#    $\Delta\rho = 0.02$ for $c = 10$, $\gamma = 7$, $\rho_{ref} = 1$.
# 3. **Just enough background.** When the disc has settled, its density is
#    $\rho_c(1 + \Omega^2 r^2/(2c^2))$ while its mass, so its mean density
#    over the disc of radius $R$, is still $\rho_0$. For the centre to stay
#    out of tension ($\rho_c \ge \rho_{ref}$), how large must $\Delta\rho$ be
#    at least ($R = 1$, $\Omega = 1$, $c = 10$)? (Linearise in $\Omega^2R^2/c^2$.)


# %%
def check(name, answer, computed, rel_tol=1e-3):
    """Compare an answer with the value the code computes (printed only once answered)."""
    if answer is None:
        print(f"{name}: not answered yet — replace None above and run this cell again")
    elif math.isclose(answer, computed, rel_tol=rel_tol):
        print(f"{name}: right ({answer:.6g})")
    else:
        print(f"{name}: {answer:.6g} is not it yet (off by {answer / computed - 1:+.1%})")


answer_1 = None  # r / h where W'' = 0
answer_2 = None  # Tait pressure at delta_rho = 0.02 (Pa m)
answer_3 = None  # the smallest delta_rho (kg/m^2)

root = optimize.brentq(lambda s: float(kernel.hessian(s, 0.0, h)[0]), 0.3, 1.5)  # W''(r) = 0
check("exercise 1", answer_1, root)
check("exercise 2", answer_2, float(eos.make("tait", 10.0).pressure(np.array([1.02]))[0]))
# mean of rho_c (1 + r^2/(2c^2)) over the unit disc = rho_c (1 + 1/(4 c^2)); rho_c = rho_ref at the limit
mean_over_disc, _ = integrate.quad(lambda s: 2.0 * s * (1.0 + s * s / (2 * 10.0**2)), 0.0, 1.0)
check("exercise 3", answer_3, mean_over_disc - 1.0, rel_tol=0.01)

# %% [markdown]
# ## Checks
#
# The claims above, checked (the test suite runs this cell).

# %%
assert math.isclose(root, 1.0 / math.sqrt(2.0), rel_tol=1e-9), root
verdict = {key: case["verdict"] for key, case in cases.items()}
# at h = 1.33 dx: positive background stable, none or negative paired
assert verdict[("tait", 0.02, 1.33)] == "stable" and verdict[("tait", 0.01, 1.33)] == "stable", verdict
assert verdict[("tait", 0.0, 1.33)] == "paired" and verdict[("tait", -0.01, 1.33)] == "paired", verdict
# at h = 2 dx a wall filling the support (6 rows) keeps a positive background stable;
# the paper's three rows do not (inaccurate): the failure is the thin wall's
assert cases[("tait", 0.02, 2.0)]["particles"].boundary.size > thin[0.02]["particles"].boundary.size
assert verdict[("tait", 0.02, 2.0)] == "stable" and verdict[("tait", 0.01, 2.0)] == "stable", verdict
assert thin[0.02]["verdict"] != "stable" and thin[0.01]["verdict"] != "stable", thin
# the linear EOS: no pairing, but a larger error than Tait with delta_rho = 0.02
assert verdict[("linear", 0.0, 1.33)] != "paired", verdict
assert cases[("linear", 0.0, 1.33)]["re"][-1] > cases[("tait", 0.02, 1.33)]["re"][-1]
# the answers of exercises 2 and 3 follow from the derivations
assert math.isclose(
    float(eos.make("tait", 10.0).pressure(np.array([1.02]))[0]), 100 / 7 * (1.02**7 - 1), rel_tol=1e-12
)
assert math.isclose(mean_over_disc - 1.0, 1.0 / (4 * 10.0**2), rel_tol=1e-9)
print("all checks hold")
