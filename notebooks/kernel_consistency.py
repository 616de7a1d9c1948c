# ---
# jupyter:
#   jupytext:
#     formats: py:percent
#     text_representation:
#       extension: .py
#       format_name: percent
# ---

# %% [markdown]
# # The kernel and SPH consistency
#
# SPH replaces integrals over the fluid by sums over particles. Whether a
# sum reproduces the integral — whether the scheme is *consistent* — depends
# on the kernel, on how wide it is compared with the particle spacing
# ($h/dx$), on where it is cut off, and on how the particles are arranged.
# This notebook derives the three conditions a kernel sum must meet,
# shows them on a square lattice, on the concentric rings the paper uses and
# on a disordered lattice, and measures how each falls with $h/dx$.
#
# Reading time: about 10 minutes; it runs in about ten seconds and draws 3 figures.
# Open it in Jupyter (`jupytext --to ipynb notebooks/kernel_consistency.py`)
# or read the rendered page (`python notebooks/render.py`).

# %% tags=["parameters"]
# Parameters: turn the resolution up by lowering SPACING (the measurements are per particle,
# so the figures keep their meaning; the cost grows like 1/SPACING^2).
SPACING = 0.05  # particle spacing dx of every layout (disc of radius 1)
H_OVER_DX = 1.33  # the paper's smoothing length, for the maps
DISORDER = 0.2  # random displacement of the disordered lattice, in units of dx (uniform in +-)
SEED = 1  # of the disordered lattice

# %% [markdown]
# ## 1. The kernel and what cutting it costs
#
# The paper's kernel is a Gaussian cut at $3h$ and renormalised so that it
# still integrates to one:
# $$W(r,h) = \frac{e^{-r^2/h^2}}{\pi h^2 (1 - e^{-9})}, \qquad r \le 3h .$$
# Indeed $\int_0^{R} 2\pi r\, e^{-r^2/h^2}\,dr = \pi h^2 (1 - e^{-R^2/h^2})$,
# which at $R = 3h$ is $\pi h^2(1 - e^{-9})$. The cut removes the fraction
# $e^{-9} = 1.2\times10^{-4}$ of the Gaussian; renormalising puts it back in
# the *value*, but not in the higher moments. The second moment, by the same
# substitution $u = r^2/h^2$,
# $$\langle r^2\rangle = \int W r^2\, dA = h^2\,\frac{1 - 10\,e^{-9}}{1 - e^{-9}}$$
# (exercise 1 below), is short of the Gaussian's $h^2$ by $9e^{-9} = 1.1\times10^{-3}$.
# The code's kernel is `sphref.kernel`; it uses $W$ only through its value
# and the radial factors $F$ ($\nabla_a W_{ab} = F_{ab}\,\mathbf r_{ab}$,
# $F = -2W/h^2$) and $H$ of its Hessian.

# %%
import math

import matplotlib.pyplot as plt
import numpy as np
from scipy import integrate

from sphref import kernel, layouts, neighbours, viscosity

h = 1.0
r = np.linspace(0.0, 3.6, 721)
cut = kernel.support_radius(h)
fig, (ax_w, ax_tail) = plt.subplots(1, 2, figsize=(10, 3.6))
ax_w.plot(r, kernel.value(r, h) * math.pi * h * h, label=r"$\pi h^2\, W$")
ax_w.plot(r, -kernel.gradient(r, np.zeros_like(r), h)[0] * math.pi * h**3, label=r"$\pi h^3\, |\nabla W|$")
ax_w.plot(r, kernel.laplacian(r, h) * math.pi * h**4, label=r"$\pi h^4\, \nabla^2 W$")
ax_w.axvline(cut, color="grey", lw=0.8, ls=":")
ax_w.text(cut, 0.6, " cut at 3h", color="grey")
ax_w.set_xlabel("r / h")
ax_w.set_ylabel("kernel and derivatives (scaled, dimensionless)")
ax_w.legend(loc="lower right")
ax_w.set_title("the truncated Gaussian")

cut_radius = np.linspace(1.0, 4.0, 61)
ax_tail.semilogy(cut_radius, np.exp(-(cut_radius**2)), label=r"value lost, $e^{-R^2/h^2}$")
ax_tail.semilogy(
    cut_radius,
    (cut_radius**2) * np.exp(-(cut_radius**2)),
    label=r"second moment lost, $(R/h)^2 e^{-R^2/h^2}$",
)
ax_tail.axvline(3.0, color="grey", lw=0.8, ls=":")
ax_tail.set_xlabel("cut radius R / h")
ax_tail.set_ylabel("fraction of the Gaussian lost")
ax_tail.legend(loc="lower left")
ax_tail.set_title("what the cut removes (before renormalising)")
fig.tight_layout()

