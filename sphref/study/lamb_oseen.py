"""Study cells for the Lamb–Oseen vortex (docs/scenes.md#lamb-oseen; the paper's Table V, Figures 8–12).

Cells (each writes its runs and figures into its own folder, with every
run on the cell's backend, ``ctx.backend``, and returns its tables, figures
and verdicts as data, :class:`sphref.study.result.CellResult`, with the
paper's values or claims beside ours):

- ``lamb-oseen-table-v``: the Table V matrix (circle D = 12.4 at dx 0.2,
  0.1, 0.05; 24.8 at 0.2, 0.1; 49.6 at 0.2; square D = 24.8 at 0.2, 0.1,
  0.05) for morris, monaghan and takeda to ``t = 10``: particle counts (ours
  beside the paper's), relative max-speed error against the exact
  ``0.63817 q r0^2 / s`` at t = 1, 5, 10 and its largest magnitude, run time,
  status (a blow-up is a row, not a crash); a figure of max speed against time
  with the exact curve per case (``lamb_oseen_max_speed.png``, its data in
  ``lamb_oseen_max_speed.json``); and the domain-size effect (D = 12.4 vs 24.8
  vs 49.6 at dx = 0.2, the paper's Figures 8–10 claim;
  ``lamb_oseen_domain_size.png`` and ``.json``).
- ``lamb-oseen-reynolds``: MCGVT (monaghan) at Re = 2 q r0^2 / nu = 10, 100,
  1000, 10000 (nu = 0.1 ... 0.0001) at ``t = 1``, D = 24.8 (the paper's
  Figure 12), with the binding time-step criterion and the two limits.

``--quick`` runs the dx = 0.2 cases only: circle D = 12.4 and 24.8 with
all three terms, circle 49.6 and square 24.8 with morris only; the Reynolds
cell at dx = 0.2. ``--full`` runs all nine cases with all three terms (case
9 alone is 251001 particles and about 6000 steps per term) and the Reynolds cell
at dx = 0.1. Cost: minutes in ``--quick``, hours in ``--full`` on two cores;
each run's estimated time is printed before it starts
(:func:`sphref.study.runs.estimated_seconds`, the scene's own estimate);
measured times: benchmarks/STUDY_RESULTS.md.

Command: ``sphref reproduce --quick --only lamb-oseen-table-v --out runs/study``.
"""

from __future__ import annotations

import math
from collections.abc import Callable
from dataclasses import dataclass
from pathlib import Path
from typing import TYPE_CHECKING, Any

import numpy as np

from ..output import RunRecord, save_figure
from . import paper, tables, verdicts
from .cell import Cell, Context
from .result import Block, CellResult, Figure, Heading, Table, Text, Verdicts, figure, save_figure_data
from .runs import estimated_seconds, run_case, short_status

if TYPE_CHECKING:  # typing only: the scene is imported where it runs
    from ..scenes.lamb_oseen import LambOseen
    from ..scenes.lamb_oseen import Params as LambOseenParams

TERMS = ("morris", "monaghan", "takeda")

#: the times at which the table reports the error
REPORT_TIMES = (1.0, 5.0, 10.0)


# ---------------------------------------------------------------------------
# Table V matrix
# ---------------------------------------------------------------------------


@dataclass(frozen=True)
class CaseRun:
    """One run of the matrix: a Table V case, a term, an end time."""

    case: paper.LambOseenCase
    term: str
    end_time: float = 10.0


def _case(case_id: int) -> paper.LambOseenCase:
    return next(c for c in paper.TABLE_V if c.case_id == case_id)


def table_v_plan(mode: str) -> list[CaseRun]:
    """The runs of the Table V cell in ``mode`` (tests replace this)."""
    if mode == "full":
        return [CaseRun(c, term) for c in paper.TABLE_V for term in TERMS]
    plan = [CaseRun(_case(cid), term) for cid in (1, 4) for term in TERMS]
    plan += [CaseRun(_case(6), "morris"), CaseRun(_case(7), "morris")]
    return plan


TABLE_V_REDUCED = (
    "only the dx = 0.2 cases of Table V ran: circle D = 12.4 and 24.8 (cases 1, 4) with all "
    "three terms, circle D = 49.6 (case 6) and square D = 24.8 (case 7) with morris only; "
    "cases 2, 3, 5, 8, 9 (dx = 0.1, 0.05) were not run"
)


