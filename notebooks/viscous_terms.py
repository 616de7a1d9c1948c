# ---
# jupyter:
#   jupytext:
#     formats: py:percent
#     text_representation:
#       extension: .py
#       format_name: percent
# ---

# %% [markdown]
# # The four SPH viscous terms, derived and measured
#
# This notebook derives the viscous terms of the study (docs/equations.md#viscous-terms; the paper's
# eqs. 10–21) for the truncated Gaussian kernel, and then measures, with the
# code in `sphref.viscosity`, what each one approximates — on a lattice and
# on the paper's rings — and what each makes of a rigid rotation, which
# should feel no viscosity at all (the paper's Table I).
#
# Reading time: about 15 minutes; it runs in about ten seconds and draws 3 figures.
# Open it in Jupyter (`jupytext --to ipynb notebooks/viscous_terms.py`) or
# read the rendered page (`python notebooks/render.py`). The notebook
# before it, `kernel_consistency.py`, measures the kernel sums these terms
# are built from.

# %% tags=["parameters"]
# Parameters: lower SPACING to refine the layouts (cost ~ 1/SPACING^2).
SPACING = 0.05  # particle spacing of the lattice and the rings (disc of radius 1)
H_OVER_DX = 1.33  # the paper's smoothing length
TABLE_I_RINGS = 20  # rings of the initial-force picture (the paper's Table I: 10, 20, 30)

# %% [markdown]
# ## 1. The kernel and its derivatives
#
# The paper's kernel is a Gaussian cut at $3h$ and renormalised,
# $$W(r,h) = \frac{e^{-r^2/h^2}}{\pi h^2 (1 - e^{-9})}, \qquad r \le 3h .$$
# Because $\partial_r e^{-r^2/h^2} = -(2r/h^2) e^{-r^2/h^2}$, the gradient with
# respect to particle $a$ of $W_{ab} = W(|\mathbf r_a - \mathbf r_b|)$ is
# $$\nabla_a W_{ab} = -\frac{2}{h^2} W_{ab}\, \mathbf r_{ab},$$
# so $\mathbf r_{ab}\cdot\nabla_a W_{ab} / r^2 = -2W_{ab}/h^2$ is finite at
# $r = 0$: no $\eta^2$ regulariser is needed. Differentiating once more,
# $$\nabla^2 W = \Big(\frac{4r^2}{h^4} - \frac{4}{h^2}\Big) W, \qquad
#   \nabla\nabla W = \Big(\frac{4\,\mathbf r\mathbf r^T}{h^4} - \frac{2}{h^2} I\Big) W .$$

# %%
import math

import matplotlib.pyplot as plt
import numpy as np
from matplotlib.colors import LogNorm
from scipy import integrate

from sphref import kernel, layouts, viscosity
from sphref.study import initial_force, paper

h = 1.0
r = np.linspace(0.0, 3.5, 351)
fig, ax = plt.subplots(figsize=(6, 3.5))
ax.plot(r, kernel.value(r, h), label="$W$")
ax.plot(r, -kernel.gradient(r, np.zeros_like(r), h)[0], label=r"$|\nabla W|$")
ax.plot(r, kernel.laplacian(r, h), label=r"$\nabla^2 W$")
ax.axvline(kernel.support_radius(h), color="grey", lw=0.8, ls=":")
ax.set_xlabel("r / h")
ax.set_ylabel("value for h = 1 (m^-2, m^-3, m^-4)")
ax.set_title("the truncated Gaussian and its derivatives")
ax.legend()
fig.tight_layout()