# %% [markdown]
# ## 2. Three conditions a particle sum must meet
#
# A particle $b$ stands for the area $V_b = m_b/\rho_b$ around it. The SPH
# estimate of a field $f$ at particle $a$ and of its gradient are
# $$\langle f\rangle_a = \sum_b V_b f_b W_{ab}, \qquad
#   \langle\nabla f\rangle_a = \sum_b V_b (f_b - f_a)\nabla_a W_{ab}.$$
# Expanding $f_b = f_a - \mathbf r_{ab}\cdot\nabla f + \tfrac12 \mathbf r_{ab}^T(\nabla\nabla f)\mathbf r_{ab} + \dots$
# ($\mathbf r_{ab} = \mathbf r_a - \mathbf r_b$) gives the conditions for
# exactness:
#
# * **zeroth moment**: $M_0 = \sum_b V_b W_{ab} = 1$ (a constant is reproduced);
# * **first moment**: $\mathsf M_1 = -\sum_b V_b F_{ab}\, \mathbf r_{ab}\mathbf r_{ab}^T = \mathsf I$
#   (the gradient of a linear field is exact; $\nabla_a W_{ab} = F_{ab}\mathbf r_{ab}$);
# * **second order**: the discrete Laplacian
#   $\langle\nabla^2 f\rangle_a = 2\sum_b V_b F_{ab}(f_a - f_b)$ — Morris' form,
#   `sphref.viscosity`'s `"morris"` term divided by $\nu$ — gives $\nabla^2 f = 2$
#   for $f = y^2$.
#
# In the continuum ($\sum_b V_b \to \int dA$) the first two hold up to the
# cut: $M_0 = 1$ exactly and $\mathsf M_1 = (\langle r^2\rangle / h^2)\,\mathsf I$,
# short by $9e^{-9}$ (exercise 3). On particles they hold only approximately;
# how well is the subject of the rest of this notebook.


# %%
def zeroth_and_first_moments(x, y, area, h, targets):
    """M0 - 1 and the largest entry of |M1 - I| at the particles ``targets``."""
    i, j = neighbours.pairs_within(x, y, kernel.support_radius(h), half=False)
    mine = np.isin(i, targets)
    i, j = i[mine], j[mine]
    rx, ry = x[i] - x[j], y[i] - y[j]
    r2 = rx * rx + ry * ry
    n = x.size
    # M0 includes the particle itself (W(0) is the largest term); pairs_within leaves it out
    m0 = np.bincount(i, weights=area[j] * kernel.value_from_r2(r2, h), minlength=n)
    m0 += area * kernel.normalisation(h)
    f = kernel.gradient_factor_from_r2(r2, h)
    m1 = {
        name: -np.bincount(i, weights=area[j] * f * a * b, minlength=n)
        for name, (a, b) in {"xx": (rx, rx), "xy": (rx, ry), "yy": (ry, ry)}.items()
    }
    first = np.max(np.abs([m1["xx"] - 1.0, m1["xy"], m1["yy"] - 1.0]), axis=0)
    return m0[targets] - 1.0, first[targets]


def laplacian_error(x, y, area, h, targets):
    """Relative error of Morris' discrete Laplacian of (y^2, 0), exact value 2."""
    positions = np.column_stack((x, y))
    field = np.column_stack((y * y, np.zeros_like(y)))
    lap = viscosity.acceleration("morris", positions, field, area, np.ones(x.size), 1.0, h)
    return lap[targets, 0] / 2.0 - 1.0


# %% [markdown]
# ## 3. Three layouts
#
# A disc of radius 1 filled three ways at the same spacing: the square
# lattice, the paper's concentric rings (`sphref.layouts.rings`: ring $k$ at
# radius $k\,dx$ holds $\lfloor 2\pi k\rfloor$ particles, each standing for
# $dx^2$) and the lattice with every particle moved at random by up to
# `DISORDER` $\times\,dx$ in each direction. Only the *interior* is measured:
# particles whose whole support $3h$ lies inside the disc (the edge, where
# half the support is empty, is the boundary's problem, not the kernel's).

# %%
rng = np.random.default_rng(SEED)
n_half = int(round(1.0 / SPACING))
grid = np.arange(-n_half, n_half + 1) * SPACING
gx, gy = (a.ravel() for a in np.meshgrid(grid, grid))
in_disc = np.hypot(gx, gy) <= 1.0 + 1e-9
lattice_x, lattice_y = gx[in_disc], gy[in_disc]
ring_layout = layouts.rings(n_half, SPACING)
jitter = rng.uniform(-DISORDER, DISORDER, size=(2, lattice_x.size)) * SPACING
layouts_by_name = {
    "lattice": (lattice_x, lattice_y),
    "rings": (ring_layout.x, ring_layout.y),
    "disordered lattice": (lattice_x + jitter[0], lattice_y + jitter[1]),
}


