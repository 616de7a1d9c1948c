# ---
# jupyter:
#   jupytext:
#     formats: py:percent
#     text_representation:
#       extension: .py
#       format_name: percent
# ---

# %% [markdown]
# # Accuracy against cost: reading a work-precision chart
#
# A finer particle spacing gives a smaller error and costs more. Which
# viscous term is *better* is therefore not a question about the error
# alone but about the error at a given cost: a work-precision chart puts
# the two against each other, one curve per method, and the better method
# is the curve that lies lower and further left. This notebook derives what
# such a chart should look like for SPH, makes one at a small size for the
# Lamb–Oseen vortex and three viscous terms, and reads it.
#
# Reading time: about 10 minutes; it runs in about fifteen seconds and draws
# 2 figures. Open it in Jupyter (`jupytext --to ipynb notebooks/work_precision.py`)
# or read the rendered page (`python notebooks/render.py`).

# %% tags=["parameters"]
# Parameters: each spacing halved costs about 8 times more (see section 1).
DOMAIN_SIZE = 12.4  # circle diameter D (m); D / dx must be an even whole number
SPACINGS = (0.31, 0.2, 0.155)  # dx of the runs (D/dx = 40, 62, 80)
TERMS = ("morris", "monaghan", "takeda")
END_TIME = 1.0  # s
TARGET_ERROR = 0.008  # the accuracy the chart is read at (a fraction)

# %% [markdown]
# ## 1. What to expect: cost, error and the slope of the chart
#
# **Cost.** A 2D run with spacing $dx$ has $N \propto (D/dx)^2$ particles.
# Its time step is limited by sound, $dt = 0.125\,h/c$ with $h = 1.33\,dx$
# (`sphref.integrator`), so it takes $T/dt \propto 1/dx$ steps. The work is
# proportional to the *particle-steps*,
# $$\text{cost} \propto N\cdot\frac{T}{dt} \propto dx^{-3},$$
# each particle-step a fixed number of pair interactions (about 25
# neighbours at $h = 1.33\,dx$). Particle-steps are the machine-independent
# measure of cost; CPU seconds are the same thing times this machine's
# speed, and vary with its load.
#
# **Error.** A method of order $p$ has $\text{error} \propto dx^p$.
#
# **The chart.** Eliminating $dx$: $\text{error} \propto \text{cost}^{-p/3}$.
# On log-log axes each method is a straight line of slope $-p/3$; a
# second-order method falls by a factor of $2^2 = 4$ in error for every
# factor $2^3 = 8$ in cost. Two methods of the same order are parallel lines,
# and the lower one is cheaper at every accuracy by a constant factor. A
# higher-order method always wins at a fine enough accuracy, however high
# its constant — the sketch below, made of the formula alone:

# %%
import math
import os
import time

import matplotlib.pyplot as plt
import numpy as np
from matplotlib.ticker import LogLocator, NullFormatter

cost = np.logspace(4, 8, 50)
fig, ax = plt.subplots(figsize=(6.5, 4.2))
for p_order, constant, style in ((1, 1.0, "-"), (2, 30.0, "-"), (2, 100.0, "--"), (4, 1e5, "-")):
    ax.loglog(
        cost,
        constant * cost ** (-p_order / 3),
        style,
        label=f"order {p_order}: error = {constant:g} cost^(-{p_order}/3)",
    )
ax.set_xlabel("cost (particle-steps)")
ax.set_ylabel("error")
ax.set_title("ideal work-precision lines: slope -p/3 in 2D")
ax.legend(fontsize=8)
ax.grid(True, which="both", alpha=0.2)
fig.tight_layout()

# %% [markdown]
# The two order-2 lines are parallel (the dashed one costs more at every
# accuracy); the order-4 line starts worst and ends best; the order-1 line
# is overtaken by all of them.
#
# ## 2. The runs
#
# The Lamb–Oseen vortex of `lamb_oseen.py` in the circle $D = 12.4$ to
# $t = 1$, for each term at each spacing, run in memory. The error is the
# largest relative error of the maximum speed over the output times; the
# cost is recorded both as particle-steps and as the CPU seconds of the run.
# At the scale of the paper's studies the sweep machinery does this for
# four flows (`sphref sweep work-precision --quick --out DIR`, then
# `sphref chart work-precision DIR`); here a loop over direct runs of the
# scene makes the same chart at a small size, with the same columns.

# %%
from analytic import lamb_oseen as exact
from sphref import backends, diagnostics, scenes
from sphref.scenes import lamb_oseen
from sphref.study import paper