def _case_params(run: CaseRun) -> LambOseenParams:
    from ..scenes import lamb_oseen

    c = run.case
    return lamb_oseen.Params(
        domain=c.domain,
        domain_size=c.diameter,
        dx=c.dx,
        viscous_term=run.term,
        end_time=run.end_time,
        snapshot_interval=run.end_time,
    )


def _run_name(run: CaseRun) -> str:
    return f"case{run.case.case_id}-{run.case.domain}-D{run.case.diameter:g}-dx{run.case.dx:g}-{run.term}"


def _scene() -> LambOseen:
    from ..scenes import lamb_oseen

    return lamb_oseen.LambOseen()


def table_v_columns() -> list[tables.Column]:
    """The columns of the Table V matrix."""
    columns = [
        tables.Column("case", "case"),
        tables.Column("domain", "domain"),
        tables.Column("D", "D", units="m"),
        tables.Column("dx", "dx", units="m"),
        tables.Column("term", "term"),
        tables.Column("particles (ours)", "n"),
        tables.Column("particles (paper)", "n_paper"),
    ]
    columns += [tables.Column(f"err t={t:g}", f"err_{t:g}", 2, units="%") for t in REPORT_TIMES]
    columns += [
        tables.Column("max abs err", "err_max", 2, units="%"),
        tables.Column("reached t", "end_t", units="s"),
        tables.Column("run", "seconds", units="s"),
        tables.Column("status", "status"),
    ]
    return columns


def _table_v_row(run: CaseRun, out: RunRecord) -> dict[str, Any]:
    row: dict[str, Any] = {
        "case": run.case.case_id,
        "domain": run.case.domain,
        "D": run.case.diameter,
        "dx": run.case.dx,
        "term": f"{run.term} ({paper.PAPER_NAMES[run.term]})",
        "n": out.n_particles,
        "n_paper": run.case.n_particles,
        "seconds": round(out.wall_seconds, 1),
        "status": short_status(out),
    }
    for t in REPORT_TIMES:
        err = out.value_at("max_speed_relative_error", t)
        row[f"err_{t:g}"] = None if err is None else 100.0 * err
    errs = out.series.get("max_speed_relative_error")
    row["err_max"] = None if errs is None or errs.size == 0 else 100.0 * float(np.nanmax(np.abs(errs)))
    row["end_t"] = float(out.series["t"][-1]) if out.series["t"].size else None
    return row


def verdict_blocks(found: list[verdicts.Verdict], investigated: str | None = None) -> list[Block]:
    """A :class:`Verdicts` block of ``found``, or nothing when there is no verdict."""
    return [Verdicts(tuple(found), investigated=investigated)] if found else []


def _json_values(values: Any) -> list[float | None]:
    """``values`` as floats for a figure's JSON, ``None`` where not finite
    (JSON has no NaN)."""
    return [float(v) if math.isfinite(v) else None for v in np.asarray(values, dtype=float).ravel()]


def table_v_blocks(
    rows: list[dict[str, Any]],
    curves: dict[CurveKey, tuple[list[float], list[float]]],
    settings: LambOseenParams,
    max_speed_figure: Figure | None = None,
) -> list[Block]:
    """The Table V part of the cell: the settings, the matrix, where the
    errors lie, the verdicts and the max-speed figure (``settings``: the
    parameters the sentence on the set-up quotes)."""
    first = settings
    finished = [r for r in rows if r["status"] == "ok" and r["err_10"] is not None]
    blocks: list[Block] = [
        Heading("Lamb–Oseen: Table V matrix (max-speed error against the exact solution)"),
        Text(
            f"q = {first.q:g}, r0 = {first.r0:g}, nu = {first.nu:g} (Re = 10), "
            f"c = {first.sound_speed:g}, EOS {first.eos} with Delta rho = {first.delta_rho:g}, "
            f"{first.initial_density} start density, "
            f"{first.boundary_rows} fixed boundary rows, h = {first.h_over_dx:g} dx, CFL {first.cfl:g} (the "
            "scene's defaults). Error = our max fluid-particle speed / exact max speed - 1, in per cent. The "
            "paper prints no error values for Table V (only the particle counts and figures); its claim: "
            f"*{paper.FIGURE_CLAIMS['fig8-10']}*"
        ),
        Table(tuple(table_v_columns()), tuple(rows)),
    ]
    sign = _sign_sentence(finished, curves)
    if sign:
        blocks.append(Text(sign))
    blocks += verdict_blocks(table_v_verdicts(rows, curves))
    unfinished = tables.unfinished_runs_sentence(rows, lambda r: f"case {r['case']} {r['term']}")
    if unfinished:
        blocks.append(Text(unfinished))
    if max_speed_figure is not None:
        blocks.append(max_speed_figure)
    return blocks


