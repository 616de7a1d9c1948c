"""Vortex spin-down (SPEC §8.3; the paper's §5.4, Figs 6–7; Monaghan's test).

The rigid-rotation disc (``R = 1``, ``Omega = 1``, rings, ``h = 1.33 dr``,
three boundary rows) with its wall stopped: the boundary rows are fixed at
zero velocity and the fluid spins down by viscous diffusion from the wall.
The exact solution is Batchelor's series
(:func:`analytic.spin_down.tangential_velocity`).

Two things the scan does not give, chosen here and documented:

- **Start time** ``t0`` (``--start-time``, default 0.1). Starting from rigid
  rotation puts a velocity jump at the wall, which the paper says breaks
  WCSPH (huge ``drho/dt``). We start from the exact solution at ``t0``,
  whose wall layer has thickness ``sqrt(nu t0)``; 0.1 makes it
  ``0.071 = 1.17 h`` at nr = 22 with the default ``nu`` (resolved by the
  kernel), and leaves 92 % of the run to ``t = 1.14`` simulated.
- **Viscosity** ``nu`` (``--viscosity``, default 0.05). At ``t = 1.14`` the
  wall layer is then ``sqrt(nu t) = 0.24`` (5 dr at nr = 22) and the core
  has decayed by ``exp(-l1^2 nu t) = 0.43`` — a profile far from rigid
  rotation and resolved by the particles, so the comparison tests the
  viscous terms rather than the layout. Sensitivity: :func:`nu_sensitivity`.

Where the wall is: the boundary rows start one spacing beyond the last
fluid ring, so the no-slip surface is taken half-way, at
``R_wall = R + wall_offset dr`` (``--wall-offset``, default 0.5). The exact
solution uses ``R_wall`` both for the start field and for the comparison.

Error measure (:func:`profile_error`): over fluid particles, RMS and max of
``v_theta - v_exact(r)`` at the end time, divided by ``Omega R``.

Measured (Tait, delta_rho 0.02, c = 10, t = 1.14; RMS error): at nr = 22
MCGVT 0.029, MVT 0.029, TVT 0.046; at nr = 44 0.018, 0.016, 0.025 — every
term converges, TVT is the worst (the paper: MCGVT/MVT agree, TVT does not;
but it says MCGVT's error *grows* with nr, which we do not see).
Sensitivity at nr = 22, MVT: nu = 0.01 / 0.02 / 0.05 gives 0.055 / 0.043 /
0.029 (a thinner wall layer is resolved by fewer particles); t0 = 0.05 /
0.1 / 0.2 gives 0.031 / 0.029 / 0.026; wall_offset = 0 / 0.5 / 1 gives
0.045 / 0.029 / 0.012 — the SPH wall acts as if it were at the first
boundary row, an O(dr) effect that dominates the error at nr = 22. The
default 0.5 is kept as the a-priori choice (each boundary particle stands
for the area from half a spacing inside it) and the sensitivity is reported.

Cost: nr = 22 to t = 1.14 is about 1400 steps, ~25 s on 2 cores; nr = 44
about 2 min. Command: ``python -m sphref.scenes.spin_down [--n-rings 22]``
(or ``sphref run spin-down`` once the registry imports this module).
"""
from __future__ import annotations

import argparse
import dataclasses
from collections.abc import Sequence
from dataclasses import dataclass
from pathlib import Path

import numpy as np

from analytic import spin_down as exact

from .. import diagnostics, layouts, paper, particles, report, viscosity
from ..boundaries import Wall
from . import register
from ._base import CommonParams, Scene, Setup, param, run_scene


def _registered(cls):
    """Register the scene, except when this file runs as ``python -m``: then
    the package import has already registered the module's own copy."""
    return cls if __name__ == "__main__" else register(cls)
from .rigid_rotation import BOUNDARY_ROWS, RotationResult, check_ring_disc, plot_runs, read_run, stored_params, stored_run

#: The paper's comparison time.
COMPARISON_TIME = 1.14
#: Default start time (see module docstring).
DEFAULT_START_TIME = 0.1
#: Default kinematic viscosity (see module docstring).
DEFAULT_NU = 0.05


