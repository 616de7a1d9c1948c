"""Spin-down study: the radial profile at t = 1.14 against Batchelor's series
for each term (Figs 6–7) and its change with nr, and the sensitivity to the
parameters the scan does not give (nu, the start time t0, where the wall is).

:func:`run` runs the scene (:mod:`sphref.scenes.spin_down`) and compares
its end profile with the exact one (:func:`profile_error`: RMS and max of
``v_theta - v_exact(r)`` over fluid particles, over ``Omega R``), writing
``spin_down.png``; :func:`run_comparison` runs each term at each nr with
the cell's backend and :func:`comparison_blocks` tabulates the errors with
the paper's claims and the verdicts. The measured errors:
benchmarks/STUDY_RESULTS.md.

Cost: nr = 22 to t = 1.14 is about 1400 steps of 2030 particles, seconds
to a minute on two cores; quick: profiles at nr = 22 and 44 for three terms
and seven sensitivity runs (Morris); full adds nr = 88 and every term in the
sensitivity. Estimates: :func:`profiles_estimate` and
:func:`unknowns_estimate` (the one cost model); the measured times:
benchmarks/STUDY_RESULTS.md.
Command: ``sphref reproduce --only spin-down-profiles --out DIR``.
"""

from __future__ import annotations

import dataclasses
import sys
from collections.abc import Sequence
from dataclasses import dataclass
from pathlib import Path
from typing import Any

import numpy as np

from .. import backends
from ..output import RunRecord, save_figure
from ..scenes import prepare, run_scene, spin_down
from ..scenes.rigid_rotation import resolved
from ..scenes.spin_down import PaperParams, Params, exact_v_theta, wall_radius
from ..sweep.measures import end_profile
from ..sweep.measures import profile_error as profile_error  # this module's name for it too
from . import paper, tables, verdicts
from .cell import Cell, Context
from .result import Block, CellResult, Heading, Table, Text, Verdicts, figure, save_figure_data
from .rotation_runs import RotationResult, plot_runs, ring_disc_run, rotation_result
from .runs import estimated_seconds

SECTION = "Vortex spin-down (Figs 6–7)"
TERMS = ("monaghan", "morris", "takeda")
#: rings of the profile comparison per mode, and of the sensitivity runs
RINGS = {"quick": (22, 44), "full": (22, 44, 88)}
UNKNOWNS_RINGS = 22
#: extra Params overrides for every run of these cells (the tests shrink runs with it)
OVERRIDES: dict[str, Any] = {}


@dataclass
class SpinDownResult:
    """A spin-down run: the shared run record plus the comparison with Batchelor
    at the end time (``None`` if the run stopped early)."""

    run: RotationResult
    wall_radius: float
    wall_offset: float
    start_time: float
    rms_error: float | None
    max_error: float | None
    max_error_r: float | None
    particle_r: list[float]
    particle_v_theta: list[float]
    exact_v_theta: list[float]
    #: ``|Omega| R``, the unit of the errors
    velocity_scale: float = 1.0

    def as_dict(self) -> dict[str, Any]:
        return dataclasses.asdict(self)


#: the default of :func:`run` (a frozen dataclass: one shared instance is safe)
_DEFAULT_PARAMS = PaperParams()


def run(
    params: Params = _DEFAULT_PARAMS,
    out_dir: str | Path = "runs/spin-down",
    *,
    backend: str = backends.DEFAULT,
    progress: bool = False,
) -> SpinDownResult:
    """Run the spin-down into ``out_dir`` with ``backend``; returns the run
    record and the profile error against Batchelor at the end time, and
    writes ``spin_down.png`` (profile with the exact curve, L(t), K(t)) and
    its data ``spin_down.json``."""
    scene = spin_down.SpinDown()
    setup = prepare(scene, params)  # before resolving dx, so a bad --dx is reported
    params = resolved(params)
    run_scene(scene, params, out_dir, setup=setup, progress=progress, backend=backend)
    result = _collect(RunRecord.load(out_dir))
    plot_runs(
        [result.run],
        Path(out_dir) / "spin_down.png",
        exact_profile=lambda rr: exact_v_theta(rr, params.end_time, params),
        title=f"spin-down, t = {params.end_time:g}",
    )
    return result