def run_case(term, dx):
    """One case: its parameters, cost and error, as one row of a results table."""
    p = lamb_oseen.Params(
        domain="circle",
        domain_size=DOMAIN_SIZE,
        dx=dx,
        viscous_term=term,
        end_time=END_TIME,
        output_interval=END_TIME / 20,
    )
    setup = scenes.prepare(scenes.get("lamb-oseen"), p)
    simulation = scenes.simulation(setup, p)
    speeds = []
    cpu_start = time.process_time()
    result = simulation.run(
        p.end_time,
        p.output_interval * np.arange(21),
        lambda sim: speeds.append((sim.t, diagnostics.summary(sim.particles, setup.frame)["max_speed"])),
    )
    cpu_seconds = time.process_time() - cpu_start
    t, speed = (np.array(column) for column in zip(*speeds, strict=True))
    return {
        "viscous_term": term,
        "dx": dx,
        "n_particles": setup.particles.n,
        "steps": result.steps,
        "particle_steps": setup.particles.n * result.steps,
        "cpu_seconds": cpu_seconds,
        "status": "ok" if result.ok else "blew-up",
        "error": float(np.abs(speed / exact.max_speed(t)[0] - 1.0).max()),
        "estimated_steps": scenes.get("lamb-oseen").estimate(p, "numpy").steps,
    }


load = os.getloadavg()[0]
rows = [run_case(term, dx) for term in TERMS for dx in SPACINGS]
print(f"{'term':<10}{'dx':>7}{'particles':>10}{'steps':>7}{'particle-steps':>16}{'CPU s':>8}{'error':>9}")
for row in rows:
    print(
        f"{row['viscous_term']:<10}{row['dx']:7.3f}{row['n_particles']:10d}{row['steps']:7d}"
        f"{row['particle_steps']:16.3e}{row['cpu_seconds']:8.2f}{row['error']:9.2%}"
    )

# %% [markdown]
# ## 3. The chart


# %%
def order_of(term_rows):
    """Least-squares slope of log error against log dx: the convergence order."""
    spacing = np.log([row["dx"] for row in term_rows])
    error = np.log([row["error"] for row in term_rows])
    return float(np.polyfit(spacing, error, 1)[0])


def cost_at(term_rows, target, cost_key):
    """The cost at which the error first reaches ``target``, interpolated log-log between the
    last resolution above it and the first below it; None if no resolution reaches it."""
    for coarse, fine in zip(term_rows, term_rows[1:], strict=False):
        if coarse["error"] > target >= fine["error"]:
            fraction = math.log(coarse["error"] / target) / math.log(coarse["error"] / fine["error"])
            return math.exp(
                math.log(coarse[cost_key]) + fraction * math.log(fine[cost_key] / coarse[cost_key])
            )
    return None


by_term = {term: [row for row in rows if row["viscous_term"] == term] for term in TERMS}
orders = {term: order_of(term_rows) for term, term_rows in by_term.items()}
fig, axes = plt.subplots(1, 2, figsize=(12, 4.6))
for ax, cost_key, label in zip(
    axes, ("particle_steps", "cpu_seconds"), ("cost: particle-steps", "cost: CPU seconds"), strict=True
):
    for k, (term, term_rows) in enumerate(by_term.items()):
        cost = [row[cost_key] for row in term_rows]
        error = [row["error"] for row in term_rows]
        ax.loglog(
            cost,
            error,
            "o-",
            color=f"C{k}",
            label=f"{paper.PAPER_NAMES[term]} ({term}), order {orders[term]:.2f}",
        )
        for row in term_rows:
            ax.annotate(
                f"dx = {row['dx']:g}",
                (row[cost_key], row["error"]),
                textcoords="offset points",
                xytext=(4, 4),
                fontsize=7,
                color=f"C{k}",
            )
    ax.axhline(TARGET_ERROR, color="grey", ls=":", lw=0.8, label=f"reading level {TARGET_ERROR:.1%}")
    ax.set_xlabel(label)
    ax.set_ylabel("max over t of |max speed / exact - 1|")
    ax.grid(True, which="both", alpha=0.2)
slope_cost = np.array([rows[0]["particle_steps"], rows[-1]["particle_steps"] * 2])
axes[0].loglog(
    slope_cost,
    rows[0]["error"] * (slope_cost / slope_cost[0]) ** (-2.0 / 3.0),
    "k--",
    lw=0.8,
    label="slope -2/3 (second order)",
)
axes[0].legend(fontsize=8, loc="lower left")
for ax in axes:  # ticks at 1, 2 and 5 times each decade, labelled; the other minor ticks unlabelled
    ax.xaxis.set_major_locator(LogLocator(subs=(1.0, 2.0, 5.0)))
    ax.xaxis.set_minor_formatter(NullFormatter())
axes[0].set_title("work precision: Lamb–Oseen, D = 12.4 m, t <= 1 s")
axes[1].set_title(f"the same, CPU time ({backends.DEFAULT} backend, this machine, load {load:.1f})")
fig.tight_layout()

# %% [markdown]
# ## 4. Reading it
#
# Three questions, in this order:
#
# 1. **Slopes.** Is each curve straight, and is its slope $-p/3$ for the
#    order $p$ in the legend? A curve that flattens has stopped converging
#    (here, for example, a boundary or noise error that does not shrink with
#    $dx$).
# 2. **Offsets.** At the reading level, which curve is furthest left — the
#    least cost for that accuracy? The table below gives each term's cost
#    to reach it (interpolated between the runs that bracket it, never
#    extrapolated).
# 3. **Machine.** The particle-steps chart holds on any machine; the CPU
#    chart is this machine at this load (in its title). The work per pair
#    differs a little between the terms (Takeda needs the Hessian factor,
#    MCGVT divides by $r^2$), and a shared machine's load moves the CPU
#    times too: where the two panels disagree on which curve is left, trust
#    the particle-steps and measure the CPU cost on a quiet machine.

