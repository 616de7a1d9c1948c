"""The record of a ring-disc run (rigid rotation or spin-down) and its figure.

:func:`rotation_result` reads a finished run (a
:class:`sphref.output.RunRecord`) into a :class:`RotationResult`: max RE of
eq. 23 (:func:`sphref.diagnostics.rotation_error`, the centre particle left
out) at each snapshot and at the end time, ``L(t)``, ``K(t)``, the final
``v_theta`` profile, and any blow-up with its reason. :func:`plot_runs`
draws ``v_theta(r)``, ``L(t)`` and ``K(t)`` of several runs and saves the
curves it drew beside the PNG (:func:`sphref.study.result.save_figure_data`);
:func:`angular_momentum_drift` is the largest relative change of ``L``.

Cost: O(N) per snapshot read.
"""

from __future__ import annotations

import dataclasses
import math
from collections.abc import Callable, Sequence
from dataclasses import dataclass
from pathlib import Path
from typing import Any

import numpy as np

from analytic import rigid_rotation as continuum_disc

from .. import diagnostics
from .._types import FloatArray
from ..output import RunRecord, save_figure
from ..particles import Particles
from ..scenes import Scene, prepare
from ..scenes.rigid_rotation import CENTRE_PARTICLE, resolved
from . import paper, tables
from .result import save_figure_data
from .runs import run_case


@dataclass
class RotationResult:
    """What a rigid-rotation (or spin-down) run produced, as plain data.

    ``max_relative_error``/``..._r``: eq. 23 at the end time (``None`` if the
    run stopped early); ``last_*``: at the last snapshot written.
    Series: ``t``, ``angular_momentum``, ``kinetic_energy`` per output row;
    ``max_re`` (and its radius ``max_re_r``) per snapshot time ``snapshot_t``;
    ``profile_r``/``profile_v_theta``: bin-mean ``v_theta`` at the last
    snapshot (``profile_t``). RE leaves out the particle that starts at the
    centre (:data:`sphref.scenes.rigid_rotation.CENTRE_PARTICLE`);
    ``max_relative_error_with_centre`` (and ``..._r``) is the same maximum
    with that particle counted (the reading that matches the paper's printed
    radii of Tables III-IV, docs/investigations.md#tables-iii-iv).
    ``wall_viscosity``: the run's ``--wall-viscosity`` (``on`` or ``off``).
    """

    scene: str
    model: str
    eos: str
    delta_rho: float
    n_rings: int
    boundary_kind: str
    nu: float
    status: str
    blow_up: str | None
    t_end: float
    t_reached: float
    steps: int
    wall_seconds: float
    n_particles: int
    max_relative_error: float | None
    max_relative_error_r: float | None
    last_max_relative_error: float | None
    last_max_relative_error_r: float | None
    t: list[float]
    angular_momentum: list[float]
    kinetic_energy: list[float]
    snapshot_t: list[float]
    max_re: list[float]
    max_re_r: list[float]
    profile_t: float | None
    profile_r: list[float]
    profile_v_theta: list[float]
    out_dir: str
    wall_viscosity: str = "on"
    max_relative_error_with_centre: float | None = None
    max_relative_error_with_centre_r: float | None = None

    @property
    def ok(self) -> bool:
        return self.status == "ok"

    def as_dict(self) -> dict[str, Any]:
        """JSON-able dict (for the reproduce driver's result.json)."""
        return dataclasses.asdict(self)


def _finite_or_none(value: float | None) -> float | None:
    if value is None:
        return None
    value = float(value)
    return value if math.isfinite(value) else None


def max_rotation_error(p: Particles, omega: float, *, with_centre: bool = False) -> tuple[float, float]:
    """``(max RE, its radius)`` of eq. 23 over the fluid of ``p`` about the
    origin, the centre particle left out unless ``with_centre`` (a particle
    exactly at the centre never counts: its RE is 0/0); ``nan`` if no
    particle counts."""
    excludes = () if with_centre else (CENTRE_PARTICLE,)
    frame = diagnostics.Frame(rotation_rate=omega, rotation_error_excludes=excludes)
    re, where = diagnostics.rotation_error(p, frame)
    if where < 0:
        return math.nan, math.nan
    k = p.fluid[where]
    return float(re[where]), float(np.hypot(p.x[k], p.y[k]))