def run_or_reuse(params: Params, out_dir: Path, *, backend: str, progress: bool = False) -> SpinDownResult:
    """:func:`run`, but a finished run with the same parameters and
    ``backend`` already in ``out_dir`` is read back instead (an interrupted
    cell resumes); an error raised by the run becomes its status
    (:func:`sphref.study.runs.run_case`)."""
    result = _collect(
        ring_disc_run(spin_down.SpinDown(), params, out_dir, backend=backend, progress=progress)
    )
    params = resolved(params)
    plot_runs(
        [result.run],
        out_dir / "spin_down.png",
        exact_profile=lambda rr: exact_v_theta(rr, params.end_time, params),
        title=f"spin-down, t = {params.end_time:g}",
    )
    return result


def load(out_dir: str | Path) -> SpinDownResult:
    """The :class:`SpinDownResult` of a run already written to ``out_dir``
    (:class:`sphref.output.RunNotFinished` if it did not finish)."""
    return _collect(RunRecord.load(out_dir))


def _collect(record: RunRecord) -> SpinDownResult:
    params = record.params(Params)
    rotation = rotation_result(record, relative_errors=False)
    rms, max_err, max_r, pr, pv, pe = end_profile(record, params)
    return SpinDownResult(
        rotation,
        wall_radius(params),
        params.wall_offset,
        params.start_time,
        rms,
        max_err,
        max_r,
        pr,
        pv,
        pe,
        abs(params.omega) * params.radius,
    )


def run_comparison(
    out_dir: str | Path,
    *,
    backend: str,
    models: Sequence[str] = ("monaghan", "morris", "takeda"),
    n_rings: Sequence[int] = (22,),
    progress: bool = False,
    **overrides: Any,
) -> list[SpinDownResult]:
    """The Figs 6–7 analogue: each term at each nr with ``backend``, into
    ``out_dir/<model>-nr<nr>``; writes ``out_dir/spin_down_profiles.png``
    and its data ``spin_down_profiles.json``."""
    results = []
    for n in n_rings:
        for model in models:
            params = PaperParams(viscous_term=model, n_rings=n, **overrides)
            results.append(
                run_or_reuse(params, Path(out_dir) / f"{model}-nr{n}", backend=backend, progress=progress)
            )
    plot_profiles(results, Path(out_dir) / "spin_down_profiles.png")
    return results


def nu_sensitivity(
    out_dir: str | Path,
    *,
    backend: str,
    nus: Sequence[float] = (0.01, 0.02, 0.05),
    models: Sequence[str] = ("monaghan", "morris", "takeda"),
    n_rings: int = 22,
    progress: bool = False,
    **overrides: Any,
) -> list[SpinDownResult]:
    """The same comparison for several ``nu`` (the unknown parameter) with
    ``backend``, into ``out_dir/nu<nu>/<model>-nr<nr>``."""
    results = []
    for nu in nus:
        results += run_comparison(
            Path(out_dir) / f"nu{nu:g}",
            backend=backend,
            models=models,
            n_rings=(n_rings,),
            progress=progress,
            nu=nu,
            **overrides,
        )
    return results