@dataclass(frozen=True)
class Params(CommonParams):
    """Spin-down of the disc after its wall stops (defaults: nr = 22, MCGVT)."""

    viscous_term: str = param("monaghan", "viscous term (SPEC §4)", choices=viscosity.MODELS, check=None)
    dx: float = param(0.0, "ring spacing dr; 0 means radius / n_rings", units="m", check="non_negative")
    sound_speed: float = param(10.0, "numerical sound speed c (as the rigid rotation)", units="m/s")
    viscosity: float = param(DEFAULT_NU, "kinematic viscosity nu (not in the paper: documented default)",
                             units="m^2/s")
    end_time: float = param(COMPARISON_TIME, "end time, the paper's comparison time 1.14", units="s")
    output_interval: float = param(0.02, "time between diagnostics rows", units="s")
    snapshot_interval: float = param(0.26, "time between particle snapshots", units="s")
    n_rings: int = param(22, "fluid rings nr (dr = radius / nr)", check="whole")
    radius: float = param(1.0, "radius of the outermost fluid ring R", units="m")
    omega: float = param(1.0, "angular velocity before the wall stopped", units="rad/s")
    boundary_rows: int = param(BOUNDARY_ROWS, "rows of boundary particles (at rest)", check="whole")
    start_time: float = param(DEFAULT_START_TIME, "start from the exact solution at this t0 > 0", units="s")
    wall_offset: float = param(0.5, "no-slip wall at R + wall_offset dr (half-way to the first boundary row)",
                               check="non_negative")


def resolved(params: Params) -> Params:
    """``params`` with ``dx`` set to ``radius / n_rings``."""
    return dataclasses.replace(params, dx=params.radius / params.n_rings)


def wall_radius(params: Params) -> float:
    """``R_wall = R + wall_offset dr``: where the exact solution has ``v = 0``."""
    return params.radius * (1.0 + params.wall_offset / params.n_rings)


@_registered
class SpinDown(Scene):
    name = "spin-down"
    summary = "spin-down of a disc after its wall stops, against Batchelor (SPEC §8 scene 3, Figs 6-7)"
    Params = Params

    def check(self, params: Params) -> None:
        check_ring_disc(params)
        if params.boundary_rows < 1:
            raise ValueError(f"--boundary-rows must be >= 1, got {params.boundary_rows!r}")
        if params.viscosity <= 0:
            raise ValueError(f"--viscosity must be > 0 for a spin-down, got {params.viscosity!r}")
        if not params.start_time < params.end_time:
            raise ValueError(f"--start-time must be < --end-time ({params.end_time!r}), got {params.start_time!r}")
        if params.wall_offset > params.boundary_rows:
            raise ValueError(f"--wall-offset must be <= --boundary-rows ({params.boundary_rows}), "
                             f"got {params.wall_offset!r}")

    def build(self, params: Params) -> Setup:
        params = resolved(params)
        spacing = params.dx
        layout = layouts.rings(params.n_rings, spacing, boundary_rows=params.boundary_rows)
        rho0 = self.start_density(params)
        r = np.hypot(layout.x, layout.y)
        fluid = ~layout.is_boundary
        v_theta = np.zeros(layout.n_particles)
        v_theta[fluid] = exact.tangential_velocity(
            r[fluid], params.start_time, omega=params.omega, radius=wall_radius(params), nu=params.viscosity)
        with np.errstate(invalid="ignore", divide="ignore"):
            vx = np.where(r > 0, -v_theta * layout.y / r, 0.0)
            vy = np.where(r > 0, v_theta * layout.x / r, 0.0)
        p = particles.from_layout(layout, rho0, vx, vy)
        reach = (params.n_rings + params.boundary_rows + 1) * spacing
        limits = self.limits(params, p, rho0, reach)
        edges = diagnostics.ring_bin_edges(params.n_rings, spacing)
        frame = diagnostics.Frame(centre=(0.0, 0.0), profile_edges=edges)
        return Setup(p, [Wall(p.boundary, "fixed")], self.physics(params), limits, frame,
                     start_time=params.start_time,
                     extra_config={"ring_spacing": spacing, "wall_radius": wall_radius(params)})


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

    def as_dict(self) -> dict:
        return dataclasses.asdict(self)