# %% [markdown]
# ## 2. The terms, each in the form $\Pi_a = \sum_b m_b G_{ab}$, $G_{ba} = -G_{ab}$
#
# **Monaghan–Cleary–Gingold (MCGVT, eqs. 10–13).** From the artificial
# viscosity $\Pi_{ab} = -(\alpha h c/\rho_{ab})\, \mathbf v_{ab}\cdot\mathbf r_{ab}/r^2$
# with $\alpha h c = 8\nu$ in 2D:
# $$\Pi_a = \sum_b m_b \frac{8\nu}{\rho_{ab}} \frac{\mathbf v_{ab}\cdot\mathbf r_{ab}}{r^2}\nabla_a W_{ab}
#        = -\frac{16\nu}{h^2}\sum_b \frac{m_b}{\rho_{ab}} \frac{\mathbf v_{ab}\cdot\mathbf r_{ab}}{r^2} W_{ab}\mathbf r_{ab}.$$
# The pair force lies along $\mathbf r_{ab}$ (a central force): angular momentum
# is conserved, and for rigid rotation $\mathbf v_{ab}\cdot\mathbf r_{ab} = 0$ for
# every pair, so the term vanishes exactly on any layout.
#
# **Cleary (CVT, eqs. 15–16).** The same structure with $\xi m_b / (\rho_a\rho_b)$
# and the harmonic mean of viscosities; with constant $\mu$,
# $G_{ab} = -(4\xi\mu/(h^2\rho_a\rho_b))\,(\mathbf v_{ab}\cdot\mathbf r_{ab}/r^2)\, W_{ab}\mathbf r_{ab}$.
# With $\xi = d+2 = 4$ it is MCGVT up to the density average.
#
# **Morris (MVT, eqs. 17–18).** A discrete Laplacian along the velocity difference:
# $$\Pi_a = \sum_b \frac{m_b(\mu_a+\mu_b)}{\rho_a\rho_b}\frac{\mathbf r_{ab}\cdot\nabla_a W_{ab}}{r^2}\mathbf v_{ab}
#        = -\sum_b \frac{4\mu\, m_b}{\rho_a\rho_b h^2} W_{ab}\,\mathbf v_{ab}.$$
# The pair force is along $\mathbf v_{ab}$, not $\mathbf r_{ab}$: angular
# momentum is not conserved.
#
# **Takeda (TVT, eqs. 20–21)** uses the kernel's second derivatives for
# $\nabla^2\mathbf v + \frac13\nabla(\nabla\cdot\mathbf v)$, written on differences:
# $$\Pi_a = -\frac{\mu}{\rho_a}\sum_b \frac{m_b}{\rho_b}\Big[\nabla^2W_{ab}\,\mathbf v_{ab} + \tfrac13 (\nabla\nabla W_{ab})\mathbf v_{ab}\Big].$$
# Its shear part alone (eq. 25) keeps only $\nabla^2 W_{ab}\,\mathbf v_{ab}$.
#
# Swapping $a$ and $b$ flips $\mathbf r_{ab}$ and $\mathbf v_{ab}$ and leaves the
# scalar factors alone, so $G_{ba} = -G_{ab}$ for every term, and
# $\sum_a m_a \Pi_a = \sum_{ab} m_a m_b G_{ab} = 0$: linear momentum is conserved.
# Energy: $\sum_a m_a \mathbf v_a\cdot\Pi_a = \tfrac12\sum_{ab} m_a m_b\,\mathbf v_{ab}\cdot G_{ab}$.
# For MCGVT/CVT $\mathbf v_{ab}\cdot G_{ab} \propto -(\mathbf v_{ab}\cdot\mathbf r_{ab})^2 \le 0$;
# for Morris $\propto -|\mathbf v_{ab}|^2 \le 0$; for Takeda the factor
# $4r^2/h^4 - 14/(3h^2)$ changes sign at $r \approx 1.08h$, so it can create
# kinetic energy.

# %% [markdown]
# ## 3. What each term approximates: a lattice measurement
#
# On a square lattice with $h = 1.33\,dx$, apply each term to $\mathbf v = (y^2, 0)$
# (pure shear: $\nabla^2\mathbf v = (2, 0)$, $\nabla\cdot\mathbf v = 0$) and to
# $\mathbf v = (x^2, 0)$ ($\nabla^2\mathbf v = (2,0)$, $\nabla(\nabla\cdot\mathbf v) = (2,0)$).
# Divide by $\nu$ (here $\mu = \rho = 1$) and compare with each term's continuum limit:
# $\nu\nabla^2\mathbf v + 2\nu\nabla(\nabla\cdot\mathbf v)$ for MCGVT and CVT,
# $\nu\nabla^2\mathbf v$ for Morris and Takeda's shear part,
# $\nu\nabla^2\mathbf v + \frac{\nu}{3}\nabla(\nabla\cdot\mathbf v)$ for Takeda.