def rotation_result(record: RunRecord, *, relative_errors: bool = True) -> RotationResult:
    """The :class:`RotationResult` of a finished run; ``relative_errors=False``
    skips eq. 23 (meaningless for the spin-down)."""
    config = record.config
    end_time = float(config["end_time"])
    snaps = record.snapshots()
    snapshot_t: list[float] = [] if snaps is None else [float(v) for v in snaps.t]
    max_re: list[float] = []
    max_re_r: list[float] = []
    profile_t, profile_r, profile_v = None, [], []
    with_centre: tuple[float, float] | None = None
    if snaps is not None:
        for k in range(len(snaps) if relative_errors else 0):
            value, radius = max_rotation_error(snaps.particles(k), float(config.get("omega", 1.0)))
            max_re.append(value)
            max_re_r.append(radius)
        if relative_errors and len(snaps):
            with_centre = max_rotation_error(
                snaps.particles(len(snaps) - 1), float(config.get("omega", 1.0)), with_centre=True
            )
        if snaps.profile_v_theta.size:
            profile_t = snapshot_t[-1]
            profile_r = [float(v) for v in snaps.profile_r]
            profile_v = [float(v) for v in snaps.profile_v_theta[-1]]
    reached_end = (
        relative_errors
        and record.ok
        and bool(snapshot_t)
        and abs(snapshot_t[-1] - end_time) <= 1e-9 * max(1.0, end_time)
    )
    series = record.series

    def column(name: str) -> list[float]:
        return [float(v) for v in series[name]] if name in series else []

    return RotationResult(
        scene=config["scene"],
        model=config["viscous_term"],
        eos=config["eos"],
        delta_rho=config["delta_rho"],
        n_rings=config["n_rings"],
        boundary_kind=config.get("boundary_kind", "fixed"),
        nu=config["nu"],
        status=record.status,
        blow_up=record.reason if not record.ok else None,
        t_end=end_time,
        t_reached=record.t,
        steps=record.steps,
        wall_seconds=record.wall_seconds,
        n_particles=record.n_particles,
        max_relative_error=_finite_or_none(max_re[-1]) if reached_end else None,
        max_relative_error_r=_finite_or_none(max_re_r[-1]) if reached_end else None,
        last_max_relative_error=_finite_or_none(max_re[-1]) if max_re else None,
        last_max_relative_error_r=_finite_or_none(max_re_r[-1]) if max_re_r else None,
        t=column("t"),
        angular_momentum=column("angular_momentum"),
        kinetic_energy=column("kinetic_energy"),
        snapshot_t=snapshot_t,
        max_re=max_re,
        max_re_r=max_re_r,
        profile_t=profile_t,
        profile_r=profile_r,
        profile_v_theta=profile_v,
        out_dir=str(record.out_dir),
        wall_viscosity=str(config.get("wall_viscosity", "on")),
        max_relative_error_with_centre=(
            _finite_or_none(with_centre[0]) if reached_end and with_centre else None
        ),
        max_relative_error_with_centre_r=(
            _finite_or_none(with_centre[1]) if reached_end and with_centre else None
        ),
    )


def _json_floats(values: FloatArray | Sequence[float]) -> list[float | None]:
    """``values`` as a list of floats, ``None`` where not finite (strict JSON)."""
    return [float(v) if math.isfinite(v) else None for v in np.asarray(values, dtype=float).ravel()]


def _relative_change_percent(series: Sequence[float]) -> list[float | None]:
    """``100 (s(t) / s(t0) - 1)``, as :func:`plot_runs` draws it (empty when ``s(t0)`` is 0)."""
    if not series or series[0] == 0:
        return []
    return _json_floats(100 * (np.asarray(series, dtype=float) / series[0] - 1.0))


def _relative_drift(series: Sequence[float]) -> float:
    values = np.asarray(series, dtype=float)
    if values.size == 0 or values[0] == 0:
        return math.nan
    return float(np.nanmax(np.abs(values - values[0])) / abs(values[0]))


def angular_momentum_drift(result: RotationResult) -> float:
    """``max_t |L(t) - L(t0)| / |L(t0)|`` over the output rows written."""
    return _relative_drift(result.angular_momentum)


def kinetic_energy_drift(result: RotationResult) -> float:
    """``max_t |K(t) - K(t0)| / |K(t0)|`` over the output rows written."""
    return _relative_drift(result.kinetic_energy)