def plot_profiles(results: Sequence[SpinDownResult], path: str | Path) -> Path:
    """``v_theta`` of every fluid particle against ``r`` at the end, one column
    per nr, each term in its colour and marker, with Batchelor's curve (top);
    each particle's error ``(v_theta - v_exact) / (Omega R)`` in per cent
    (bottom). The points drawn are saved beside the PNG (``<stem>.json``,
    :func:`sphref.study.result.save_figure_data`)."""
    from matplotlib.figure import Figure as MplFigure

    path = Path(path)
    path.parent.mkdir(parents=True, exist_ok=True)
    rings = sorted({res.run.n_rings for res in results})
    fig = MplFigure(figsize=(5.8 * len(rings), 7.0))
    axes = fig.subplots(2, len(rings), squeeze=False, sharex=True, height_ratios=(3, 2))
    markers = {"monaghan": "o", "morris": "s", "takeda": "^"}
    colours = {"monaghan": "tab:blue", "morris": "tab:orange", "takeda": "tab:green"}
    drawn: dict[str, dict[str, Any]] = {}
    for column, n in enumerate(rings):
        axis, axis_err = axes[0, column], axes[1, column]
        drawn_exact = False
        for res in (x for x in results if x.run.n_rings == n):
            if not res.particle_r:
                continue
            name = paper.PAPER_NAMES.get(res.run.model, res.run.model)
            style = {
                "marker": markers.get(res.run.model, "x"),
                "color": colours.get(res.run.model, "k"),
                "ms": 2.5,
                "ls": "none",
                "mfc": "none",
                "mew": 0.5,
                "alpha": 0.7,
            }
            r = np.asarray(res.particle_r)
            v = np.asarray(res.particle_v_theta)
            exact_v = np.asarray(res.exact_v_theta)
            error = 100 * (v - exact_v) / res.velocity_scale
            axis.plot(r, v, label=f"{name} (RMS err {tables.format_number(res.rms_error)})", **style)
            axis_err.plot(r, error, **style)
            drawn[f"{res.run.model} nr={n}"] = {
                "r": r,
                "v_theta": v,
                "exact_v_theta": exact_v,
                "error": error,
                "rms_error": res.rms_error,
            }
            if not drawn_exact:
                axis.plot(r, exact_v, "k-", lw=1.2, label="Batchelor (exact)")
                drawn_exact = True
        axis.set(ylabel="v_theta [m/s]", title=f"spin-down at the end time, nr = {n}")
        axis.legend(fontsize=7, loc="upper left", frameon=False, markerscale=3)
        axis_err.axhline(0.0, color="k", lw=0.8)
        axis_err.set(xlabel="r [m]", ylabel="(v_theta - v_exact) / (Omega R) [%]")
    fig.tight_layout()
    save_figure(fig, path, dpi=110)  # atomically
    save_figure_data(
        path,
        drawn,
        description="per term and nr (runs that reached the end time): r [m] of each fluid particle, "
        "sorted, its v_theta [m/s], Batchelor's exact v_theta(r) [m/s], error: 100 (v_theta - v_exact) / "
        "(Omega R) [%]; rms_error: RMS (v_theta - v_exact) / (Omega R) [-]",
    )
    return path


def comparison_rows(results: Sequence[SpinDownResult]) -> list[dict[str, Any]]:
    """One row per run: its settings, status, RMS and max profile error and
    the peak's excess (see :func:`comparison_blocks`)."""
    return [
        {
            "model": paper.PAPER_NAMES[res.run.model],
            "nr": res.run.n_rings,
            "nu": res.run.nu,
            "t0": res.start_time,
            "offset": res.wall_offset,
            "status": "ok" if res.run.ok else f"blow-up at t = {tables.format_number(res.run.t_reached)}",
            "rms": res.rms_error,
            "max": res.max_error,
            "r": res.max_error_r,
            "peak": peak_excess_percent(res),
        }
        for res in results
    ]


def comparison_columns() -> list[tables.Column]:
    """The columns of the profiles table (see :func:`comparison_rows`)."""
    return [
        tables.Column("term", "model"),
        tables.Column("nr", "nr"),
        tables.Column("nu", "nu", units="m^2/s"),
        tables.Column("t0", "t0", units="s"),
        tables.Column("wall offset / dr", "offset"),
        tables.Column("run", "status"),
        tables.Column("RMS |v - v_exact| / (Omega R)", "rms"),
        tables.Column("max", "max"),
        tables.Column("r of max", "r", units="m"),
        tables.Column("peak v_theta / exact peak - 1", "peak", 2, units="%"),
    ]


def comparison_blocks(results: Sequence[SpinDownResult]) -> list[Block]:
    """Table of RMS/max profile errors per term and nr, with the paper's
    qualitative claim (Figs 6-7 have no numbers) and the verdicts."""
    rows = comparison_rows(results)
    blocks: list[Block] = [
        Table(tuple(comparison_columns()), tuple(rows)),
        Text(f"Paper (Fig. 6): {paper.FIGURE_CLAIMS['fig6']} Paper (Fig. 7): {paper.FIGURE_CLAIMS['fig7']}"),
    ]
    found = comparison_verdicts(rows)
    if found:
        blocks.append(Verdicts(tuple(found), investigated="docs/investigations.md#spin-down"))
    return blocks