def profile_error(r: np.ndarray, v_theta: np.ndarray, t: float, params: Params) -> tuple[float, float, float, np.ndarray]:
    """``(rms, max, r of max, exact)`` of ``v_theta - v_exact(r, t)`` over the
    given fluid particles, in units of ``Omega R``; radii beyond the wall
    (a particle pushed out by the pressure) are compared at the wall."""
    radius = wall_radius(params)
    exact_v = exact.tangential_velocity(np.minimum(r, radius), t, omega=params.omega, radius=radius,
                                        nu=params.viscosity)
    error = (v_theta - exact_v) / (abs(params.omega) * params.radius)
    k = int(np.argmax(np.abs(error)))
    return float(np.sqrt(np.mean(error**2))), float(abs(error[k])), float(r[k]), exact_v


def run(params: Params = Params(), out_dir: str | Path = "runs/spin-down", *,
        progress: bool = False) -> SpinDownResult:
    """Run the spin-down into ``out_dir``; returns the run record and the
    profile error against Batchelor at the end time, and writes
    ``spin_down.png`` (profile with the exact curve, L(t), K(t))."""
    SpinDown().validate(params)  # before resolving dx, so a bad --dx is reported
    params = resolved(params)
    run_result = run_scene(SpinDown(), params, out_dir, progress=progress)
    return _collect(params, out_dir, run_result)


def load(out_dir: str | Path) -> SpinDownResult:
    """The :class:`SpinDownResult` of a run already written to ``out_dir``."""
    return _collect(stored_params(out_dir, Params), out_dir, stored_run(out_dir), plot=False)


def _collect(params: Params, out_dir: str | Path, run_result, *, plot: bool = True) -> SpinDownResult:
    record = read_run(out_dir, SpinDown.name, params, run_result, relative_errors=False)
    rms = max_err = max_r = None
    pr: list[float] = []
    pv: list[float] = []
    pe: list[float] = []
    with np.load(Path(out_dir) / "snapshots.npz") as data:
        t_last = float(data["t"][-1])
        if run_result.blow_up is None and abs(t_last - params.end_time) <= 1e-9 * max(1.0, params.end_time):
            fluid = ~data["is_boundary"]
            x, y, vx, vy = (data[name][-1][fluid] for name in ("x", "y", "vx", "vy"))
            r = np.hypot(x, y)
            with np.errstate(invalid="ignore", divide="ignore"):
                v_theta = np.where(r > 0, (x * vy - y * vx) / r, 0.0)
            rms, max_err, max_r, exact_v = profile_error(r, v_theta, t_last, params)
            order = np.argsort(r, kind="stable")
            pr, pv, pe = r[order].tolist(), v_theta[order].tolist(), exact_v[order].tolist()
    result = SpinDownResult(record, wall_radius(params), params.wall_offset, params.start_time,
                            rms, max_err, max_r, pr, pv, pe)
    if not plot:
        return result
    radius = wall_radius(params)
    plot_runs([record], Path(out_dir) / "spin_down.png",
              exact_profile=lambda rr: exact.tangential_velocity(
                  np.minimum(rr, radius), params.end_time, omega=params.omega, radius=radius, nu=params.viscosity),
              title=f"spin-down, t = {params.end_time:g}")
    return result


def run_comparison(
    out_dir: str | Path,
    *,
    models: Sequence[str] = ("monaghan", "morris", "takeda"),
    n_rings: Sequence[int] = (22,),
    progress: bool = False,
    **overrides,
) -> list[SpinDownResult]:
    """The Figs 6–7 analogue: each term at each nr, into
    ``out_dir/<model>-nr<nr>``; writes ``out_dir/spin_down_profiles.png``."""
    results = []
    for n in n_rings:
        for model in models:
            params = Params(viscous_term=model, n_rings=n, **overrides)
            results.append(run(params, Path(out_dir) / f"{model}-nr{n}", progress=progress))
    plot_profiles(results, Path(out_dir) / "spin_down_profiles.png")
    return results


def nu_sensitivity(out_dir: str | Path, *, nus: Sequence[float] = (0.01, 0.02, 0.05),
                   models: Sequence[str] = ("monaghan", "morris", "takeda"), n_rings: int = 22,
                   progress: bool = False, **overrides) -> list[SpinDownResult]:
    """The same comparison for several ``nu`` (the unknown parameter), into
    ``out_dir/nu<nu>/<model>-nr<nr>``."""
    results = []
    for nu in nus:
        results += run_comparison(Path(out_dir) / f"nu{nu:g}", models=models, n_rings=(n_rings,),
                                  progress=progress, viscosity=nu, **overrides)
    return results