# %%
print(f"cost to reach {TARGET_ERROR:.1%} error in the maximum speed:")
reached = {}
for term, term_rows in by_term.items():
    steps_needed = cost_at(term_rows, TARGET_ERROR, "particle_steps")
    seconds_needed = cost_at(term_rows, TARGET_ERROR, "cpu_seconds")
    reached[term] = steps_needed
    if steps_needed is None:
        print(f"  {term:<9} not reached at the spacings run (finest error {term_rows[-1]['error']:.2%})")
    else:
        print(
            f"  {term:<9} {steps_needed:.3g} particle-steps, {seconds_needed:.3g} CPU s; order {orders[term]:.2f}"
        )
cheapest = (
    min((steps, term) for term, steps in reached.items() if steps is not None)[1]
    if any(steps is not None for steps in reached.values())
    else None
)
print(f"cheapest to {TARGET_ERROR:.1%}: {cheapest}" if cheapest else f"no term reaches {TARGET_ERROR:.1%}")

# %% [markdown]
# At this small size the curves are short and the fitted orders rough;
# the study's sweep goes further down in $dx$ and to longer times, where
# the boundary and particle noise decide more (`benchmarks/STUDY_RESULTS.md`).
#
# ## Exercises
#
# Put your number in place of `None` and run the cell after the list.
#
# 1. **The cost exponent.** From section 1, particle-steps grow like
#    $dx^{-k}$. Give $k$. The check fits the runs' own particle-steps
#    against $dx$ (to 10 %: the four boundary rings, whose count grows only
#    like $1/dx$, and the steps shortened to land on output times make the
#    measured exponent a little smaller).
# 2. **Predict a run.** Give the particle-steps of Morris at $dx = 0.124$
#    ($D/dx = 100$) by scaling the finest run with your $k$. The check builds
#    that scene (without running it) and multiplies its particle count by
#    the sound-limited step count (to 10 %: $k = 3$ slightly overestimates,
#    exercise 1).
# 3. **Read the chart.** How many times fewer particle-steps than Takeda
#    does Morris need to reach the reading level? (If either does not reach
#    it, the check says so.)


# %%
def check(name, answer, computed, rel_tol=1e-3):
    """Compare an answer with the value the code computes (printed only once answered)."""
    if computed is None:
        print(f"{name}: cannot be checked at these parameters")
    elif answer is None:
        print(f"{name}: not answered yet — replace None above and run this cell again")
    elif math.isclose(answer, computed, rel_tol=rel_tol):
        print(f"{name}: right ({answer:.6g})")
    else:
        print(f"{name}: {answer:.6g} is not it yet (off by {answer / computed - 1:+.1%})")


answer_1 = None  # k
answer_2 = None  # particle-steps at dx = 0.124
answer_3 = None  # Takeda's cost / Morris' cost at the reading level

measured_k = -float(
    np.polyfit(
        np.log([r["dx"] for r in by_term["morris"]]),
        np.log([r["particle_steps"] for r in by_term["morris"]]),
        1,
    )[0]
)
check("exercise 1", answer_1, measured_k, rel_tol=0.1)
finer = lamb_oseen.Params(domain="circle", domain_size=DOMAIN_SIZE, dx=0.124, end_time=END_TIME)
finer_particles = scenes.prepare(scenes.get("lamb-oseen"), finer).particles.n
check(
    "exercise 2",
    answer_2,
    finer_particles * scenes.get("lamb-oseen").estimate(finer, "numpy").steps,
    rel_tol=0.1,
)
ratio = (
    None if reached["morris"] is None or reached["takeda"] is None else reached["takeda"] / reached["morris"]
)
check("exercise 3", answer_3, ratio, rel_tol=0.05)

# %% [markdown]
# ## Checks
#
# The claims above, checked (the test suite runs this cell).

# %%
assert all(row["status"] == "ok" for row in rows), rows
# the cost exponent is 3 (2 from the particles, 1 from the steps) to 10 %
assert math.isclose(measured_k, 3.0, rel_tol=0.1), measured_k
# the sound limit binds: each run's steps are its estimate (output times add a few)
for row in rows:
    assert row["estimated_steps"] <= row["steps"] <= 1.1 * row["estimated_steps"] + 25, row
# every term converges (order >= 0.5) and each error falls with dx
for term, term_rows in by_term.items():
    assert orders[term] >= 0.5, (term, orders[term])
    errors = [row["error"] for row in term_rows]
    assert all(later < earlier for earlier, later in zip(errors, errors[1:], strict=False)), (term, errors)
# exercise 2: scaling the finest run with k = 3 predicts the finer run to 10 %
finest = by_term["morris"][-1]
predicted = finest["particle_steps"] * (finest["dx"] / 0.124) ** 3
assert math.isclose(
    predicted, finer_particles * scenes.get("lamb-oseen").estimate(finer, "numpy").steps, rel_tol=0.1
)
print("all checks hold")
