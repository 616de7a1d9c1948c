"""Study cells for the co-rotating vortex pair (docs/scenes.md#vortex-pair; the paper's §5.6, Figures 13–20).

Cells (each writes its runs and figures into its own folder, with every
run on the cell's backend, ``ctx.backend``, and returns its tables, figures
and verdicts as data, :class:`sphref.study.result.CellResult`, with the
paper's claims beside our numbers; each figure's curves are saved beside its
PNG as JSON of the same name):

- ``vortex-pair-viscosity-reading``: which ``nu`` the paper meant. The
  spectral reference solver (:mod:`analytic.vortex_pair`) is run for
  ``nu = pi/100`` (``Re = Gamma/nu = 100``, the paper's formula) and
  ``nu = 0.01`` (its Lamb–Oseen convention ``Gamma/(pi nu)``) to beyond the
  merger, and the merger time and the pair's state at the FEM snapshot times
  (35, 70, 105, 133) are set beside the paper's description of them.
- ``vortex-pair-terms``: max speed against time to ``t = 14`` for morris,
  monaghan and takeda against the shipped spectral reference
  (``analytic.vortex_pair.reference()``, ``nu = pi/100``): error at a few
  times, largest error, run time; figure (``vortex_pair_terms.png``); the
  velocity-noise rows from the particle snapshots.
- ``vortex-pair-variants``: with morris, the EOS variants (Tait gamma 7 —
  the baseline —, Tait gamma 1, linear), initial relaxation and MLS density
  re-initialisation (:mod:`sphref.techniques`): error against the
  reference, largest difference from the baseline, error in ``t in [3, 5]``
  (where the paper saw the linear EOS do worse); figure
  (``vortex_pair_variants.png``).
- ``vortex-pair-nr526-<term>`` (opt-in, one per term): the paper's
  resolution, 526 rings (dx = 30/1048; 870857 particles with even ring
  counts, the paper's 870591 with plain counts), to ``t = 14``; figure
  (``vortex_pair_nr526_<term>.png``). Its estimate measures the throughput
  of a short run at dx = 0.1 on the cell's backend and extrapolates it (hours
  per term; :func:`nr526_estimate_seconds`, evaluated only when asked for).

Our maximum speed is the maximum over particles (the paper's measure); the
reference's is that of the continuous field, so ours is lower by the
sampling error at ``t = 0`` (in the tables) and, later, higher where a few
particles carry velocity noise: the terms cell adds a diagnostic from the
particle snapshots (every 2 s) — the maximum of the Shepard-smoothed velocity
and the particles' deviation from it.

Resolution: ``--quick`` runs dx = 0.3 (8661 particles, 1404 steps to
t = 14; the core radius r0 = 1 is only 3.3 spacings, h = 0.4) and the
spectral viscosity-reading runs at N = 128; ``--full`` runs dx = 0.1 (73063
particles, 4200 steps) and N = 256. Cost: minutes in ``--quick`` on two
cores, hours in ``--full`` and hours per nr = 526 cell; the estimates are
the scene's own (:func:`sphref.study.runs.estimated_seconds`). Measured run
times: benchmarks/STUDY_RESULTS.md.

Command: ``sphref reproduce --quick --only vortex-pair-terms --out runs/study``;
the paper's resolution: ``sphref reproduce --full --only vortex-pair-nr526-morris --out runs/study``.
"""

from __future__ import annotations

import functools
import math
import time
from dataclasses import replace
from pathlib import Path
from typing import TYPE_CHECKING, Any, Callable

import numpy as np

from .. import layouts
from .._types import FloatArray
from ..output import RunRecord, save_figure
from . import paper, tables, verdicts
from .cell import Cell, Context
from .result import Block, CellResult, Figure, Heading, Table, Text, Verdicts, figure, save_figure_data
from .runs import estimated_seconds, run_case, short_status

if TYPE_CHECKING:  # typing only: the scene and the spectral solver are imported where they run
    from analytic.vortex_pair import PairConfig

    from ..scenes.vortex_pair import Params as VortexPairParams
    from ..scenes.vortex_pair import VortexPair

TERMS = ("morris", "monaghan", "takeda")

#: times at which the tables report the error against the reference
REPORT_TIMES = (0.0, 2.0, 6.0, 10.0, 14.0)

#: ring spacing per mode for the terms and variants cells
DX = {"quick": 0.3, "full": 0.1}

#: end time per mode (the reference goes to 14)
END_TIME = {"quick": 14.0, "full": 14.0}

#: particle snapshots every this many seconds (for the velocity-noise diagnostic)
SNAPSHOT_INTERVAL = 2.0

#: the FEM snapshot times of the paper's Figure 13
SNAPSHOT_TIMES = (35.0, 70.0, 105.0, 133.0)


def _scene() -> VortexPair:
    from ..scenes import vortex_pair

    return vortex_pair.VortexPair()


def verdict_blocks(found: list[verdicts.Verdict]) -> list[Block]:
    """A :class:`Verdicts` block of ``found``, or nothing when there is no verdict."""
    return [Verdicts(tuple(found))] if found else []


def _json_values(values: Any) -> list[float | None]:
    """``values`` as floats for a figure's JSON, ``None`` where not finite
    (JSON has no NaN)."""
    return [float(v) if math.isfinite(v) else None for v in np.asarray(values, dtype=float).ravel()]


def _params(mode: str, **changes: Any) -> VortexPairParams:
    from ..scenes import vortex_pair

    base = vortex_pair.Params(dx=DX[mode], end_time=END_TIME[mode], snapshot_interval=SNAPSHOT_INTERVAL)
    return replace(base, **changes)