def plot_profiles(results: Sequence[SpinDownResult], path: str | Path) -> Path:
    """``v_theta`` of every fluid particle against ``r`` at the end, one panel
    per nr, each term in its colour, with Batchelor's curve."""
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    path = Path(path)
    path.parent.mkdir(parents=True, exist_ok=True)
    rings = sorted({res.run.n_rings for res in results})
    fig, axes = plt.subplots(1, len(rings), figsize=(5.5 * len(rings), 4.2), squeeze=False)
    for axis, n in zip(axes[0], rings):
        drawn_exact = False
        for res in (x for x in results if x.run.n_rings == n):
            if not res.particle_r:
                continue
            name = paper.PAPER_NAMES.get(res.run.model, res.run.model)
            axis.plot(res.particle_r, res.particle_v_theta, ".", ms=2,
                      label=f"{name} (RMS err {report.format_number(res.rms_error)})")
            if not drawn_exact:
                axis.plot(res.particle_r, res.exact_v_theta, "k-", lw=1, label="Batchelor")
                drawn_exact = True
        axis.set(xlabel="r", ylabel="v_theta", title=f"spin-down, nr = {n}")
        axis.legend(fontsize=7)
    fig.tight_layout()
    fig.savefig(path, dpi=110)
    plt.close(fig)
    return path


def comparison_markdown(results: Sequence[SpinDownResult]) -> str:
    """Table of RMS/max profile errors per term and nr, with the paper's
    qualitative claim (Figs 6-7 have no numbers) and a sentence on trends."""
    rows = []
    for res in results:
        rows.append({
            "model": paper.PAPER_NAMES[res.run.model], "nr": res.run.n_rings, "nu": res.run.nu,
            "t0": res.start_time, "offset": res.wall_offset,
            "status": "ok" if res.run.ok else f"blow-up at t = {report.format_number(res.run.t_reached)}",
            "rms": res.rms_error, "max": res.max_error, "r": res.max_error_r,
        })
    columns = [
        report.Column("term", "model"), report.Column("nr", "nr"), report.Column("nu", "nu"),
        report.Column("t0", "t0"), report.Column("wall offset / dr", "offset"), report.Column("run", "status"),
        report.Column("RMS |v - v_exact| / (Omega R)", "rms"), report.Column("max", "max"),
        report.Column("r of max", "r"),
    ]
    text = report.markdown_table(columns, rows)
    sentences = [f"Paper (Fig. 6): {paper.FIGURE_CLAIMS['fig6']} Paper (Fig. 7): {paper.FIGURE_CLAIMS['fig7']}"]
    # trends in nr, only between runs that differ in nr alone
    groups: dict[tuple, list[tuple[int, float]]] = {}
    for res in results:
        if res.rms_error is not None:
            key = (res.run.model, res.run.nu, res.start_time, res.wall_offset)
            groups.setdefault(key, []).append((res.run.n_rings, res.rms_error))
    for (model, nu, t0, offset), series in sorted(groups.items()):
        series.sort()
        if len(series) >= 2 and series[0][0] != series[-1][0]:
            trend = "falls" if series[-1][1] < series[0][1] else "grows"
            sentences.append(
                f"Ours, {paper.PAPER_NAMES[model]} (nu = {nu:g}, t0 = {t0:g}, wall offset {offset:g} dr): "
                f"the RMS error {trend} from {report.format_number(series[0][1])} (nr = {series[0][0]}) "
                f"to {report.format_number(series[-1][1])} (nr = {series[-1][0]}).")
    return text + "\n" + " ".join(sentences) + "\n"


def _main(argv: Sequence[str] | None = None) -> int:
    parser = argparse.ArgumentParser(prog="python -m sphref.scenes.spin_down",
                                     description="Spin-down of the disc against Batchelor's solution.")
    parser.add_argument("--n-rings", type=int, nargs="+", default=[22])
    parser.add_argument("--models", nargs="+", default=["monaghan", "morris", "takeda"])
    parser.add_argument("--viscosity", type=float, default=DEFAULT_NU)
    parser.add_argument("--out", type=Path, default=Path("runs/spin-down"))
    args = parser.parse_args(argv)
    results = run_comparison(args.out, models=args.models, n_rings=args.n_rings, viscosity=args.viscosity,
                             progress=True)
    print(comparison_markdown(results))
    return 0


if __name__ == "__main__":
    raise SystemExit(_main())