# %%
def lattice_disc(spacing: float):
    """Square-lattice points of the given spacing inside the unit disc."""
    n_half = int(round(1.0 / spacing))
    grid = np.arange(-n_half, n_half + 1) * spacing
    gx, gy = (a.ravel() for a in np.meshgrid(grid, grid))
    inside = np.hypot(gx, gy) <= 1.0 + 1e-9
    return gx[inside], gy[inside]


def test_fields(x, y):
    """The two quadratic velocity fields, (y^2, 0) and (x^2, 0)."""
    return {"(y^2, 0)": np.column_stack((y * y, 0 * y)), "(x^2, 0)": np.column_stack((x * x, 0 * x))}


expected = {  # continuum limit of each term, x component, for (y^2,0) and (x^2,0)
    "monaghan": (2.0, 6.0),
    "cleary": (2.0, 6.0),
    "morris": (2.0, 2.0),
    "takeda": (2.0, 2.0 + 2.0 / 3.0),
    "takeda-shear": (2.0, 2.0),
}


def relative_errors(model, x, y, h, targets):
    """Each term's relative error against its continuum limit, per field, at ``targets``."""
    positions = np.column_stack((x, y))
    n = x.size
    out = {}
    for (field_name, field), exact in zip(test_fields(x, y).items(), expected[model], strict=True):
        value = viscosity.acceleration(model, positions, field, np.full(n, SPACING**2), np.ones(n), 1.0, h)
        out[field_name] = value[targets, 0] / exact - 1.0
    return out


lattice_x, lattice_y = lattice_disc(SPACING)
h = H_OVER_DX * SPACING
centre = np.array([int(np.argmin(np.hypot(lattice_x, lattice_y)))])
lattice_errors = {
    model: relative_errors(model, lattice_x, lattice_y, h, centre) for model in viscosity.MODELS
}
print(f"square lattice, h = {H_OVER_DX} dx: relative error of each term against its continuum limit")
print(f"{'term':<14}{'(y^2,0)':>10}{'(x^2,0)':>10}")
for model, errors in lattice_errors.items():
    print(f"{model:<14}" + "".join(f"{float(e[0]):10.2%}" for e in errors.values()))

# %% [markdown]
# Morris is within a fraction of a percent. Takeda is about 2 % low: the cut
# at $3h$ removes the tail of $r^2\nabla^2 W$, whose moment carries the whole
# Laplacian, and that loss does not shrink as $h/dx$ grows — it tends to the
# continuum value $\frac14\int \nabla^2 W\, r^2\, dA - 1 = -1.1\,\%$
# (computed below by quadrature; the Gaussian without the cut gives 0). MCGVT's
# $(\mathbf v\cdot\mathbf r)\mathbf r/r^2$ weight has an angular structure that
# a lattice with only $h = 1.33\,dx$ samples coarsely; its error falls with
# $h/dx$. On the rings every term is worse, because the rings' kernel sums
# are off by about a per cent (`kernel_consistency.py`). The figure shows
# both, the lattice at its centre and the rings as the largest error over
# the particles whose support lies inside the disc:

# %%
ratios = np.array([1.0, 1.15, 1.33, 1.5, 1.75, 2.0, 2.5])
ring_layout = layouts.rings(int(round(1.0 / SPACING)), SPACING)
sweep = {"lattice": {}, "rings": {}}
for ratio in ratios:
    h_r = ratio * SPACING
    ring_interior = np.flatnonzero(np.hypot(ring_layout.x, ring_layout.y) <= 1.0 - kernel.support_radius(h_r))
    for model in viscosity.MODELS:
        on_lattice = relative_errors(model, lattice_x, lattice_y, h_r, centre)
        on_rings = relative_errors(model, ring_layout.x, ring_layout.y, h_r, ring_interior)
        for layout_name, errors in (("lattice", on_lattice), ("rings", on_rings)):
            for field_name, values in errors.items():
                sweep[layout_name].setdefault((model, field_name), []).append(np.abs(values).max())