def _errors(out: RunRecord, reference: dict[str, FloatArray]) -> dict[str, FloatArray]:
    """Relative max-speed error against the reference at the output times (to t = 14)."""
    t = out.series["t"]
    if t.size == 0:
        return {"t": t, "err": t}
    ref = np.interp(t, reference["t"], reference["max_speed"], left=np.nan, right=np.nan)
    return {"t": t, "err": out.series["max_speed"] / ref - 1.0}


def _error_row(out: RunRecord, reference: dict[str, FloatArray]) -> dict[str, Any]:
    e = _errors(out, reference)
    row: dict[str, Any] = {}
    for t in REPORT_TIMES:
        k = np.flatnonzero(np.abs(e["t"] - t) < 1e-6)
        row[f"err_{t:g}"] = (
            100.0 * float(e["err"][k[0]]) if k.size and math.isfinite(e["err"][k[0]]) else None
        )
    finite = e["err"][np.isfinite(e["err"])] if e["t"].size else np.zeros(0)
    row["err_max"] = 100.0 * float(np.max(np.abs(finite))) if finite.size else None
    if finite.size:
        k_max = int(np.nanargmax(np.abs(e["err"])))
        row["t_err_max"] = float(e["t"][k_max])
    window = (e["t"] >= 3.0 - 1e-9) & (e["t"] <= 5.0 + 1e-9) & np.isfinite(e["err"]) if e["t"].size else None
    row["err_3_5"] = (
        100.0 * float(np.max(np.abs(e["err"][window]))) if window is not None and window.any() else None
    )
    row["end_t"] = float(out.series["t"][-1]) if out.series["t"].size else None
    row["n"] = out.n_particles
    row["seconds"] = round(out.wall_seconds, 1)
    row["status"] = short_status(out)
    return row