def table_v_cell(ctx: Context) -> CellResult:
    """The Table V matrix, the max-speed figure and the domain-size effect."""
    from ..scenes import lamb_oseen

    scene = _scene()
    plan = table_v_plan(ctx.mode)
    outcomes: list[tuple[CaseRun, RunRecord]] = []
    for run in plan:
        params = _case_params(run)
        estimate = estimated_seconds(scene, params, ctx.backend)
        print(f"  [lamb-oseen] case {run.case.case_id} {run.term}: ~{estimate:.0f} s estimated")
        outcomes.append(
            (
                run,
                run_case(
                    scene, params, ctx.dir / _run_name(run), backend=ctx.backend, progress=ctx.mode == "full"
                ),
            )
        )
    rows = [_table_v_row(run, out) for run, out in outcomes]
    image, data = _plot_cases(outcomes, ctx.dir / "lamb_oseen_max_speed.png")
    curves = {_curve_key(run): _error_curve(out) for run, out in outcomes if out.series["t"].size}
    blocks = table_v_blocks(
        rows,
        curves,
        _case_params(plan[0]) if plan else lamb_oseen.Params(),
        figure(
            image,
            "Lamb–Oseen: max fluid speed against time, each case and term, with the exact curve",
            data,
            cell_dir=ctx.dir,
        ),
    )
    domain_rows, domain_curves = domain_size_rows(outcomes)
    image, data = _plot_domain_size(outcomes, ctx.dir / "lamb_oseen_domain_size.png")
    blocks += domain_size_blocks(
        domain_rows,
        domain_curves,
        figure(
            image,
            "Lamb–Oseen: max-speed error against time for D = 12.4, 24.8, 49.6",
            data,
            cell_dir=ctx.dir,
        ),
    )
    return CellResult(
        tuple(blocks),
        reduced=TABLE_V_REDUCED if ctx.mode == "quick" else None,
        data={"rows": rows, "domain_rows": domain_rows},
    )


#: a curve: ``(case id, domain, D, dx, term)``
CurveKey = tuple[int, str, float, float, str]


def _curve_key(run: CaseRun) -> CurveKey:
    return (run.case.case_id, run.case.domain, run.case.diameter, run.case.dx, run.term)


def _error_curve(out: RunRecord) -> tuple[list[float], list[float]]:
    """``(t, 100 (max speed / exact - 1))`` at every output time of a run."""
    err = out.series.get("max_speed_relative_error")
    if err is None:
        return [], []
    return [float(v) for v in out.series["t"]], [100.0 * float(v) for v in err]


def _sign_sentence(
    finished: list[dict[str, Any]], curves: dict[CurveKey, tuple[list[float], list[float]]]
) -> str:
    """Where the finished runs sit relative to the exact curve over the whole run (t > 0)."""
    parts = []
    for key, (t, err) in sorted(curves.items()):
        late = [e for tt, e in zip(t, err, strict=True) if tt > 0 and math.isfinite(e)]
        if late:
            parts.append(f"case {key[0]} {key[4]} {min(late):+.2f} to {max(late):+.2f}")
    return ("Error range over 0 < t <= 10, in per cent: " + "; ".join(parts) + ".") if parts else ""