# the continuum limit of Takeda's Laplacian with the cut: (1/4) int lap W r^2 dA - 1
takeda_cut, _ = integrate.quad(lambda s: 0.25 * kernel.laplacian(s, 1.0) * s**2 * 2 * math.pi * s, 0.0, 3.0)
takeda_cut -= 1.0
shown_models = ("monaghan", "morris", "takeda", "takeda-shear")  # cleary = monaghan at uniform density
colours = dict(zip(shown_models, ("C0", "C1", "C2", "C3"), strict=True))
fig, axes = plt.subplots(1, 2, figsize=(11, 4.2), sharey=True)
for ax, layout_name in zip(axes, ("lattice", "rings"), strict=True):
    for (model, field_name), values in sweep[layout_name].items():
        if model not in shown_models:
            continue
        style = "o-" if field_name == "(y^2, 0)" else "s--"
        label = f"{paper.PAPER_NAMES[model]}, v = {field_name}"
        ax.semilogy(ratios, values, style, color=colours[model], ms=4, label=label)
    ax.set_xlabel("h / dx")
    ax.grid(True, alpha=0.3)
axes[0].axhline(abs(takeda_cut), color="k", ls=":", lw=0.8, label="Takeda, continuum with the cut")
axes[0].set_title("square lattice (centre particle)")
axes[1].set_title("rings (largest over the interior)")
axes[0].set_ylabel("|relative error| against the continuum limit")
handles, labels = axes[0].get_legend_handles_labels()
fig.legend(handles, labels, loc="center right", fontsize=8, frameon=False)
fig.tight_layout(rect=(0, 0, 0.78, 1))

# %% [markdown]
# ## 4. Rigid rotation: which terms feel it? (Table I as a picture)
#
# A rigid rotation $\mathbf v = \Omega\hat z\times\mathbf r$ has no viscous
# stress; a correct term gives zero. For MCGVT and CVT
# $\mathbf v_{ab}\cdot\mathbf r_{ab} = \Omega\,(\hat z\times\mathbf r_{ab})\cdot\mathbf r_{ab} = 0$
# in every pair, so they give zero on *any* layout. Morris and Takeda sum
# $\mathbf v_{ab}$ with weights whose discrete Laplacian of a linear field is
# exactly zero only where the layout is symmetric enough — on a lattice, not
# on rings. The paper's Table I reports the non-dimensional initial force
# $|\Pi|\rho h/(k\,\Omega\mu)$ ($k = 4$ for MVT, 1 for TVT) on $n_r$ rings
# with three boundary rows rotating with the fluid
# (`sphref.study.initial_force`). Colouring every particle by it shows where
# the error lives:

# %%
disc = initial_force.disc_layout(TABLE_I_RINGS)
positions = np.column_stack((disc.x, disc.y))
velocities = np.column_stack((-disc.y, disc.x))  # Omega = 1
h_disc = H_OVER_DX * disc.spacing
fluid = ~disc.is_boundary
normalised = {}
for model in viscosity.MODELS:
    pi = viscosity.acceleration(
        model, positions, velocities, disc.area, np.ones(disc.n_particles), 1.0, h_disc
    )
    normalised[model] = np.hypot(pi[:, 0], pi[:, 1]) * h_disc / initial_force.force_normalisation(model)

fig, axes = plt.subplots(1, 2, figsize=(11, 4.8), layout="constrained")
colour_scale = LogNorm(vmin=1e-4, vmax=1e-1)
for ax, model in zip(axes, ("morris", "takeda"), strict=True):
    ax.scatter(disc.x[~fluid], disc.y[~fluid], s=3, color="0.75")
    shown = ax.scatter(
        disc.x[fluid], disc.y[fluid], c=np.maximum(normalised[model][fluid], 1e-4), s=8, norm=colour_scale
    )
    ax.set_aspect("equal")
    ax.set_xlabel("x (m)")
    ax.set_title(f"{paper.PAPER_NAMES[model]}: initial force of a rigid rotation, nr = {TABLE_I_RINGS}")