def _plot(
    curves: list[tuple[str, RunRecord]], reference: dict[str, FloatArray], path: Path, title: str
) -> tuple[Path, Path]:
    """Max speed against time with the reference (left) and the error against
    it in per cent (right); one colour, line style and marker per curve;
    legend below the panels. Saves the curves beside the PNG
    (:func:`sphref.study.result.save_figure_data`); returns the PNG's and the
    data's paths."""
    from matplotlib.figure import Figure as MplFigure

    fig = MplFigure(figsize=(12, 4.6))
    (ax, ax_err) = fig.subplots(1, 2)
    ax.plot(reference["t"], reference["max_speed"], "k-", lw=2.4, alpha=0.35, label="spectral reference")
    drawn: dict[str, Any] = {
        "spectral reference": {
            "t": _json_values(reference["t"]),
            "max_speed": _json_values(reference["max_speed"]),
        }
    }
    for k, (label, out) in enumerate(curves):
        if out.series["t"].size:
            colour, ls, marker = tables.curve_style(k)
            style = {"color": colour, "ls": ls, "marker": marker, "ms": 4, "mfc": "none", "lw": 1.0}
            every = max(1, out.series["t"].size // 12)
            ax.plot(out.series["t"], out.series["max_speed"], markevery=every, label=label, **style)
            e = _errors(out, reference)
            ax_err.plot(e["t"], 100 * e["err"], markevery=every, **style)
            drawn[label] = {
                "t": _json_values(out.series["t"]),
                "max_speed": _json_values(out.series["max_speed"]),
                "error_percent": _json_values(100 * e["err"]),
            }
    ax.set_xlabel("t [s]")
    ax.set_ylabel("max fluid speed [m/s]")
    ax.set_title(title, fontsize=9)
    ax_err.axhline(0.0, color="k", lw=0.8)
    ax_err.set_xlabel("t [s]")
    ax_err.set_ylabel("max-speed error vs reference [%]")
    ax_err.set_title("error against the spectral reference", fontsize=9)
    fig.legend(loc="lower center", ncol=min(4, len(curves) + 1), fontsize=8, frameon=False)
    rows_of_legend = math.ceil((len(curves) + 1) / min(4, len(curves) + 1))
    fig.tight_layout(rect=(0, 0.05 * rows_of_legend + 0.02, 1, 1))
    save_figure(fig, path, dpi=110)  # atomically
    data = save_figure_data(
        path,
        drawn,
        description="the spectral reference's max speed [m/s] against t [s], and per curve (run) its output "
        "times t [s], its max fluid-particle speed [m/s] and its error against the reference [%] "
        "(null where not finite: beyond t = 14, where the reference has no value)",
    )
    return path, data


def run_slug(label: str) -> str:
    """A run folder name from a variant's label: its words before any
    parenthesis or colon, lower case, joined by dashes (``linear EOS (eq. 22)``
    -> ``linear-eos``)."""
    head = label.split("(")[0].split(":")[0]
    words = "".join(ch.lower() if ch.isalnum() else " " for ch in head).split()
    if not words:
        raise ValueError(f"label must contain a letter or digit before '(' or ':', got {label!r}")
    return "-".join(words)


def _error_columns(first: list[tables.Column]) -> list[tables.Column]:
    columns = list(first) + [tables.Column("particles", "n")]
    columns += [tables.Column(f"err t={t:g}", f"err_{t:g}", 2, units="%") for t in REPORT_TIMES]
    columns += [
        tables.Column("max abs err", "err_max", 2, units="%"),
        tables.Column("at t", "t_err_max", units="s"),
        tables.Column("max abs err t in [3,5]", "err_3_5", 2, units="%"),
        tables.Column("reached t", "end_t", units="s"),
        tables.Column("run", "seconds", units="s"),
        tables.Column("status", "status"),
    ]
    return columns


def _reference() -> dict[str, FloatArray]:
    from ..scenes.vortex_pair import load_reference

    return load_reference()


def noise_diagnostic(record: RunRecord, h: float) -> list[dict[str, Any]]:
    """Per particle snapshot: the max particle speed, the max of the
    Shepard-smoothed velocity ``<v>_a = sum_b V_b W_ab v_b / sum_b V_b W_ab``
    (self included; it lowers a smooth peak by O(h^2/s^2), shown by its t = 0
    value), and the particles' deviation from it (rms and max over fluid
    particles): the velocity noise a maximum over particles picks up."""
    from .. import kernel, neighbours

    snap = record.snapshots()
    if snap is None:
        return []
    fluid = ~snap.is_boundary
    mass = snap.mass
    rows = []
    w0 = kernel.normalisation(h)
    for k, t in enumerate(snap.t):
        x, y, vx, vy, rho = (snap.fields[name][k] for name in ("x", "y", "vx", "vy", "rho"))
        i, j = neighbours.pairs_within(x, y, kernel.support_radius(h), half=False)
        w = kernel.value_from_r2((x[i] - x[j]) ** 2 + (y[i] - y[j]) ** 2, h)
        volume = mass / rho
        n = x.size
        weight = np.bincount(i, weights=volume[j] * w, minlength=n) + volume * w0
        ux = (np.bincount(i, weights=volume[j] * w * vx[j], minlength=n) + volume * w0 * vx) / weight
        uy = (np.bincount(i, weights=volume[j] * w * vy[j], minlength=n) + volume * w0 * vy) / weight
        deviation = np.hypot(vx - ux, vy - uy)[fluid]
        rows.append(
            {
                "t": float(t),
                "particle_max": float(np.max(np.hypot(vx, vy)[fluid])),
                "smoothed_max": float(np.max(np.hypot(ux, uy)[fluid])),
                "noise_rms": float(np.sqrt(np.mean(deviation**2))),
                "noise_max": float(deviation.max()),
            }
        )
    return rows


# ---------------------------------------------------------------------------
# the three viscous terms
# ---------------------------------------------------------------------------


def terms_plan(mode: str) -> list[tuple[str, VortexPairParams]]:
    """``(term, params)`` runs of the terms cell (tests replace this)."""
    return [(term, _params(mode, viscous_term=term)) for term in TERMS]


def noise_rows(
    outcomes: list[tuple[str, RunRecord]],
    plan: list[tuple[str, VortexPairParams]],
    reference: dict[str, FloatArray],
) -> list[dict[str, Any]]:
    """The velocity-noise rows of the terms cell: :func:`noise_diagnostic` of
    each run's snapshots, with the errors of both maxima against the reference."""
    found = []
    for (label, out), (_, run_params) in zip(outcomes, plan, strict=True):
        for entry in noise_diagnostic(out, run_params.h_over_dx * run_params.dx):
            ref = float(np.interp(entry["t"], reference["t"], reference["max_speed"]))
            found.append(
                {
                    "term": label,
                    **entry,
                    "ref": ref,
                    "particle_err": 100 * (entry["particle_max"] / ref - 1),
                    "smoothed_err": 100 * (entry["smoothed_max"] / ref - 1),
                }
            )
    return found


def terms_blocks(
    rows: list[dict[str, Any]],
    noise: list[dict[str, Any]],
    params: VortexPairParams,
    speed_figure: Figure | None = None,
) -> list[Block]:
    """The terms cell: the settings, the error table, its verdicts, the figure
    and the velocity-noise table with what it shows (``params``: the first
    run's, which the settings sentence quotes)."""
    n = rows[0]["n"] if rows else 0
    seconds = ", ".join(f"{r['term'].split()[0]} {r['seconds']:.0f} s" for r in rows)
    blocks: list[Block] = [
        Heading("Vortex pair: the three viscous terms against the spectral reference (max speed to t = 14)"),
        Text(
            f"Resolution: dx = {params.dx:g} in D = {params.domain_size:g} ({n} particles, even ring counts, "
            f"h = {params.h_over_dx * params.dx:.3g}; the paper: nr = 526, "
            f"{paper.VORTEX_PAIR_PARTICLES[526]} particles); nu = pi/100 (Re = Gamma/nu = 100, see the "
            "viscosity-reading cell), c = "
            f"{params.sound_speed:g} (Mach 0.08), Tait gamma 7, Delta rho = 0.02, {params.initial_density} "
            f"start density ({START_DENSITY.get(params.initial_density, params.initial_density)}). "
            f"Run times: {seconds}. "
            "Reference: pseudo-spectral Navier–Stokes, L = 80, N = 256 (max of "
            "the continuous field; ours is the "
            "max over particles, so the t = 0 column is the sampling floor)."
        ),
        Text(f"Paper (Figures 15–17, no values printed): *{paper.FIGURE_CLAIMS['fig15-17']}*"),
        Table(tuple(_error_columns([tables.Column("term", "term")])), tuple(rows)),
        *verdict_blocks(terms_verdicts(rows)),
    ]
    unfinished = tables.unfinished_runs_sentence(rows, lambda r: str(r["term"]))
    if unfinished:
        blocks.append(Text(unfinished))
    if speed_figure is not None:
        blocks.append(speed_figure)
    if noise:
        columns = [
            tables.Column("term", "term"),
            tables.Column("t", "t", units="s"),
            tables.Column("particle max err", "particle_err", 2, units="%"),
            tables.Column("smoothed max err", "smoothed_err", 2, units="%"),
            tables.Column("|v - <v>| rms", "noise_rms", 2, units="m/s"),
            tables.Column("|v - <v>| max", "noise_max", 2, units="m/s"),
        ]
        blocks += [
            Heading("Why the particle maximum runs above the reference: velocity noise", level=4),
            Text(
                "Per particle snapshot: the error of the max over particles, the error of the max of the "
                "Shepard-smoothed (kernel-averaged) velocity, which lowers a smooth peak by O(h^2/s^2) (its "
                "t = 0 value is that bias), and the particles' deviation from the smoothed field."
            ),
            Table(tuple(columns), tuple(noise)),
        ]
        late = [r for r in noise if r["t"] >= 6.0]
        early = [r for r in noise if 0.0 < r["t"] <= 2.0]
        if late and early:
            blocks.append(
                Text(
                    "From t = 6 on, the largest particle deviation from the smoothed field reaches "
                    f"{max(r['noise_max'] for r in late):.3f} (against "
                    f"{max(r['noise_max'] for r in early):.3f} by t = 2), while the smoothed maximum stays "
                    f"{min(r['smoothed_err'] for r in late):+.1f} to "
                    f"{max(r['smoothed_err'] for r in late):+.1f} % from the reference"
                    + (
                        ": the excess of the particle maximum is carried by a few noisy particles, not by "
                        "the resolved flow."
                        if max(r["smoothed_err"] for r in late) < 0.0 < max(r["particle_err"] for r in late)
                        else "."
                    )
                )
            )
    return blocks


def terms_cell(ctx: Context) -> CellResult:
    scene = _scene()
    reference = _reference()
    plan = terms_plan(ctx.mode)
    outcomes = []
    rows = []
    for term, params in plan:
        out = run_case(scene, params, ctx.dir / term, backend=ctx.backend, progress=ctx.mode == "full")
        outcomes.append((f"{term} ({paper.PAPER_NAMES[term]})", out))
        rows.append({"term": f"{term} ({paper.PAPER_NAMES[term]})", **_error_row(out, reference)})
    params = plan[0][1]
    image, data = _plot(
        outcomes,
        reference,
        ctx.dir / "vortex_pair_terms.png",
        f"vortex pair, dx = {params.dx:g} m, nu = {params.nu:.4g} m^2/s, c = {params.sound_speed:g} m/s",
    )
    speed_figure = figure(
        image,
        "Vortex pair: max speed against time (left) and error against the "
        "spectral reference (right), the three terms",
        data,
        cell_dir=ctx.dir,
    )
    noise = noise_rows(outcomes, plan, reference)
    n = rows[0]["n"] if rows else 0
    reduced = (
        f"vortex pair at dx = {params.dx:g} ({n} particles) instead of the paper's nr "
        f"= 526 ({paper.VORTEX_PAIR_PARTICLES[526]} particles; opt-in cells "
        "vortex-pair-nr526-*)"
    )
    return CellResult(
        tuple(terms_blocks(rows, noise, params, speed_figure)),
        reduced=reduced if ctx.mode == "quick" else None,
        data={"rows": rows, "noise": noise},
    )


# ---------------------------------------------------------------------------
# EOS, relaxation, density re-initialisation
# ---------------------------------------------------------------------------


def variants_plan(mode: str) -> list[tuple[str, VortexPairParams]]:
    """``(label, params)`` runs of the variants cell, the baseline first (tests replace this)."""
    plan = [
        ("baseline: Tait gamma 7", _params(mode)),
        ("Tait gamma 1", _params(mode, eos="tait-gamma1")),
        ("linear EOS (eq. 22)", _params(mode, eos="linear")),
        ("initial relaxation (K < K0/10, tau = 1)", _params(mode, relax=True, relax_damping_time=1.0)),
    ]
    for every in (10,) if mode == "quick" else (5, 20):
        plan.append((f"MLS density re-initialisation every {every} steps", _params(mode, reinit_every=every)))
    plan.append(
        ("start density balanced (no interaction pressure)", _params(mode, initial_density="balanced"))
    )
    plan.append(
        ("Delta rho = 0 (no background pressure; negative in the cores)", _params(mode, delta_rho=0.0))
    )
    # it moved the curve by 0.0003 % (benchmarks/STUDY_RESULTS.md): quick mode saves the run
    if mode == "full":
        plan.append((TWIN, _params(mode, cfl=0.12499)))
    return plan


#: the variant that changes nothing physical (dt by 1e-4 relative): its
#: distance from the baseline is the noise floor of the max-over-particles curve
TWIN = "noise twin: CFL 0.12499 instead of 0.125"


def variants_columns() -> list[tables.Column]:
    """The columns of the variants cell's table."""
    columns = _error_columns([tables.Column("variant", "variant")])
    columns.insert(-3, tables.Column("max abs diff from baseline", "diff_base", 3, units="%"))
    columns.insert(-1, tables.Column("note", "note"))
    return columns


def variants_blocks(
    rows: list[dict[str, Any]], params: VortexPairParams, speed_figure: Figure | None = None
) -> list[Block]:
    """The variants cell: the settings, the table, its verdicts, the sentences
    on our own variants and the figure (``params``: the baseline's)."""
    blocks: list[Block] = [
        Heading("Vortex pair: equation of state, initial relaxation and density re-initialisation (morris)"),
        Text(
            f"dx = {params.dx:g}, everything else as in the terms cell (baseline: Tait gamma 7, Delta rho = "
            f"0.02, {params.initial_density} start density). The last rows are ours, not the paper's: the "
            "start density without the pressure of the two fields' interaction, no background pressure, and "
            "(in --full) a noise twin (the time step changed by 1e-4, nothing physical) whose distance from "
            "the baseline shows how sensitive the max-over-particles curve is to a tiny perturbation. Paper: "
            f"*{paper.FIGURE_CLAIMS['fig20']}* "
            f"*{paper.FIGURE_CLAIMS['relaxation']}* *{paper.FIGURE_CLAIMS['reinit']}*"
        ),
        Table(tuple(variants_columns()), tuple(rows)),
        *verdict_blocks(variants_verdicts(rows)),
    ]
    sentences = own_variant_sentences(rows)
    if sentences:
        blocks.append(Text(" ".join(sentences)))
    unfinished = tables.unfinished_runs_sentence(rows, lambda r: str(r["variant"]))
    if unfinished:
        blocks.append(Text(unfinished))
    if speed_figure is not None:
        blocks.append(speed_figure)
    return blocks


def variants_cell(ctx: Context) -> CellResult:
    scene = _scene()
    reference = _reference()
    plan = variants_plan(ctx.mode)
    outcomes = []
    rows = []
    for k, (label, params) in enumerate(plan):
        out = run_case(
            scene,
            params,
            ctx.dir / f"{k}-{run_slug(label)}",
            backend=ctx.backend,
            progress=ctx.mode == "full",
        )
        outcomes.append((label, out))
        row = {"variant": label, **_error_row(out, reference)}
        rows.append(row)
    base = outcomes[0][1]
    for row, (_, out) in zip(rows, outcomes, strict=True):
        n = min(out.series["t"].size, base.series["t"].size)
        if n and out.ok:
            diff = out.series["max_speed"][:n] / base.series["max_speed"][:n] - 1.0
            row["diff_base"] = 100.0 * float(np.max(np.abs(diff)))
        relax_info = _relax_info(out)
        row["note"] = relax_info
    params = plan[0][1]
    image, data = _plot(
        outcomes,
        reference,
        ctx.dir / "vortex_pair_variants.png",
        f"vortex pair variants (morris), dx = {params.dx:g} m",
    )
    speed_figure = figure(
        image,
        "Vortex pair variants: max speed (left) and error against the spectral reference (right)",
        data,
        cell_dir=ctx.dir,
    )
    reduced = (
        f"vortex-pair variants at dx = {params.dx:g} with morris only, density "
        "re-initialisation every 10 steps only (the paper: 5-20), no noise twin"
    )
    return CellResult(
        tuple(variants_blocks(rows, params, speed_figure)),
        reduced=reduced if ctx.mode == "quick" else None,
        data={"rows": rows},
    )


#: what each start density of the scene is (its ``initial_density`` option)
START_DENSITY = {
    "poisson": "the exact incompressible pressure of the initial two-vortex field, from "
    "lap P = 2 rho det(grad u) (each vortex's own balance plus an FFT Poisson solve for their "
    "interaction), turned into a density through the EOS",
    "balanced": "each vortex's own cyclostrophic balance, without the interaction pressure",
    "uniform": "rho_0 everywhere",
}


def _by_term(rows: list[dict[str, Any]]) -> dict[str, dict[str, Any]]:
    return {r["term"].split()[0]: r for r in rows if r["err_max"] is not None and r["status"] == "ok"}


def terms_verdicts(rows: list[dict[str, Any]]) -> list[verdicts.Verdict]:
    """Figs 15–17 from the terms cell's rows: MCGVT and MVT on the reference,
    TVT departing from it (worse than both by more than the factor)."""
    done = _by_term(rows)
    found = []
    if {"monaghan", "morris"} <= set(done):
        found.append(
            verdicts.accuracy(
                "Figs 15–17: MCGVT and MVT agree with the reference",
                {"MCGVT": done["monaghan"]["err_max"], "MVT": done["morris"]["err_max"]},
                what="largest |error| of the max speed against the spectral reference to t = 14",
            )
        )
        if "takeda" in done:
            worse = max(done["monaghan"]["err_max"], done["morris"]["err_max"])
            tv = done["takeda"]
            found.append(
                verdicts.effect(
                    "Figs 15–17: TVT departs from the reference, unlike MCGVT and MVT",
                    present=tv["err_max"] > verdicts.FACTOR * worse,
                    expected=True,
                    evidence=f"largest |error| TVT {tv['err_max']:.2f} % (at t = {tv['t_err_max']:g}) "
                    "against "
                    f"{worse:.2f} % for the worse of the other two (departs: more than {verdicts.FACTOR:g} "
                    "times)",
                )
            )
    return found


def _variant(rows: list[dict[str, Any]], prefix: str) -> dict[str, Any] | None:
    return next((r for r in rows if r["variant"].startswith(prefix) and r.get("err_max") is not None), None)


def variants_verdicts(rows: list[dict[str, Any]]) -> list[verdicts.Verdict]:
    """Fig. 20 and the relaxation / re-initialisation claims from the variants
    cell's rows (the baseline first)."""
    base = rows[0]
    found = []
    g1 = _variant(rows, "Tait gamma 1")
    if g1 is not None and g1.get("diff_base") is not None:
        found.append(
            verdicts.effect(
                "Fig. 20: Tait gamma 1 and gamma 7 give alike curves",
                present=g1["diff_base"] <= verdicts.SAME_CURVE_PP,
                expected=True,
                evidence=f"the gamma 1 curve is at most {g1['diff_base']:.2f} % from gamma 7's "
                "(alike: within "
                f"{verdicts.SAME_CURVE_PP:g} points)",
            )
        )
    lin = _variant(rows, "linear")
    if lin is not None and lin.get("err_3_5") is not None and base.get("err_3_5"):
        ratio = lin["err_3_5"] / base["err_3_5"]
        evidence = (
            f"largest |error| in t in [3, 5]: linear {lin['err_3_5']:.2f} %, Tait gamma 7 "
            f"{base['err_3_5']:.2f} %, {ratio:.2f} times (slightly worse: more, but within a factor "
            f"{verdicts.FACTOR:g})"
        )
        outcome = (
            verdicts.NOT_REPRODUCED
            if ratio <= 1.0
            else verdicts.AGREES
            if ratio <= verdicts.FACTOR
            else verdicts.DIFFERS
        )
        found.append(
            verdicts.Verdict("Fig. 20: the linear EOS is slightly worse for t in [3, 5]", outcome, evidence)
        )
    relax = _variant(rows, "initial relaxation")
    if relax is not None:
        gain = base["err_max"] - relax["err_max"]
        found.append(
            verdicts.effect(
                "§5.6: initial relaxation gives no appreciable improvement",
                present=gain > verdicts.SAME_CURVE_PP,
                expected=False,
                evidence=f"largest |error| {relax['err_max']:.2f} % against the baseline's "
                f"{base['err_max']:.2f} % "
                f"(appreciable: more than {verdicts.SAME_CURVE_PP:g} points better)",
            )
        )
    for r in (x for x in rows if x["variant"].startswith("MLS density") and x.get("diff_base") is not None):
        found.append(
            verdicts.effect(
                f"§5.6: {r['variant']} changes the results negligibly",
                present=r["diff_base"] <= verdicts.SAME_CURVE_PP,
                expected=True,
                evidence=f"it moves the curve by up to {r['diff_base']:.2f} % from the baseline (negligible: "
                f"within {verdicts.SAME_CURVE_PP:g} points; largest |error| {r['err_max']:.2f} % against "
                f"{base['err_max']:.2f} %)",
            )
        )
    return found


def own_variant_sentences(rows: list[dict[str, Any]]) -> list[str]:
    """Sentences on the variants that are ours, not the paper's (no verdict): the
    noise twin, the balanced start density, Delta rho = 0, and where the linear
    EOS's largest error falls."""
    base = rows[0]
    sentences = []
    lin = _variant(rows, "linear")
    if lin is not None and lin.get("t_err_max") is not None:
        sentences.append(
            f"The linear EOS's largest error, {lin['err_max']:.1f} %, comes at t = {lin['t_err_max']:g}"
            + (
                ", in the start-up: a few particles kicked by the background pressure c^2 rho of eq. 22 "
                "(docs/investigations.md#linear-eos-spike)."
                if lin["t_err_max"] < 2.0
                else "."
            )
        )
    twin = _variant(rows, "noise twin")
    if twin is not None and twin.get("diff_base") is not None:
        sentences.append(
            f"The noise twin moves the curve by up to {twin['diff_base']:.2g} % from the baseline: "
            + (
                "differences well above that are the variants' own."
                if twin["diff_base"] < 0.1
                else "differences below that are particle noise, not the variant."
            )
        )
    for prefix in ("start density balanced", "Delta rho = 0"):
        r = _variant(rows, prefix)
        if r is not None:
            change = r["err_max"] - base["err_max"]
            sentences.append(
                f"{r['variant']} (ours, no claim of the paper): largest error {r['err_max']:.2f} % "
                "against the "
                f"baseline's {base['err_max']:.2f} % ({change:+.2f} points), the curve moved by up to "
                f"{r.get('diff_base', float('nan')):.2f} %."
            )
    return sentences


def _relax_info(out: RunRecord) -> str | None:
    config = out.config
    if config.get("relax"):
        return (
            f"relaxed {config.get('relax_steps')} steps (t = {config.get('relax_damped_time', 0):.2f}), "
            f"K {config.get('relax_kinetic_energy_start', 0):.3g} -> "
            f"{config.get('relax_kinetic_energy_end', 0):.3g}, rms shift "
            f"{config.get('relax_rms_displacement', 0):.3g}"
        )
    return None


# ---------------------------------------------------------------------------
# which viscosity the paper meant
# ---------------------------------------------------------------------------


def reading_plan(mode: str) -> list[tuple[str, PairConfig]]:
    """Spectral configurations ``(label, PairConfig)`` of the viscosity-reading cell."""
    from analytic.vortex_pair import REFERENCE_CONFIG

    grid: dict[str, Any] = {"quick": dict(n=128, dt=0.2), "full": dict(n=256, dt=0.1)}[mode]
    t_end = 150.0 if mode == "quick" else 200.0
    return [
        (
            "nu = pi/100 (Re = Gamma/nu = 100, the paper's formula)",
            replace(REFERENCE_CONFIG, nu=math.pi / 100, t_end=t_end, output_interval=1.0, **grid),
        ),
        (
            "nu = 0.01 (Re = Gamma/(pi nu) = 100, the Lamb-Oseen convention)",
            replace(REFERENCE_CONFIG, nu=0.01, t_end=t_end, output_interval=1.0, **grid),
        ),
    ]


def reading_columns() -> list[tables.Column]:
    """The columns of the viscosity-reading cell's table."""
    columns = [
        tables.Column("reading", "reading"),
        tables.Column("nu", "nu", 4, units="m^2/s"),
        tables.Column("merger t (ours, spectral)", "merger", 3, units="s"),
    ]
    columns += [tables.Column(f"a/b at t={ts:g}", f"ab_{ts:g}", 2) for ts in SNAPSHOT_TIMES]
    columns += [tables.Column("run", "seconds", units="s")]
    return columns


def reading_blocks(rows: list[dict[str, Any]], grid: PairConfig) -> list[Block]:
    """The viscosity-reading cell: the two readings, the table, which reading
    the paper's description fits and the verdicts (``grid``: the spectral
    solver's box, grid and step, quoted)."""
    blocks: list[Block] = [
        Heading("Vortex pair: which viscosity? (Re = Gamma/nu or Gamma/(pi nu))"),
        Text(
            "The paper writes Re = Gamma/nu = 100 for the pair (nu = pi/100) but defines Re = Gamma/(pi nu) "
            "for the Lamb–Oseen vortex (which would make nu = 0.01). Its FEM snapshots (Figure 13, the "
            "images are not in the scan) are described as: t = 35 two elliptically deformed cores; t = 70 "
            "and 105 the diffusive stage (separate cores growing until a/b = 0.22); t = 133 merging. Merger "
            "below: the time the two vorticity maxima coalesce (analytic.vortex_pair.merger_time); a: "
            "second-moment core radius, b: "
            f"centroid separation. Spectral solver: L = {grid.box:g}, N = {grid.n}, dt = {grid.dt:g}."
        ),
        Table(tuple(reading_columns()), tuple(rows)),
    ]
    if len(rows) == 2 and all(math.isfinite(r["merger"]) for r in rows):
        a, b = rows[0]["merger"], rows[1]["merger"]
        closer = rows[0] if abs(a - 133.0) < abs(b - 133.0) else rows[1]
        blocks.append(
            Text(
                f"Merger at t = {a:.1f} (nu = pi/100) and t = {b:.1f} (nu = 0.01). The paper's description "
                "(separate cores at t = 70 and 105, merging at 133) is closer to "
                f"{closer['reading'].split(' (')[0]}"
                + ("; with nu = pi/100 the pair has merged before the t = 70 snapshot" if a < 70.0 else "")
                + ("; with nu = 0.01 it has merged before the t = 105 snapshot" if b < 105.0 else "")
                + (", so neither reading fits the description exactly" if a < 70.0 and b < 105.0 else "")
                + ". Our comparison runs use nu = pi/100 "
                "nonetheless: it is the formula the paper states for the pair and the one the shipped "
                "reference (our only quantitative comparison, to t = 14) is computed for."
            )
        )
    blocks += verdict_blocks(reading_verdicts(rows))
    return blocks


def reading_cell(ctx: Context) -> CellResult:
    """The spectral solver (no particles: the cell's backend is not used) for
    both readings of the viscosity, to beyond the merger."""
    from analytic.vortex_pair import merger_time, run_pair

    rows: list[dict[str, Any]] = []
    plan = reading_plan(ctx.mode)
    for label, config in plan:
        started = time.perf_counter()
        series = run_pair(config)
        row: dict[str, Any] = {
            "reading": label,
            "nu": config.nu,
            "merger": merger_time(series),
            "seconds": round(time.perf_counter() - started, 1),
        }
        for ts in SNAPSHOT_TIMES:
            k = np.flatnonzero(np.abs(series["t"] - ts) < 1e-6)
            if k.size:
                row[f"ab_{ts:g}"] = float(series["core_radius"][k[0]] / series["separation"][k[0]])
        rows.append(row)
    grid = plan[0][1]
    reduced = f"spectral viscosity-reading runs at N = {grid.n}, dt = {grid.dt:g} (full: N = 256)"
    return CellResult(
        tuple(reading_blocks(rows, grid)),
        reduced=reduced if ctx.mode == "quick" else None,
        data={"rows": rows},
    )


def reading_verdicts(rows: list[dict[str, Any]]) -> list[verdicts.Verdict]:
    """Fig. 13's description (separate cores at the t = 70 and 105 snapshots,
    merging at 133) against each reading's spectral merger time: it fits when
    the merger comes after t = 105 and no later than 133 plus the trend margin."""
    latest = SNAPSHOT_TIMES[-1] * (1.0 + verdicts.TREND)
    found = []
    for r in rows:
        merger = r["merger"]
        fits = math.isfinite(merger) and SNAPSHOT_TIMES[-2] < merger <= latest
        found.append(
            verdicts.effect(
                f"Fig. 13 (FEM): separate cores at t = 70 and 105, merging near t = 133, for "
                f"{r['reading'].split(' (')[0]}",
                present=fits,
                expected=True,
                evidence=f"our spectral merger time {merger:.1f} (fits: after {SNAPSHOT_TIMES[-2]:g} and by "
                f"{latest:.0f})",
            )
        )
    return found


# ---------------------------------------------------------------------------
# the paper's resolution (opt-in)
# ---------------------------------------------------------------------------


def nr526_estimate_seconds(term: str, backend: str, *, probe_dx: float = 0.1, probe_steps: int = 10) -> float:
    """Measured seconds per particle-step of a short run at ``probe_dx`` with
    ``backend`` (after one warm-up step), extrapolated to 526 rings and t = 14
    (the steps of the scene's own estimate). Builds and steps a pair: call it
    only when the estimate is wanted (seconds)."""
    from ..scenes import simulation, vortex_pair

    params = vortex_pair.Params(dx=probe_dx, viscous_term=term)
    setup = _scene().build(params)
    sim = simulation(setup, params, backend=backend)
    sim.run(1e9, max_steps=1)
    started = time.perf_counter()
    sim.run(1e9, max_steps=1 + probe_steps)
    per_particle_step = (time.perf_counter() - started) / (probe_steps * setup.particles.n)
    full = vortex_pair.Params(viscous_term=term)
    estimate = _scene().estimate(full, backend)
    if estimate is None:  # pragma: no cover - the pair always estimates its cost
        raise ValueError("the vortex-pair scene gives no cost estimate")
    return per_particle_step * _nr526_particles(full) * estimate.steps


def _plan_estimate(plan: list[tuple[str, VortexPairParams]], backend: str) -> float:
    """Estimated wall seconds of a plan's runs with ``backend``
    (:func:`sphref.study.runs.estimated_seconds`, the scene's own estimate)."""
    scene = _scene()
    return sum(estimated_seconds(scene, params, backend) for _, params in plan)


def terms_estimate(mode: str, backend: str) -> float:
    """Estimated wall seconds of the terms cell in ``mode`` with ``backend``."""
    return _plan_estimate(terms_plan(mode), backend)


def variants_estimate(mode: str, backend: str) -> float:
    """Estimated wall seconds of the variants cell in ``mode`` with ``backend``."""
    return _plan_estimate(variants_plan(mode), backend)


def nr526_estimate(term: str, mode: str, backend: str) -> float:
    """The estimate of an nr = 526 cell (the same in both modes): the probe of
    :func:`nr526_estimate_seconds`, run when the estimate is asked for."""
    return nr526_estimate_seconds(term, backend)


def _nr526_particles(params: VortexPairParams) -> int:
    """Particles of the pair at the paper's 526 rings (boundary rings included)."""
    from ..scenes import vortex_pair

    return layouts.ring_particle_count(vortex_pair.PAPER_RINGS, even=params.even_counts)


def nr526_verdict_blocks(term: str, row: dict[str, Any]) -> list[Block]:
    """The verdict of an nr = 526 cell: MCGVT and MVT judged on their own
    against the reference (Figs 15–17); TVT's departure needs the other two,
    so its cell says why it has none (as it does for a run that did not finish)."""
    if term == "takeda":
        return [
            Text(
                "*No verdict in this cell: TVT's departure is judged against the other two terms (the "
                "vortex-pair-terms cell).*"
            )
        ]
    if row.get("err_max") is None or row.get("status") != "ok":
        return [Text("*No verdict: the run did not finish.*")]
    name = paper.PAPER_NAMES[term]
    return verdict_blocks(
        [
            verdicts.accuracy(
                f"Figs 15–17 (nr = 526): {name} agrees with the reference",
                {name: row["err_max"]},
                what="largest |error| of the max speed against the spectral reference to t = 14",
            )
        ]
    )


def nr526_columns() -> list[tables.Column]:
    """The columns of an nr = 526 cell's table."""
    columns = _error_columns([tables.Column("term", "term")])
    columns.insert(2, tables.Column("particles (paper)", "n_paper"))
    columns.insert(-2, tables.Column("estimated", "estimate", units="s"))
    return columns


def nr526_blocks(term: str, row: dict[str, Any], speed_figure: Figure | None = None) -> list[Block]:
    """An nr = 526 cell: the paper's claim, the run's row, its largest error,
    the verdict and the figure."""
    blocks: list[Block] = [
        Heading(f"Vortex pair at the paper's resolution (nr = 526), {term}"),
        Text(f"Paper: *{paper.FIGURE_CLAIMS['fig15-17']}*"),
        Table(tuple(nr526_columns()), (row,)),
        Text(
            "Largest error against the reference to t = 14: "
            + (
                f"{row['err_max']:.2f} %."
                if row["err_max"] is not None
                else "not available (the run did not finish)."
            )
        ),
        *nr526_verdict_blocks(term, row),
    ]
    if speed_figure is not None:
        blocks.append(speed_figure)
    return blocks


def _nr526_cell(term: str) -> Callable[[Context], CellResult]:
    def run(ctx: Context) -> CellResult:
        from ..scenes import vortex_pair

        estimate = nr526_estimate_seconds(term, ctx.backend)
        print(
            f"  [vortex-pair nr = 526, {term}] estimated run time {estimate / 3600:.1f} h "
            f"(measured throughput at dx = 0.1 with {ctx.backend}, extrapolated); starting",
            flush=True,
        )
        params = vortex_pair.Params(viscous_term=term, snapshot_interval=7.0)
        out = run_case(_scene(), params, ctx.dir / term, backend=ctx.backend, progress=True)
        reference = _reference()
        row = {
            "term": f"{term} ({paper.PAPER_NAMES[term]})",
            **_error_row(out, reference),
            "n_paper": paper.VORTEX_PAIR_PARTICLES[526],
            "estimate": round(estimate),
        }
        image, data = _plot(
            [(term, out)],
            reference,
            ctx.dir / f"vortex_pair_nr526_{term}.png",
            f"vortex pair, nr = 526, {term}",
        )
        speed_figure = figure(
            image, f"Vortex pair nr = 526, {term}: max speed and error", data, cell_dir=ctx.dir
        )
        return CellResult(tuple(nr526_blocks(term, row, speed_figure)), data={"rows": [row]})

    return run


def cells() -> list[Cell]:
    """The vortex-pair cells of the study (see module docstring). Nothing runs
    here: each estimate is a callable, evaluated when asked for."""
    section = "Co-rotating vortex pair"
    cells_ = [
        # the spectral solver, no scene run: no estimate of the one cost model (seconds to minutes)
        Cell("vortex-pair-viscosity-reading", section, reading_cell),
        Cell("vortex-pair-terms", section, terms_cell, estimate=terms_estimate),
        Cell("vortex-pair-variants", section, variants_cell, estimate=variants_estimate),
    ]
    for term in TERMS:
        cells_.append(
            Cell(
                f"vortex-pair-nr526-{term}",
                section,
                _nr526_cell(term),
                opt_in=True,
                estimate=functools.partial(nr526_estimate, term),
            )
        )
    return cells_