def curve_distances(
    curves: dict[CurveKey, tuple[list[float], list[float]]], group: Callable[[CurveKey], Any]
) -> list[tuple[Any, str, str, float]]:
    """``(group, term a, term b, max |err_a - err_b| in points)`` for every pair
    of curves with the same ``group(key)``."""
    found = []
    keys = sorted(curves)
    for i, a in enumerate(keys):
        for b in keys[i + 1 :]:
            if group(a) == group(b):
                distance = verdicts.curve_distance_pp(
                    (np.asarray(curves[a][0]), np.asarray(curves[a][1])),
                    (np.asarray(curves[b][0]), np.asarray(curves[b][1])),
                )
                if math.isfinite(distance):
                    found.append((group(a), a[4], b[4], distance))
    return found


def table_v_verdicts(
    rows: list[dict[str, Any]], curves: dict[CurveKey, tuple[list[float], list[float]]]
) -> list[verdicts.Verdict]:
    """Table V and Figs 8–10 from the rows and the error curves: particle
    counts, accuracy of every term (D >= 24.8), the three terms' curves the same."""
    found = []
    mismatched = [r for r in rows if r["n"] != r["n_paper"]]
    found.append(
        verdicts.Verdict(
            "Table V: the particle count of each case",
            verdicts.AGREES if not mismatched else verdicts.DIFFERS,
            f"{len(rows) - len(mismatched)} of {len(rows)} runs have exactly the paper's count"
            + (
                "; differ: " + ", ".join(f"case {r['case']} {r['n']} vs {r['n_paper']}" for r in mismatched)
                if mismatched
                else ""
            ),
        )
    )
    large = {
        f"case {r['case']} {r['term'].split()[0]}": r["err_max"]
        for r in rows
        if r["D"] >= 24.8 and r["status"] == "ok" and r["err_max"] is not None
    }
    if large:
        found.append(
            verdicts.accuracy(
                "Figs 8–10: every term's max speed converges on the exact curve (D >= 24.8)",
                large,
                what="largest |error| of the max speed over 0 <= t <= 10",
            )
        )
    pairs = curve_distances(curves, lambda k: k[0])
    if pairs:
        worst = max(pairs, key=lambda p: p[3])
        listed = "; ".join(f"case {case}: {a} vs {b} {d:.2f}" for case, a, b, d in pairs)
        found.append(
            verdicts.effect(
                "Figs 8–10: all three terms give the same curve",
                present=worst[3] <= verdicts.SAME_CURVE_PP,
                expected=True,
                evidence=f"largest distance between two terms' error curves in the same case, in "
                f"percentage points: {listed} (the same curve: within {verdicts.SAME_CURVE_PP:g})",
            )
        )
    return found


def domain_verdicts(curves: dict[CurveKey, tuple[list[float], list[float]]]) -> list[verdicts.Verdict]:
    """Figs 8–10's domain claim from the circle curves at one dx: D = 12.4
    departs from D = 24.8 (per term), D = 24.8 and 49.6 are the same curve."""
    found = []
    circles = {k: v for k, v in curves.items() if k[1] == "circle"}
    for term in sorted({k[4] for k in circles}):
        by_d = {k[2]: k for k in circles if k[4] == term}
        for small, large, differ in ((12.4, 24.8, True), (24.8, 49.6, False)):
            if small in by_d and large in by_d:
                a, b = circles[by_d[small]], circles[by_d[large]]
                distance = verdicts.curve_distance_pp(
                    (np.asarray(a[0]), np.asarray(a[1])), (np.asarray(b[0]), np.asarray(b[1]))
                )
                claim = (
                    f"Figs 8–10, {term}: D = 12.4 differs from D = 24.8 (too small)"
                    if differ
                    else f"Figs 8–10, {term}: D = 24.8 and 49.6 fully agree"
                )
                found.append(
                    verdicts.effect(
                        claim,
                        present=(distance > verdicts.SAME_CURVE_PP)
                        if differ
                        else (distance <= verdicts.SAME_CURVE_PP),
                        expected=True,
                        evidence=f"the two error curves are at most {distance:.2g} percentage points apart "
                        f"(the same curve: within {verdicts.SAME_CURVE_PP:g})",
                    )
                )
    return found


#: line style and marker per term, so overlapping curves stay distinguishable
TERM_STYLE = {
    "morris": {"ls": "-", "marker": "o", "color": "tab:blue"},
    "monaghan": {"ls": "--", "marker": "s", "color": "tab:orange"},
    "takeda": {"ls": ":", "marker": "^", "color": "tab:green"},
}
#: line style per domain diameter in the domain-size figure
DIAMETER_STYLE = {12.4: ("--", "v"), 24.8: ("-", "o"), 49.6: (":", "D")}