def plot_runs(
    results: Sequence[RotationResult],
    path: str | Path,
    *,
    omega: float = 1.0,
    exact_profile: Callable[[FloatArray], FloatArray] | None = None,
    title: str = "",
    paper_points: Sequence[tuple[float, float] | None] | None = None,
) -> Path:
    """Four panels: ``v_theta(r)`` at the last snapshot (bin means, with
    ``Omega r``, or ``exact_profile(r)`` if given); its error against that
    curve — for the rigid rotation the relative error ``|v/(Omega r) - 1|`` of
    the bin means on a log axis, with each run's max RE of eq. 23 (hollow
    marker) and the paper's printed ``(r(max RE), max RE)`` (``paper_points``,
    one per result or ``None``; filled star) —, and the relative change of the
    fluid's angular momentum and kinetic energy against time (start values in
    the legend: the discrete disc's L(0) lies ``(1 + 1/nr)^2``-like above the
    continuum's). The curves drawn are saved beside the PNG
    (``<stem>.json``, :func:`sphref.study.result.save_figure_data`)."""
    from matplotlib.figure import Figure as MplFigure

    path = Path(path)
    path.parent.mkdir(parents=True, exist_ok=True)
    fig = MplFigure(figsize=(12, 8.4))
    grid = fig.subplots(2, 2)
    ax_v, ax_e, ax_l, ax_k = grid.ravel()
    r_max = 0.0
    points = list(paper_points) if paper_points is not None else [None] * len(results)
    drawn: list[dict[str, Any]] = []
    for k, (res, point) in enumerate(zip(results, points, strict=True)):
        colour, ls, marker = tables.curve_style(k)
        style = {"color": colour, "ls": ls, "lw": 1.0}
        label = (
            f"{paper.PAPER_NAMES.get(res.model, res.model)} nr={res.n_rings} "
            f"{paper.BOUNDARY_NAMES.get(res.boundary_kind, res.boundary_kind)}"
        )
        if res.wall_viscosity == "off":
            label += " no wall viscosity"
        if res.status != "ok":
            label += " (blow-up)"
        if res.angular_momentum:
            label += f", L(0) = {res.angular_momentum[0]:.4g}"
        if res.kinetic_energy:
            label += f", K(0) = {res.kinetic_energy[0]:.4g}"
        curve: dict[str, Any] = {
            "label": label,
            "profile_r": [],
            "profile_v_theta": [],
            "error_r": [],
            "error": [],
            "max_re_r": None,
            "max_re": None,
            "paper_point": list(point) if point is not None else None,
            "t": list(res.t),
            "angular_momentum_change": _relative_change_percent(res.angular_momentum),
            "kinetic_energy_change": _relative_change_percent(res.kinetic_energy),
        }
        drawn.append(curve)
        if res.profile_r:
            r = np.asarray(res.profile_r)
            v = np.asarray(res.profile_v_theta)
            ax_v.plot(r, v, marker=marker, ms=3, mfc="none", label=label, **style)
            curve["profile_r"], curve["profile_v_theta"] = _json_floats(r), _json_floats(v)
            r_max = max(r_max, float(r.max()))
            if exact_profile is None:
                inside = r > 0
                error = np.abs(v[inside] / (omega * r[inside]) - 1.0)
                ax_e.semilogy(r[inside], error + 1e-16, marker=marker, ms=3, mfc="none", **style)
                curve["error_r"], curve["error"] = _json_floats(r[inside]), _json_floats(error)
            else:
                error = 100 * (v - exact_profile(r))
                ax_e.plot(r, error, marker=marker, ms=3, mfc="none", **style)
                curve["error_r"], curve["error"] = _json_floats(r), _json_floats(error)
        if (
            exact_profile is None
            and res.max_relative_error is not None
            and res.max_relative_error_r is not None
        ):
            ax_e.semilogy(
                [res.max_relative_error_r],
                [res.max_relative_error],
                marker="o",
                ms=9,
                mfc="none",
                mec=colour,
                ls="none",
            )
            curve["max_re_r"], curve["max_re"] = res.max_relative_error_r, res.max_relative_error
        if point is not None:
            ax_e.semilogy([point[0]], [point[1]], marker="*", ms=12, color=colour, ls="none")
        if res.angular_momentum and res.angular_momentum[0] != 0:
            ax_l.plot(
                res.t, 100 * (np.asarray(res.angular_momentum) / res.angular_momentum[0] - 1.0), **style
            )
        if res.kinetic_energy and res.kinetic_energy[0] != 0:
            ax_k.plot(res.t, 100 * (np.asarray(res.kinetic_energy) / res.kinetic_energy[0] - 1.0), **style)
    rr = np.linspace(0.0, max(r_max, 1e-9), 200)
    reference = exact_profile(rr) if exact_profile is not None else omega * rr
    if exact_profile is not None:
        ax_v.plot(rr, reference, "k-", lw=2.2, alpha=0.35, label="exact")
        ax_e.axhline(0.0, color="k", lw=0.8)
        ax_e.set(
            xlabel="r [m]", ylabel="(v_theta - v_exact) / (Omega R) [%]", title="profile error (bin means)"
        )
    else:
        ax_v.plot(rr, reference, "k-", lw=2.2, alpha=0.35, label="Omega r")
        ax_e.plot([], [], "ko", mfc="none", ms=8, ls="none", label="max RE of eq. 23 (ours, per particle)")
        if any(point is not None for point in points):
            ax_e.plot([], [], "k*", ms=10, ls="none", label="max RE printed by the paper")
        ax_e.legend(fontsize=7, loc="upper right", frameon=False)
        ax_e.set(
            xlabel="r [m]",
            ylabel="|v_theta / (Omega r) - 1|",
            title="relative error (bin means; markers: max RE)",
        )
    ax_v.set(
        xlabel="r [m]", ylabel="v_theta [m/s]", title=title or "v_theta at the last snapshot (bin means)"
    )
    continuum = (
        f"; continuum rho = 1: L = {continuum_disc.angular_momentum(omega=omega):.4g}, "
        f"K = {continuum_disc.kinetic_energy(omega=omega):.4g}"
        if exact_profile is None
        else ""
    )
    ax_l.axhline(0.0, color="k", lw=0.8)
    ax_k.axhline(0.0, color="k", lw=0.8)
    ax_l.set(xlabel="t [s]", ylabel="L(t) / L(0) - 1 [%]", title="angular momentum of the fluid")
    ax_k.set(xlabel="t [s]", ylabel="K(t) / K(0) - 1 [%]", title="kinetic energy of the fluid")
    handles, labels = ax_v.get_legend_handles_labels()
    fig.legend(handles=handles, labels=labels, loc="lower center", ncol=2, fontsize=8, frameon=False)
    if continuum:
        fig.suptitle(continuum.lstrip("; "), fontsize=9)
    fig.tight_layout(rect=(0, 0.03 + 0.025 * math.ceil(len(labels) / 2), 1, 0.97))
    save_figure(fig, path, dpi=110)  # atomically
    explained = (
        "error: |v_theta / (Omega r) - 1| [-] of the bin means at error_r [m] (drawn + 1e-16 on the log "
        "axis); max_re [-] at max_re_r [m]: eq. 23's max RE at the end time (null: not reached); "
        "paper_point: the paper's printed (r(max RE) [m], max RE [-]) or null; reference: Omega r"
        if exact_profile is None
        else "error: 100 (v_theta - v_exact) / (Omega R) [%] of the bin means at error_r [m]; "
        "reference: the exact profile"
    )
    save_figure_data(
        path,
        {
            "title": ax_v.get_title(),
            "omega": omega,
            "runs": drawn,
            "reference": {"r": _json_floats(rr), "v_theta": _json_floats(reference)},
        },
        description="per run (runs, in legend order): profile_r [m] and profile_v_theta [m/s], the "
        f"bin-mean v_theta at the last snapshot; {explained} (its r [m] and v_theta [m/s]); t [s] with "
        "angular_momentum_change and kinetic_energy_change: L(t) / L(0) - 1 and K(t) / K(0) - 1 [%] "
        "of the fluid (empty when the start value is 0); null: not finite",
    )
    return path


def ring_disc_run(
    scene: Scene[Any], params: Any, out_dir: Path, *, backend: str, progress: bool = False
) -> RunRecord:
    """Run a ring-disc scene (rigid rotation or spin-down) with ``params``
    resolved (the spacing from the ring count), or read back the finished run
    with the same parameters and ``backend`` in ``out_dir`` (an interrupted
    cell resumes); a bad parameter is reported before anything runs, an error
    raised by the run becomes its status (:func:`sphref.study.runs.run_case`)."""
    prepare(scene, params)
    return run_case(scene, resolved(params), out_dir, backend=backend, progress=progress)