axes[0].set_ylabel("y (m)")
fig.colorbar(shown, ax=axes, label="|Pi| rho h / (k Omega mu)  (k = 4 MVT, 1 TVT)", shrink=0.9)

summaries = {model: initial_force.initial_force(TABLE_I_RINGS, model)[0] for model in viscosity.MODELS}
print(f"nr = {TABLE_I_RINGS}: largest normalised force over the interior (r <= R - 3h)")
for model, summary in summaries.items():
    paper_value = "" if summary.paper is None else f"   the paper's Table I: {summary.paper:.3g}"
    print(f"{model:<14}{summary.max:10.3g} at r = {summary.radius_of_max:.2f}{paper_value}")

# %% [markdown]
# MCGVT and CVT are zero to round-off everywhere (not drawn). For Morris
# and Takeda the force is largest on the innermost rings, where the rings
# are least like a lattice, and it does not fall with $n_r$ at fixed
# $h/dr$: the neighbourhood of ring $k$ is the same figure scaled by $dr$.
# The paper's Table I falls steeply with $n_r$; which particle, norm and
# $h$ it used is not in the scan, and `sphref.study.initial_force` tests
# the readings that might explain it (see the report of
# `sphref reproduce --only initial-force`).
#
# ## Exercises
#
# Put your number in place of `None` and run the cell after the list.
#
# 1. **Cleary's ξ = 4.9633.** CVT with $\xi = 4$ equals MCGVT at uniform
#    density. Cleary fitted $\xi = 4.9633$ (likely a 3D value). From the
#    MCGVT row of the lattice table, predict CVT's relative error on
#    $(y^2, 0)$ with the fitted $\xi$.
# 2. **An η² regulariser.** Many codes write Morris' term with
#    $\mathbf r_{ab}\cdot\nabla_a W_{ab}/(r^2 + \eta^2)$, $\eta^2 = 0.01h^2$,
#    to avoid dividing by zero. Here $F_{ab}$ needs none. Estimate the
#    relative change of the lattice value of Morris on $(y^2, 0)$ that the
#    regulariser causes: each pair's weight $F_{ab}\,y_b^2$ is multiplied by
#    $r^2/(r^2+\eta^2) \approx 1 - \eta^2/r^2$, so the change is $-\eta^2$ times the
#    mean of $1/r^2$ under those weights (a short sum over the lattice; to 10 %).
# 3. **Takeda's 14/3.** For $\mathbf v_{ab}\perp\mathbf r_{ab}$ Takeda's pair
#    factor is $W\,[4r^2/h^4 - c/h^2]$. Derive $c$ from $\nabla^2 W$ and
#    $\frac13\nabla\nabla W$; it is why TVT can create kinetic energy for
#    pairs closer than $\sqrt{c/4}\,h$.


# %%
def check(name, answer, computed, rel_tol=1e-3):
    """Compare an answer with the value the code computes (printed only once answered)."""
    if answer is None:
        print(f"{name}: not answered yet — replace None above and run this cell again")
    elif math.isclose(answer, computed, rel_tol=rel_tol):
        print(f"{name}: right ({answer:.6g})")
    else:
        print(f"{name}: {answer:.6g} is not it yet (off by {answer / computed - 1:+.1%})")


answer_1 = None  # CVT's relative error on (y^2, 0) with xi = 4.9633, e.g. 0.2 for +20 %
answer_2 = None  # relative change of Morris on (y^2, 0) with eta^2 = 0.01 h^2, e.g. -0.01
answer_3 = None  # Takeda's constant c