def interior(x, y, h):
    return np.flatnonzero(np.hypot(x, y) <= 1.0 - kernel.support_radius(h))


h_map = H_OVER_DX * SPACING
fig, axes = plt.subplots(1, 3, figsize=(13, 4.6), sharey=True, layout="constrained")
errors_at_map = {}
for ax, (name, (x, y)) in zip(axes, layouts_by_name.items(), strict=True):
    area = np.full(x.size, SPACING**2)
    inside = interior(x, y, h_map)
    m0_error, _ = zeroth_and_first_moments(x, y, area, h_map, inside)
    errors_at_map[name] = m0_error
    ax.scatter(x, y, s=2, color="0.8")
    shown = ax.scatter(x[inside], y[inside], c=100 * m0_error, s=5, cmap="RdBu_r", vmin=-3, vmax=3)
    ax.add_patch(plt.Circle((0.3, 0.0), kernel.support_radius(h_map), fill=False, color="k", lw=0.8))
    ax.set_aspect("equal")
    ax.set_title(f"{name}\nlargest |M0 - 1| = {np.abs(m0_error).max():.1e}", fontsize=10)
    ax.set_xlabel("x (m)")
axes[0].set_ylabel("y (m)")
fig.colorbar(shown, ax=axes, label="zeroth moment error  M0 - 1  (%)", shrink=0.85)
fig.suptitle(
    f"SPH sum of the kernel at h = {H_OVER_DX} dx (grey: within 3h of the edge; circle: one support)"
)

# %% [markdown]
# The lattice is white: its error ($\sim 10^{-4}$) is far below the colour
# scale. On the rings the sum is low by about a per cent, most near the
# centre: ring $k$ holds $\lfloor 2\pi k\rfloor$ particles rather than
# $2\pi k$, each standing for $dx^2$, so the rings hold a little less area
# than the disc they fill, and the shortfall is largest on the inner rings.
# The disordered lattice is speckled at the per-cent level.
#
# ## 4. The effect of $h/dx$
#
# For the lattice there is a closed form. By Poisson summation, a sum over a
# lattice of spacing $dx$ equals the sum of the Fourier transform over the
# reciprocal lattice, and the (untruncated) Gaussian's transform is
# $e^{-k^2h^2/4}$; the first reciprocal vectors $|\mathbf k| = 2\pi/dx$ give
# $$M_0 - 1 \approx 4\,e^{-\pi^2 (h/dx)^2} \qquad \text{(aliasing)},$$
# which falls extremely fast with $h/dx$, until the cut at $3h$ (a floor of
# order $e^{-9}$) takes over. The rings and the disorder have no such
# cancellation: their errors fall slowly.

# %%
ratios = np.array([0.8, 0.9, 1.0, 1.1, 1.2, 1.33, 1.5, 1.75, 2.0, 2.5])
measured = {name: {"M0": [], "M1": [], "lap": []} for name in layouts_by_name}
for ratio in ratios:
    h_r = ratio * SPACING
    for name, (x, y) in layouts_by_name.items():
        area = np.full(x.size, SPACING**2)
        inside = interior(x, y, h_r)
        m0_error, m1_error = zeroth_and_first_moments(x, y, area, h_r, inside)
        measured[name]["M0"].append(np.abs(m0_error).max())
        measured[name]["M1"].append(m1_error.max())
        measured[name]["lap"].append(np.abs(laplacian_error(x, y, area, h_r, inside)).max())

aliasing = 4.0 * np.exp(-(math.pi**2) * ratios**2)
truncation_m1 = 1.0 - (1.0 - 10.0 * math.exp(-9.0)) / (1.0 - math.exp(-9.0))
fig, axes = plt.subplots(1, 3, figsize=(13, 4))
titles = {
    "M0": "zeroth moment  max |M0 - 1|",
    "M1": "first moment  max |M1 - I|",
    "lap": "Laplacian of y^2  max rel. error",
}
for ax, key in zip(axes, ("M0", "M1", "lap"), strict=True):
    for name, style in zip(measured, ("o-", "s-", "^-"), strict=True):
        ax.semilogy(ratios, measured[name][key], style, ms=4, label=name)
    ax.set_xlabel("h / dx")
    ax.set_title(titles[key])
    ax.grid(True, which="major", alpha=0.3)
axes[0].semilogy(ratios, aliasing, "k:", label=r"lattice, aliasing: $4 e^{-\pi^2 (h/dx)^2}$")
axes[0].set_ylim(1e-6, 1.0)
axes[1].axhline(truncation_m1, color="k", ls="--", lw=0.8, label=r"continuum, the cut: $9e^{-9}$")
axes[0].set_ylabel("largest error over the interior (dimensionless)")
handles = [*axes[0].get_lines(), axes[1].get_lines()[-1]]  # the layouts, aliasing, the cut
fig.legend(handles=handles, loc="lower center", ncol=5, fontsize=9, frameon=False)
fig.tight_layout(rect=(0, 0.08, 1, 1))