def peak_excess_percent(res: SpinDownResult) -> float | None:
    """``100 (max_a v_theta,a / max_a v_exact(r_a) - 1)`` over the fluid
    particles at the end: how far the profile's peak stands above Batchelor's."""
    if not res.particle_v_theta:
        return None
    exact_peak = max(res.exact_v_theta)
    return 100.0 * (max(res.particle_v_theta) / exact_peak - 1.0) if exact_peak > 0 else None


def comparison_verdicts(rows: Sequence[dict[str, Any]]) -> list[verdicts.Verdict]:
    """Fig. 6 (nr = 22: MCGVT and MVT on Batchelor's profile, TVT not) and
    Fig. 7 (MVT and TVT errors fall with nr, MCGVT's grows) from the table's
    rows (``model`` in the paper's names, ``nr``, ``rms``)."""
    found: list[verdicts.Verdict] = []
    done = [r for r in rows if r["rms"] is not None]
    smallest = min((r["nr"] for r in done), default=None)
    first = {r["model"]: r["rms"] for r in done if r["nr"] == smallest}
    if {"MCGVT", "MVT"} <= set(first):
        found.append(
            verdicts.accuracy(
                f"Fig. 6 (nr = {smallest}): MCGVT and MVT agree with the exact profile",
                {k: 100.0 * first[k] for k in ("MCGVT", "MVT")},
                what="RMS |v - v_exact| / (Omega R)",
            )
        )
        if "TVT" in first:
            best = max(first["MCGVT"], first["MVT"])
            found.append(
                verdicts.effect(
                    f"Fig. 6 (nr = {smallest}): TVT does not agree (it is worse than the other two)",
                    present=first["TVT"] > verdicts.FACTOR * best,
                    expected=True,
                    evidence=f"RMS error TVT {tables.format_number(first['TVT'])} against "
                    f"{tables.format_number(best)} for the worse of MCGVT and MVT (worse means more "
                    f"than {verdicts.FACTOR:g} times)",
                )
            )
    for model, expected in (("MCGVT", "grows"), ("MVT", "falls"), ("TVT", "falls")):
        series = [(r["nr"], r["rms"]) for r in done if r["model"] == model]
        if len({n for n, _ in series}) >= 2:
            found.append(
                verdicts.trend_claim(
                    f"Fig. 7: the {model} error {expected} with nr", expected, series, "our RMS error"
                )
            )
    return found


def profiles_cell(ctx: Context) -> CellResult:
    results = run_comparison(
        ctx.dir,
        backend=ctx.backend,
        models=TERMS,
        n_rings=RINGS[ctx.mode],
        progress=sys.stderr.isatty(),
        **OVERRIDES,
    )
    image = ctx.dir / "spin_down_profiles.png"
    blocks = [
        *comparison_blocks(results),
        figure(image, "spin-down profiles", image.with_suffix(".json"), cell_dir=ctx.dir),
    ]
    reduced = "spin-down profiles at nr = 22 and 44 (full adds 88)" if ctx.mode == "quick" else None
    return CellResult(tuple(blocks), reduced=reduced, data={"runs": [res.as_dict() for res in results]})


def unknowns_columns() -> list[tables.Column]:
    """The columns of the unknowns table."""
    return [
        tables.Column("term", "term"),
        tables.Column("varied", "varied"),
        tables.Column("nu", "nu", units="m^2/s"),
        tables.Column("t0", "t0", units="s"),
        tables.Column("wall offset / dr", "wall"),
        tables.Column("run", "status"),
        tables.Column("RMS error / (Omega R)", "rms"),
        tables.Column("max error", "max"),
        tables.Column("peak / exact peak - 1", "peak", 2, units="%"),
    ]


def unknowns_blocks(rows: Sequence[dict[str, Any]]) -> list[Block]:
    """The unknowns section: the defaults and why, the table of ``rows``, how
    far each unknown moves the error, and why there is no verdict."""
    return [
        Heading("Sensitivity to the unknowns (nu, t0, where the wall is)"),
        Text(
            f"Defaults: nu = {spin_down.DEFAULT_NU:g} (the wall layer sqrt(nu t) = 0.24 at t = 1.14 spans "
            "5 ring spacings at nr = 22, so the particles resolve it), "
            f"t0 = {spin_down.DEFAULT_START_TIME:g} (the exact start's wall layer is then about one "
            "smoothing length thick), no-slip wall half a spacing beyond the last fluid ring (each boundary "
            "particle stands for the area from half a spacing inside it). nr = 22, t = 1.14."
        ),
        Table(tuple(unknowns_columns()), tuple(rows)),
        Text(_spread_sentence(rows)),
        Text("*No verdict: the paper gives neither these parameters nor a claim about them.*"),
    ]