def _plot_cases(outcomes: list[tuple[CaseRun, RunRecord]], path: Path) -> tuple[Path, Path]:
    """Per case (a column): max speed against time with the exact curve (top)
    and its error against the exact curve in per cent (bottom); one style and
    marker per term; legend below the panels. Saves the curves beside the PNG
    (:func:`sphref.study.result.save_figure_data`); returns the PNG's and the
    data's paths."""
    from matplotlib.figure import Figure as MplFigure

    from analytic import lamb_oseen as exact

    cases = sorted({run.case.case_id for run, _ in outcomes})
    drawn: dict[str, Any] = {}
    fig = MplFigure(figsize=(3.6 * len(cases), 5.6))
    axes = fig.subplots(2, len(cases), squeeze=False, sharex=True, height_ratios=(3, 2))
    for column, cid in enumerate(cases):
        ax, ax_err = axes[0, column], axes[1, column]
        runs = [(run, out) for run, out in outcomes if run.case.case_id == cid]
        t_end = max(run.end_time for run, _ in runs)
        tt = np.linspace(0.0, t_end, 300)
        vortex = _case_params(runs[0][0])
        exact_speed = exact.max_speed(tt, q=vortex.q, r0=vortex.r0, nu=vortex.nu)[0]
        panel: dict[str, Any] = {"exact": {"t": _json_values(tt), "max_speed": _json_values(exact_speed)}}
        ax.plot(
            tt,
            exact_speed,
            "k-",
            lw=2.2,
            alpha=0.35,
            label="exact",
        )
        for run, out in runs:
            if out.series["t"].size:
                style = TERM_STYLE.get(run.term, {})
                t = out.series["t"]
                every = max(1, t.size // 10)
                label = f"{run.term} ({paper.PAPER_NAMES[run.term]})"
                ax.plot(
                    t,
                    out.series["max_speed"],
                    lw=1.0,
                    markevery=every,
                    ms=4,
                    mfc="none",
                    label=label,
                    **style,
                )
                ax_err.plot(
                    t,
                    100 * out.series["max_speed_relative_error"],
                    lw=1.0,
                    markevery=every,
                    ms=4,
                    mfc="none",
                    **style,
                )
                panel[run.term] = {
                    "t": _json_values(t),
                    "max_speed": _json_values(out.series["max_speed"]),
                    "error_percent": _json_values(100 * out.series["max_speed_relative_error"]),
                }
        c = runs[0][0].case
        drawn[f"case {cid}"] = panel
        ax.set_title(f"case {cid}: {c.domain} D = {c.diameter:g} m, dx = {c.dx:g} m", fontsize=9)
        ax.set_ylabel("max fluid speed [m/s]")
        ax_err.axhline(0.0, color="k", lw=0.8)
        for bound in (-verdicts.ACCURATE_PERCENT, verdicts.ACCURATE_PERCENT):
            ax_err.axhline(bound, color="0.6", lw=0.8, ls="--")
        ax_err.set_xlabel("t [s]")
        ax_err.set_ylabel("error vs exact [%]")
    handles: dict[str, Any] = {}
    for ax in axes[0]:
        for handle, label in zip(*ax.get_legend_handles_labels(), strict=True):
            handles.setdefault(label, handle)
    fig.legend(
        handles=list(handles.values()),
        labels=list(handles),
        loc="lower center",
        ncol=4,
        fontsize=8,
        frameon=False,
    )
    fig.suptitle(
        f"Lamb–Oseen: max speed (top) and its error (bottom; dashed grey: ±{verdicts.ACCURATE_PERCENT:g} %)",
        fontsize=10,
    )
    fig.tight_layout(rect=(0, 0.06, 1, 0.96))
    save_figure(fig, path, dpi=110)  # atomically
    data = save_figure_data(
        path,
        drawn,
        description="per Table V case: the exact max speed [m/s] against t [s] (300 points), and per "
        "term the run's output times t [s], its max fluid-particle speed [m/s] and its error against "
        "the exact max speed [%] (null where not finite)",
    )
    return path, data


def _circles(outcomes: list[tuple[CaseRun, RunRecord]]) -> list[tuple[CaseRun, RunRecord]]:
    """The circle runs at dx = 0.2 (the domain-size comparison)."""
    return [(run, out) for run, out in outcomes if run.case.domain == "circle" and run.case.dx == 0.2]


def _by_diameter(circles: list[tuple[CaseRun, RunRecord]], term: str) -> list[tuple[CaseRun, RunRecord]]:
    return sorted(((run, out) for run, out in circles if run.term == term), key=lambda p: p[0].case.diameter)


def domain_size_rows(
    outcomes: list[tuple[CaseRun, RunRecord]],
) -> tuple[list[dict[str, Any]], dict[CurveKey, tuple[list[float], list[float]]]]:
    """The domain-size table's rows (per term and D, the run's error at t = 10
    and the distance of its error curve from the D = 24.8 one) and the circle
    runs' error curves."""
    circles = _circles(outcomes)
    curves = {_curve_key(run): _error_curve(out) for run, out in circles if out.series["t"].size}
    rows: list[dict[str, Any]] = []
    for term in sorted({run.term for run, _ in circles}):
        mine = _by_diameter(circles, term)
        reference = next((_error_curve(out) for run, out in mine if run.case.diameter == 24.8), None)
        for run, out in mine:
            t, err = _error_curve(out)
            if not t:
                continue
            distance = (
                verdicts.curve_distance_pp(
                    (np.asarray(t), np.asarray(err)), (np.asarray(reference[0]), np.asarray(reference[1]))
                )
                if reference is not None and run.case.diameter != 24.8
                else None
            )
            err_10 = out.value_at("max_speed_relative_error", 10.0)
            rows.append(
                {
                    "D": run.case.diameter,
                    "term": term,
                    "err_10": None if err_10 is None else 100 * err_10,
                    "distance": distance,
                }
            )
    return rows, curves


def _plot_domain_size(outcomes: list[tuple[CaseRun, RunRecord]], path: Path) -> tuple[Path, Path]:
    """Per term (a panel): the max-speed error against time of the circle runs
    at dx = 0.2, one line style and marker per D. Saves the curves beside the
    PNG; returns the PNG's and the data's paths."""
    from matplotlib.figure import Figure as MplFigure

    circles = _circles(outcomes)
    terms = sorted({run.term for run, _ in circles})
    fig = MplFigure(figsize=(4.2 * max(1, len(terms)), 3.8))
    axes = fig.subplots(1, max(1, len(terms)), squeeze=False, sharey=True)
    drawn: dict[str, Any] = {}
    for ax, term in zip(axes[0], terms, strict=False):
        drawn[term] = {}
        for run, out in _by_diameter(circles, term):
            t, err = _error_curve(out)
            if not t:
                continue
            ls, marker = DIAMETER_STYLE.get(run.case.diameter, ("-", "x"))
            ax.plot(
                t,
                err,
                ls=ls,
                marker=marker,
                markevery=max(1, len(t) // 10),
                ms=4,
                mfc="none",
                lw=1.1,
                label=f"D = {run.case.diameter:g} m",
            )
            drawn[term][f"D = {run.case.diameter:g}"] = {
                "t": _json_values(t),
                "error_percent": _json_values(err),
            }
        ax.axhline(0.0, color="k", lw=0.8)
        ax.set_title(f"{term} ({paper.PAPER_NAMES[term]})", fontsize=9)
        ax.set_xlabel("t [s]")
        if ax.get_legend_handles_labels()[0]:
            ax.legend(fontsize=8, loc="best", frameon=False)
    axes[0, 0].set_ylabel("max-speed error vs exact [%]")
    fig.suptitle("Lamb–Oseen domain size (circle, dx = 0.2 m)", fontsize=10)
    fig.tight_layout()
    save_figure(fig, path, dpi=110)  # atomically
    data = save_figure_data(
        path,
        drawn,
        description="per term and circle diameter D [m] (dx = 0.2 m): the run's output times t [s] and "
        "its max-speed error against the exact max speed [%] (null where not finite)",
    )
    return path, data


def domain_size_blocks(
    rows: list[dict[str, Any]],
    curves: dict[CurveKey, tuple[list[float], list[float]]],
    error_figure: Figure | None = None,
) -> list[Block]:
    """D = 12.4 vs 24.8 vs 49.6 (circles at dx = 0.2): the paper's domain-size claim."""
    columns = [
        tables.Column("D", "D", units="m"),
        tables.Column("term", "term"),
        tables.Column("err at t=10", "err_10", 2, units="%"),
        tables.Column("max |err - err(D = 24.8)| over t", "distance", 2, units="points"),
    ]
    blocks: list[Block] = [
        Heading("Lamb–Oseen: domain size (circle, dx = 0.2)"),
        Text(
            "Paper: *the results for D = 12.4 differ significantly from the other two sizes, which fully "
            "agree; D = 12.4 is not large enough.* The last column is the largest distance, over all output "
            "times, between a run's error curve and the D = 24.8 one of the same term."
        ),
        Table(tuple(columns), tuple(rows)),
        *verdict_blocks(domain_verdicts(curves)),
    ]
    if error_figure is not None:
        blocks.append(error_figure)
    return blocks


# ---------------------------------------------------------------------------
# Reynolds numbers (MCGVT at t = 1)
# ---------------------------------------------------------------------------


def reynolds_plan(mode: str) -> list[tuple[float, float, float, float]]:
    """``(Re, domain size, dx, end time)`` runs of the Reynolds cell (tests replace this)."""
    dx = 0.1 if mode == "full" else 0.2
    return [(re, 24.8, dx, 1.0) for re in (10.0, 100.0, 1000.0, 10000.0)]


def _reynolds_params(re: float, size: float, dx: float, t_end: float) -> LambOseenParams:
    """The run of the Reynolds cell at ``Re`` (the scene's q and r0: Re = 2 q r0^2 / nu)."""
    from ..scenes import lamb_oseen

    vortex = lamb_oseen.Params()
    return lamb_oseen.Params(
        domain="circle",
        domain_size=size,
        dx=dx,
        viscous_term="monaghan",
        nu=2 * vortex.q * vortex.r0**2 / re,
        end_time=t_end,
        snapshot_interval=t_end,
    )


def reynolds_columns() -> list[tables.Column]:
    """The columns of the Reynolds cell's table."""
    return [
        tables.Column("Re", "re"),
        tables.Column("nu", "nu", units="m^2/s"),
        tables.Column("dx", "dx", units="m"),
        tables.Column("max speed at end (ours)", "ours", 5, units="m/s"),
        tables.Column("exact", "exact", 5, units="m/s"),
        tables.Column("err", "err", 2, units="%"),
        tables.Column("decay (ours)", "decay_ours", 3, units="%"),
        tables.Column("decay (exact)", "decay_exact", 3, units="%"),
        tables.Column("binding dt criterion", "binding"),
        tables.Column("CFL h/c", "dt_sound", units="s"),
        tables.Column("CFL h^2/nu", "dt_visc", units="s"),
        tables.Column("run", "seconds", units="s"),
        tables.Column("status", "status"),
    ]


def reynolds_blocks(rows: list[dict[str, Any]], t_label: str) -> list[Block]:
    """The Reynolds cell's table, the sentence on the time step and the decay,
    and its verdicts (``t_label``: the end time(s) of the runs)."""
    ok = [r for r in rows if r["err"] is not None]
    blocks: list[Block] = [
        Heading(f"Lamb–Oseen: MCGVT at increasing Reynolds number (t = {t_label}, circle)"),
        Text(
            "Re = 2 q r0^2 / nu. Paper (Figure 12, no values printed): *similar tests for Re = 100, 1000, "
            "10000 with the MCGVT model agree with the exact and FEM solutions.*"
        ),
        Table(tuple(reynolds_columns()), tuple(rows)),
    ]
    if ok:
        blocks.append(
            Text(
                "The sound-speed limit CFL h/c binds at every Re (the viscous limit CFL h^2/nu is "
                f"{min(r['dt_visc'] for r in ok) / max(r['dt_sound'] for r in ok):.0f} times longer or "
                "more), so the cost does not depend on Re. Decay ratio = our decay / the exact decay of the "
                "max speed by the end time: "
                + ", ".join(
                    f"Re = {r['re']:g}: {tables.format_number(r['decay_ours'] / r['decay_exact'])}"
                    for r in ok
                    if r["decay_ours"] is not None and r["decay_exact"]
                )
                + "."
            )
        )
        blocks += verdict_blocks(
            reynolds_verdicts(rows), investigated="docs/investigations.md#reynolds-decay"
        )
    return blocks


def reynolds_cell(ctx: Context) -> CellResult:
    """MCGVT at Re = 10, 100, 1000, 10000 at t = 1 against the exact solution."""
    from analytic import lamb_oseen as exact

    from ..integrator import CFL

    scene = _scene()
    rows: list[dict[str, Any]] = []
    plan = reynolds_plan(ctx.mode)
    for re, size, dx, t_end in plan:
        params = _reynolds_params(re, size, dx, t_end)
        nu = params.nu
        out = run_case(scene, params, ctx.dir / f"re{re:g}", backend=ctx.backend)
        h = params.h_over_dx * dx
        speed = out.value_at("max_speed", t_end)
        exact_speed = float(exact.max_speed(t_end, q=params.q, r0=params.r0, nu=nu)[0])
        criteria = sorted(set(out.series.get("dt_criterion", np.array([], dtype=str)).tolist()))
        rows.append(
            {
                "re": re,
                "nu": nu,
                "D": size,
                "dx": dx,
                "ours": speed,
                "exact": exact_speed,
                "err": None if speed is None else 100 * (speed / exact_speed - 1),
                "decay_ours": None
                if speed is None
                else 100 * (1 - speed / float(out.series["max_speed"][0])),
                "decay_exact": 100
                * (1 - exact_speed / float(exact.max_speed(0.0, q=params.q, r0=params.r0, nu=nu)[0])),
                "binding": ", ".join(criteria),
                "dt_sound": CFL * h / params.sound_speed,
                "dt_visc": CFL * h * h / nu,
                "seconds": round(out.wall_seconds, 1),
                "status": short_status(out),
            }
        )
    t_label = ", ".join(sorted({f"{r[3]:g}" for r in plan}))
    return CellResult(
        tuple(reynolds_blocks(rows, t_label)),
        reduced="Re runs at dx = 0.2 (13038 particles) instead of dx = 0.1" if ctx.mode == "quick" else None,
        data={"rows": rows},
    )


def reynolds_verdicts(rows: list[dict[str, Any]]) -> list[verdicts.Verdict]:
    """Figure 12 (MCGVT agrees with the exact solution at Re = 100, 1000,
    10000) from the rows: the max speed at the end time, and the decay of the
    max speed by then (ours / exact, of the same size?)."""
    claimed = [r for r in rows if r["re"] >= 100 and r["err"] is not None]
    if not claimed:
        return []
    found = [
        verdicts.accuracy(
            "Fig. 12: MCGVT's max speed agrees with the exact one at Re = 100, 1000, 10000",
            {f"Re = {r['re']:g}": r["err"] for r in claimed},
            what="error of the max speed at the end time",
        ),
        verdicts.printed_values(
            "Fig. 12: MCGVT's decay of the max speed agrees with the exact decay (Re = 100, 1000, 10000)",
            [(f"Re = {r['re']:g}", r["decay_ours"], r["decay_exact"]) for r in claimed],
            against="exact",
        ),
    ]
    return found


def table_v_estimate(mode: str, backend: str) -> float:
    """Estimated wall seconds of the Table V cell in ``mode`` with ``backend``
    (the scene's own estimate of each run)."""
    scene = _scene()
    return sum(estimated_seconds(scene, _case_params(run), backend) for run in table_v_plan(mode))


def reynolds_estimate(mode: str, backend: str) -> float:
    """Estimated wall seconds of the Reynolds cell in ``mode`` with ``backend``."""
    scene = _scene()
    return sum(estimated_seconds(scene, _reynolds_params(*run), backend) for run in reynolds_plan(mode))


def cells() -> list[Cell]:
    """The Lamb–Oseen cells of the study (see module docstring)."""
    return [
        Cell("lamb-oseen-table-v", "Lamb–Oseen vortex", table_v_cell, estimate=table_v_estimate),
        Cell("lamb-oseen-reynolds", "Lamb–Oseen vortex", reynolds_cell, estimate=reynolds_estimate),
    ]