# %% [markdown]
# What to read off:
#
# * On the **lattice** the zeroth moment follows the aliasing line down to
#   $\sim 10^{-4}$ near $h/dx = 1.1$, then sits on the cut's floor; the first
#   moment settles on the continuum value $9e^{-9} = 1.1\times10^{-3}$ that
#   the cut fixes (more neighbours cannot fix a property of the kernel).
# * On **rings** and the **disordered lattice** the errors are one to two
#   orders larger and fall only slowly with $h/dx$: a wider kernel averages
#   more particles, but the area each one stands for is not exactly $dx^2$
#   where they are not on a lattice.
# * The Laplacian, a second-order condition, is the most sensitive. This is
#   why the viscous terms (next notebook, `viscous_terms.py`) behave so
#   differently on the lattice and on the rings.

# %% [markdown]
# ## Exercises
#
# Each answer is checked by the cell after it: put your number in place of
# `None` and run the cell.
#
# 1. Derive the second moment of the truncated kernel,
#    $\langle r^2\rangle / h^2 = \int W\, r^2\, dA / h^2$, as a number.
# 2. From the Poisson-summation argument, predict $M_0 - 1$ on the lattice at
#    $h = dx$ (the four shortest reciprocal vectors are enough).
# 3. The first-moment matrix of the truncated kernel in the continuum is
#    $c\,\mathsf I$; derive $c - 1$ (integrate $-F x^2$ by parts, or use exercise 1).


# %%
def check(name, answer, computed, rel_tol=1e-3):
    """Compare an answer with the value the code computes (printed only once answered)."""
    if answer is None:
        print(f"{name}: not answered yet — replace None above and run this cell again")
    elif math.isclose(answer, computed, rel_tol=rel_tol):
        print(f"{name}: right ({answer:.6g})")
    else:
        print(f"{name}: {answer:.6g} is not it yet (off by {answer / computed - 1:+.1%})")


answer_1 = None  # <r^2> / h^2
answer_2 = None  # M0 - 1 on the lattice at h = dx
answer_3 = None  # c - 1, first moment of the truncated kernel

second_moment, _ = integrate.quad(lambda s: 2 * math.pi * s**3 * kernel.value(s, 1.0), 0.0, 3.0)
check("exercise 1", answer_1, second_moment)
index = np.arange(-5, 6)
lx, ly = (a.ravel() for a in np.meshgrid(index * 1.0, index * 1.0))
lattice_m0_at_h_eq_dx = float(np.sum(kernel.value(np.hypot(lx, ly), 1.0)))
check("exercise 2", answer_2, lattice_m0_at_h_eq_dx - 1.0, rel_tol=0.02)
first_moment, _ = integrate.quad(
    lambda s: -math.pi * s**3 * kernel.gradient_factor_from_r2(np.array(s * s), 1.0), 0.0, 3.0
)
check("exercise 3", answer_3, first_moment - 1.0, rel_tol=0.01)

# %% [markdown]
# ## Checks
#
# The claims above, checked (the test suite runs this cell; at other
# parameter values they are expected to hold as well, with the thresholds
# stated).

# %%
lattice = measured["lattice"]
# the lattice's zeroth moment follows the aliasing formula where aliasing dominates (h/dx <= 1)
small = ratios <= 1.0
assert np.allclose(np.array(lattice["M0"])[small], aliasing[small], rtol=0.1), lattice["M0"]
# beyond h/dx = 2 the first moment is the cut's continuum value 9 e^-9 to 10 %
assert math.isclose(lattice["M1"][-1], truncation_m1, rel_tol=0.1), lattice["M1"][-1]
assert math.isclose(first_moment - 1.0, -truncation_m1, rel_tol=1e-6)
# the answers of exercises 1 and 2 follow from the derivations
assert math.isclose(second_moment, (1 - 10 * math.exp(-9)) / (1 - math.exp(-9)), rel_tol=1e-9)
assert math.isclose(lattice_m0_at_h_eq_dx - 1.0, 4 * math.exp(-(math.pi**2)), rel_tol=0.02)
# rings and disorder are at least ten times worse than the lattice at the paper's h/dx
at_paper = int(np.argmin(np.abs(ratios - 1.33)))
for name in ("rings", "disordered lattice"):
    for key in ("M0", "lap"):
        assert measured[name][key][at_paper] > 10 * lattice[key][at_paper], (name, key)
print("all checks hold")