positions_lattice = np.column_stack((lattice_x, lattice_y))
n_lattice = lattice_x.size
shear = test_fields(lattice_x, lattice_y)["(y^2, 0)"]
cleary_fitted = viscosity.acceleration(
    "cleary",
    positions_lattice,
    shear,
    np.full(n_lattice, SPACING**2),
    np.ones(n_lattice),
    1.0,
    h,
    xi=viscosity.CLEARY_FITTED_XI,
)[centre[0], 0]
check("exercise 1", answer_1, cleary_fitted / 2.0 - 1.0, rel_tol=1e-3)

# the regularised Morris sum at the centre particle, written out (F r^2 / (r^2 + eta^2))
offsets_x = lattice_x - lattice_x[centre[0]]
offsets_y = lattice_y - lattice_y[centre[0]]
r2 = offsets_x**2 + offsets_y**2
neighbour = (r2 > 0) & (r2 <= kernel.support_radius(h) ** 2)
weights = (
    2.0
    * SPACING**2
    * kernel.gradient_factor_from_r2(r2[neighbour], h)
    * -(shear[neighbour, 0] - shear[centre[0], 0])
)
plain = weights.sum()
regularised = np.sum(weights * r2[neighbour] / (r2[neighbour] + 0.01 * h * h))
check("exercise 2", answer_2, regularised / plain - 1.0, rel_tol=0.1)

r_probe = 0.3 * h  # any r: c does not depend on it
w = kernel.value(r_probe, h)
lap = kernel.laplacian(r_probe, h)
hess_perp = kernel.hessian(0.0, r_probe, h)[0]  # v along x, r along y: v^T (hess W) v = H_xx
takeda_factor = lap + hess_perp / 3.0
check("exercise 3", answer_3, (4 * r_probe**2 / h**4 - takeda_factor / w) * h * h, rel_tol=1e-6)

# %% [markdown]
# ## Checks
#
# The claims above, checked (the test suite runs this cell). The thresholds
# hold at the default parameters.

# %%
# every term approximates its continuum limit on the lattice at h = 1.33 dx to within the
# 7 % that the coarse sampling costs MCGVT (a term without an entry in `expected` fails here)
for model in viscosity.MODELS:
    for field_name, error in relative_errors(model, lattice_x, lattice_y, h, centre).items():
        assert abs(float(error[0])) < 0.07, (model, field_name, float(error[0]))
# MCGVT's lattice error falls with h/dx; Takeda's tends to the cut's continuum value (to 20 %)
mcgvt = sweep["lattice"][("monaghan", "(y^2, 0)")]
assert all(later < earlier for earlier, later in zip(mcgvt, mcgvt[1:], strict=False)), mcgvt
takeda_widest = sweep["lattice"][("takeda-shear", "(y^2, 0)")][-1]
assert math.isclose(takeda_widest, abs(takeda_cut), rel_tol=0.2), (takeda_widest, takeda_cut)
# the rings are worse than the lattice for every term at the paper's h/dx
at_paper = int(np.argmin(np.abs(ratios - 1.33)))
for key, values in sweep["rings"].items():
    assert values[at_paper] > sweep["lattice"][key][at_paper], key
# rigid rotation: MCGVT and CVT exactly zero up to round-off (pair terms O(nu Omega / dr) ~ 20,
# summed in float64), Morris and Takeda visibly not
for model, summary in summaries.items():
    if model in ("monaghan", "cleary"):
        assert summary.max < 1e-10, (model, summary.max)
    else:
        assert summary.max > 1e-3, (model, summary.max)
# the answers of exercises 1 and 3 follow from the derivations: CVT scales with xi, and
# Takeda's factor for v perpendicular to r is W (4 r^2/h^4 - 14/(3 h^2))
mcgvt_shear = float(lattice_errors["monaghan"]["(y^2, 0)"][0])
assert math.isclose(cleary_fitted / 2.0, viscosity.CLEARY_FITTED_XI / 4.0 * (1.0 + mcgvt_shear), rel_tol=1e-9)
assert math.isclose((4 * r_probe**2 / h**4 - takeda_factor / w) * h * h, 14.0 / 3.0, rel_tol=1e-9)
print("all checks hold")