def _unknowns_terms(mode: str) -> tuple[str, ...]:
    return ("morris",) if mode == "quick" else TERMS


def unknowns_cell(ctx: Context) -> CellResult:
    rows = []
    for term in _unknowns_terms(ctx.mode):
        for label, overrides in UNKNOWNS:
            name = "-".join(f"{k}{v:g}" for k, v in overrides.items())
            options = {"viscous_term": term, "n_rings": UNKNOWNS_RINGS, **overrides, **OVERRIDES}
            params = PaperParams(**options)
            result = run_or_reuse(
                params, ctx.dir / f"{term}-{name}", backend=ctx.backend, progress=sys.stderr.isatty()
            )
            rows.append(
                {
                    "term": term,
                    "varied": label,
                    "nu": params.nu,
                    "t0": params.start_time,
                    "wall": params.wall_offset,
                    "status": result.run.status,
                    "rms": result.rms_error,
                    "max": result.max_error,
                    "peak": peak_excess_percent(result),
                }
            )
    reduced = "unknowns: Morris only (full: all three terms)" if ctx.mode == "quick" else None
    return CellResult(tuple(unknowns_blocks(rows)), reduced=reduced, data={"rows": rows})


def _spread_sentence(rows: Sequence[dict[str, Any]]) -> str:
    """How far the RMS error moves when each unknown is varied, per term (from the rows)."""
    parts = []
    for term in dict.fromkeys(row["term"] for row in rows):
        mine = [row for row in rows if row["term"] == term]
        default_row = [
            row["rms"]
            for row in mine
            if row["varied"] == "nu" and row["nu"] == spin_down.DEFAULT_NU and row["rms"] is not None
        ]
        for varied in ("nu", "t0", "wall"):
            values = [row["rms"] for row in mine if row["varied"] == varied and row["rms"] is not None]
            if varied != "nu":  # the run with every default is the default-nu row
                values += default_row
            if values:
                parts.append(
                    f"{term}, varying {varied}: RMS error {tables.format_number(min(values))} "
                    f"to {tables.format_number(max(values))}"
                )
    return ("Measured: " + "; ".join(parts) + ".") if parts else "Every sensitivity run stopped early."


#: the runs of the unknowns cell: (what is varied, Params overrides)
UNKNOWNS: tuple[tuple[str, dict[str, Any]], ...] = (
    ("nu", {"nu": 0.02}),
    ("nu", {"nu": spin_down.DEFAULT_NU}),
    ("nu", {"nu": 0.1}),
    ("t0", {"start_time": 0.05}),
    ("t0", {"start_time": 0.2}),
    ("wall", {"wall_offset": 0.0}),
    ("wall", {"wall_offset": 1.0}),
)


def _estimate(runs: Sequence[Params], backend: str) -> float:
    """Estimated wall seconds of ``runs`` with ``backend`` (:func:`sphref.study.runs.estimated_seconds`)."""
    scene = spin_down.SpinDown()
    return sum(estimated_seconds(scene, p, backend) for p in runs)


def profiles_estimate(mode: str, backend: str) -> float:
    """Estimated wall seconds of the profiles cell in ``mode`` with ``backend``."""
    return _estimate([PaperParams(viscous_term=t, n_rings=n) for n in RINGS[mode] for t in TERMS], backend)


def unknowns_estimate(mode: str, backend: str) -> float:
    """Estimated wall seconds of the unknowns cell in ``mode`` with ``backend``."""
    return _estimate(
        [
            dataclasses.replace(PaperParams(viscous_term=t, n_rings=UNKNOWNS_RINGS), **o)
            for t in _unknowns_terms(mode)
            for _, o in UNKNOWNS
        ],
        backend,
    )


def cells() -> list[Cell]:
    return [
        Cell("spin-down-profiles", SECTION, profiles_cell, estimate=profiles_estimate),
        Cell("spin-down-unknowns", SECTION, unknowns_cell, estimate=unknowns_estimate),
    ]
