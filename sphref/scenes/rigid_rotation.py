"""Rigid rotation of a disc (SPEC §8.2; the paper's §5.3, Tables I–IV, Figs 2–5).

Part 1 — the initial viscous force (Table I analogue, no time stepping).
For ``v = Omega x r`` every viscous stress vanishes, so any nonzero ``Pi_a`` is
discretisation error. On ``nr`` rings (``R = 1``, ``dr = R/nr``,
``h = 1.33 dr``), with three boundary rows rotating at ``Omega r`` (so the
velocity field is exactly linear on every particle) and every particle in
the sums, :func:`initial_force_table` gives max and RMS over the *interior*
of the paper's non-dimensional forces:

- MVT (``morris``): ``|Pi| rho h / (4 Omega mu)``;
- every other term: ``|Pi| rho h / (Omega mu)`` (TVT's normalisation).

*Interior* means fluid particles with ``r <= R - 3h``, ``R = nr dr`` the
radius of the outermost fluid ring: their whole kernel support lies inside
the fluid disc. Because the boundary rows carry the same linear field, the
boundary itself adds no error; what is measured is the layout's quadrature
error. MCGVT/CVT vanish exactly (``v_ab . r_ab = 0`` in each pair).

What we find (``python -m sphref.scenes.rigid_rotation --table``): the
maximum sits on the first ring (``r = dr``) at every ``nr`` and is the same
number, 0.0345 (MVT) and 0.0730 (TVT), because with ``h/dr`` fixed the
neighbourhood of ring ``k`` is the same figure scaled by ``dr``, whatever
``nr``; the RMS falls only slowly (about ``nr^-1.3``). The paper's Table I
falls by five to six decades per ten rings (0.366, 3.6e-6, 3.4e-12), which
no ring layout with fixed ``h/dr`` can do. :func:`initial_force_hypotheses`
tests the readings that might explain it (the scan's ``nint`` ring rule, a
fixed ``h`` instead of a fixed ``h/dr``, a square-lattice disc, max over all
fluid particles); see the report text it returns.

Part 2 — the scene (Tables II–IV, Figs 2, 3, 5). The disc rotates at
``v = Omega x r`` from a uniform density ``rho_0``, inside three boundary
rows that rotate at ``Omega r`` — ``fixed`` (fb: positions fixed, velocity
prescribed) or ``moving`` (mpb: positions rotate rigidly) — to ``t = 4 pi``
with ``c = 10`` and the EOS setting of each table (:data:`EOS_SETTINGS`).
``nu`` is not in the scan: default :data:`DEFAULT_NU` = 0.01 (a parameter).
:func:`run` returns a :class:`RotationResult` (max RE of eq. 23 and its
radius at ``t = 4 pi``, ``L(t)``, ``K(t)``, the final ``v_theta`` profile,
and any blow-up with its reason) and writes ``rotation.png``;
:func:`run_table` runs the cells of a paper table and :func:`table_markdown`
sets them beside the paper's numbers. RE excludes the particle that starts
at the centre (see :func:`relative_error`). ``boundary_rows = 0`` gives a
free disc (all forces internal), used by the tests for the
angular-momentum claim.

Cost: the table and its hypotheses take about 2 s on 2 cores; one scene run
to ``4 pi`` is ~16600 steps at nr = 22 (2030 particles) and ~33000 at
nr = 44 (7065): measured 2.5–5 min at nr = 22 and 6–20 min at nr = 44 on
2 cores (the low ends on a quiet machine, the high ends shared); nr = 88
(~27000 particles, ~66000 steps) is estimated at 1–3 hours. Commands: ``python -m sphref.scenes.rigid_rotation --table [--out DIR]``;
``sphref run rigid-rotation --n-rings 22 --viscous-term morris --out DIR``
(once :mod:`sphref.scenes` imports this module).
"""
from __future__ import annotations

import argparse
import dataclasses
import math
from collections.abc import Sequence
from dataclasses import asdict, dataclass
from pathlib import Path

import numpy as np

from .. import _checks, diagnostics, kernel, layouts, paper, particles, report, viscosity
from ..boundaries import Wall
from . import register
from ._base import CommonParams, Scene, Setup, param, run_scene


def _registered(cls):
    """Register the scene, except when this file runs as ``python -m``: then
    the package import has already registered the module's own copy."""
    return cls if __name__ == "__main__" else register(cls)

#: The paper's ratio of smoothing length to ring spacing.
H_OVER_DR = 1.33
#: Boundary rows of the rotating wall (SPEC §6).
BOUNDARY_ROWS = 3
#: Rings of Table I.
TABLE_I_RINGS = (10, 20, 30)
#: Viscosity for the initial-force table: any value, the normalised force is independent of it.
TABLE_I_MU = 0.01

#: Layout variants of :func:`initial_force`.
LAYOUTS = ("rings", "rings-nint", "lattice")


# --------------------------------------------------------------------------
# Part 1: initial viscous force (Table I analogue)
# --------------------------------------------------------------------------


def force_normalisation(model: str) -> float:
    """The paper's divisor ``k`` in ``|Pi| rho h / (k Omega mu)``: 4 for MVT, 1 otherwise."""
    _checks.choice("model", model, viscosity.MODELS)
    return 4.0 if model == "morris" else 1.0


def _nint_rings(n_rings: int, spacing: float, boundary_rows: int) -> layouts.Layout:
    """Rings with ``nint(2 pi k)`` particles on ring ``k`` (the scan's text's rule;
    :mod:`sphref.layouts` uses ``floor``, which matches the paper's counts)."""
    xs, ys, boundary = [np.zeros(1)], [np.zeros(1)], [np.zeros(1, dtype=bool)]
    for k in range(1, n_rings + boundary_rows + 1):
        count = int(np.rint(2.0 * np.pi * k))
        angle = 2.0 * np.pi * np.arange(count) / count
        xs.append(k * spacing * np.cos(angle))
        ys.append(k * spacing * np.sin(angle))
        boundary.append(np.full(count, k > n_rings))
    x, y = np.concatenate(xs), np.concatenate(ys)
    return layouts.Layout(x, y, np.full(x.size, spacing**2), np.concatenate(boundary), spacing)


def _lattice_disc(n_rings: int, spacing: float, boundary_rows: int) -> layouts.Layout:
    """Square-lattice points of spacing ``dr`` inside ``r <= (nr + rows) dr``;
    those beyond ``nr dr`` are boundary."""
    index = np.arange(-(n_rings + boundary_rows), n_rings + boundary_rows + 1)
    ix, iy = np.meshgrid(index, index, indexing="xy")
    x, y = (ix.ravel() * spacing).astype(float), (iy.ravel() * spacing).astype(float)
    radius_in_dr = np.hypot(ix.ravel(), iy.ravel())
    keep = radius_in_dr <= n_rings + boundary_rows + 1e-9
    x, y = x[keep], y[keep]
    is_boundary = radius_in_dr[keep] > n_rings + 1e-9
    return layouts.Layout(x, y, np.full(x.size, spacing**2), is_boundary, spacing)


def disc_layout(n_rings: int, *, radius: float = 1.0, boundary_rows: int = BOUNDARY_ROWS,
                layout: str = "rings") -> layouts.Layout:
    """The disc of ``n_rings`` fluid rings of radius ``radius`` plus boundary rows.
    ``layout``: ``rings`` (floor(2 pi k), the project's), ``rings-nint``, ``lattice``."""
    _checks.choice("layout", layout, LAYOUTS)
    if not _checks.is_whole(n_rings, 1):
        raise ValueError(f"n_rings must be a whole number >= 1, got {n_rings!r}")
    radius = _checks.positive("radius", radius)
    spacing = radius / int(n_rings)
    if layout == "rings":
        return layouts.rings(int(n_rings), spacing, boundary_rows=boundary_rows)
    if not _checks.is_whole(boundary_rows, 0):
        raise ValueError(f"boundary_rows must be a whole number >= 0, got {boundary_rows!r}")
    if layout == "rings-nint":
        return _nint_rings(int(n_rings), spacing, int(boundary_rows))
    return _lattice_disc(int(n_rings), spacing, int(boundary_rows))


@dataclass(frozen=True)
class InitialForce:
    """Non-dimensional initial viscous force of one term on one disc.

    ``max``/``rms`` over interior particles (fluid, ``r <= R - 3h``);
    ``radius_of_max`` where the max sits; ``max_all_fluid`` over every
    fluid particle; ``paper`` the Table I value (``None`` where the paper has
    none). ``normalisation`` names the divisor used.
    """

    layout: str
    n_rings: int
    h_over_dr: float
    model: str
    normalisation: str
    n_interior: int
    max: float
    rms: float
    radius_of_max: float
    max_all_fluid: float
    paper: float | None


def _paper_table_i(model: str, n_rings: int) -> float | None:
    for row in paper.TABLE_I:
        if row.n_rings == n_rings:
            return {"morris": row.morris, "takeda": row.takeda}.get(model)
    return None


def initial_force(
    n_rings: int,
    model: str,
    *,
    h_over_dr: float = H_OVER_DR,
    h: float | None = None,
    layout: str = "rings",
    boundary_rows: int = BOUNDARY_ROWS,
    radius: float = 1.0,
    omega: float = 1.0,
    density: float = 1.0,
    mu: float = TABLE_I_MU,
) -> tuple[InitialForce, np.ndarray, np.ndarray]:
    """Initial viscous force of ``model`` for ``v = Omega x r`` on the disc.

    ``h`` overrides ``h_over_dr * dr`` (to test a fixed smoothing length).
    Returns the summary and, for plots, the radii and normalised ``|Pi|`` of
    every fluid particle.
    """
    _checks.choice("model", model, viscosity.MODELS)
    omega = _checks.positive("omega", omega)
    density = _checks.positive("density", density)
    mu = _checks.positive("mu", mu)
    disc = disc_layout(n_rings, radius=radius, boundary_rows=boundary_rows, layout=layout)
    spacing = disc.spacing
    h_value = _checks.positive("h_over_dr", h_over_dr) * spacing if h is None else _checks.positive("h", h)
    positions = np.column_stack((disc.x, disc.y))
    velocities = omega * np.column_stack((-disc.y, disc.x))
    masses = density * disc.area
    densities = np.full(disc.n_particles, density)
    pi = viscosity.acceleration(model, positions, velocities, masses, densities, mu, h_value,
                                rho_ref=density)
    k = force_normalisation(model)
    normalised = np.hypot(pi[:, 0], pi[:, 1]) * density * h_value / (k * omega * mu)
    r = np.hypot(disc.x, disc.y)
    fluid = ~disc.is_boundary
    fluid_radius = int(n_rings) * spacing
    interior = fluid & (r <= fluid_radius - kernel.support_radius(h_value) + 1e-12 * radius)
    if not interior.any():
        raise ValueError(
            f"n_rings={n_rings!r} with h={h_value:.4g} leaves no interior particle "
            f"(r <= R - 3h); use more rings or a smaller h"
        )
    values = normalised[interior]
    where = int(np.argmax(values))
    summary = InitialForce(
        layout=layout,
        n_rings=int(n_rings),
        h_over_dr=h_value / spacing,
        model=model,
        normalisation=f"|Pi| rho h / ({'4 ' if k == 4.0 else ''}Omega mu)",
        n_interior=int(interior.sum()),
        max=float(values[where]),
        rms=float(np.sqrt(np.mean(values**2))),
        radius_of_max=float(r[interior][where]),
        max_all_fluid=float(normalised[fluid].max()),
        paper=_paper_table_i(model, int(n_rings)) if (layout == "rings" and h is None
                                                    and abs(h_over_dr - H_OVER_DR) < 1e-12) else None,
    )
    return summary, r[fluid], normalised[fluid]


def initial_force_table(
    n_rings: Sequence[int] = TABLE_I_RINGS,
    models: Sequence[str] = viscosity.MODELS,
    *,
    h_over_dr: float = H_OVER_DR,
    out_dir: str | Path | None = None,
) -> list[InitialForce]:
    """The Table I analogue: one :class:`InitialForce` per (nr, model), rings
    layout, ``h = h_over_dr * dr``. With ``out_dir``, also writes
    ``initial_force_profile.png`` (normalised ``|Pi|`` against ``r``)."""
    rows: list[InitialForce] = []
    profiles: dict[tuple[int, str], tuple[np.ndarray, np.ndarray]] = {}
    for n in n_rings:
        for model in models:
            summary, r, values = initial_force(n, model, h_over_dr=h_over_dr)
            rows.append(summary)
            profiles[(summary.n_rings, model)] = (r, values)
    if out_dir is not None:
        _plot_initial_force_profiles(profiles, Path(out_dir) / "initial_force_profile.png")
    return rows


@dataclass(frozen=True)
class Hypothesis:
    """One reading of Table I tested against the paper's fall with ``nr``."""

    name: str
    description: str
    rows: tuple[InitialForce, ...]

    def decades_per_ten_rings(self, model: str, statistic: str = "max") -> float:
        """Average ``log10`` fall of ``statistic`` per ten rings between the
        smallest and largest ``nr`` (the paper's: 5.5 for MVT, 4.9 for TVT),
        rounded to 0.01 (round-off noise reads as 0)."""
        picked = sorted((r.n_rings, getattr(r, statistic)) for r in self.rows if r.model == model)
        (n0, v0), (n1, v1) = picked[0], picked[-1]
        if v0 <= 0 or v1 <= 0:
            return math.inf
        return round(10.0 * (math.log10(v0) - math.log10(v1)) / (n1 - n0), 2) + 0.0


def paper_decades_per_ten_rings(model: str) -> float:
    """The paper's Table I fall, in decades per ten rings from nr = 10 to 30."""
    values = {"morris": [r.morris for r in paper.TABLE_I], "takeda": [r.takeda for r in paper.TABLE_I]}
    _checks.choice("model", model, tuple(values))
    v = values[model]
    return 10.0 * (math.log10(v[0]) - math.log10(v[-1])) / (paper.TABLE_I[-1].n_rings - paper.TABLE_I[0].n_rings)


def initial_force_hypotheses(n_rings: Sequence[int] = TABLE_I_RINGS) -> list[Hypothesis]:
    """Readings of Table I that might explain the paper's fast fall, each
    computed for MVT and TVT: the project's rings; the scan's ``nint`` ring
    rule; a fixed ``h = 1.33 / nr_min`` (so ``h/dr`` grows with ``nr``); a
    square-lattice disc. (Max over all fluid particles, not just the
    interior, is in every row as ``max_all_fluid``.)"""
    models = ("morris", "takeda")
    smallest = min(n_rings)
    cases = [
        ("rings", "project rings, floor(2 pi k), h = 1.33 dr", {"layout": "rings"}),
        ("rings-nint", "the scan's nint(2 pi k) rule, h = 1.33 dr", {"layout": "rings-nint"}),
        ("fixed-h", f"project rings with fixed h = 1.33/{smallest} (h/dr = 1.33 nr/{smallest})",
         {"layout": "rings", "h": H_OVER_DR / smallest}),
        ("lattice", "square-lattice disc, h = 1.33 dx", {"layout": "lattice"}),
    ]
    out = []
    for name, description, kwargs in cases:
        rows = tuple(initial_force(n, model, **kwargs)[0] for n in n_rings for model in models)
        out.append(Hypothesis(name, description, rows))
    return out


def initial_force_markdown(rows: Sequence[InitialForce], hypotheses: Sequence[Hypothesis] = ()) -> str:
    """The report section for Table I: our max/RMS beside the paper's value,
    the hypotheses table, and the sentences that say what they show."""
    columns = [
        report.Column("nr", "n_rings"), report.Column("term", "model"),
        report.Column("normalisation", "normalisation"), report.Column("interior particles", "n_interior"),
        report.Column("max (ours)", "max"), report.Column("RMS (ours)", "rms"),
        report.Column("r of max", "radius_of_max"), report.Column("paper", "paper"),
    ]
    parts = [report.markdown_table(columns, [asdict(r) for r in rows])]
    morris = sorted((r.n_rings, r.max, r.rms) for r in rows if r.model == "morris")
    takeda = sorted((r.n_rings, r.max, r.rms) for r in rows if r.model == "takeda")
    zero_terms = sorted({r.model for r in rows if r.model in ("monaghan", "cleary")})
    zero_max = max((r.max for r in rows if r.model in zero_terms), default=0.0)
    sentences = []
    if zero_terms:
        sentences.append(
            f"{', '.join(zero_terms)} give {report.format_number(zero_max)} at every nr "
            "(each pair's v_ab . r_ab is exactly zero), as the paper says."
        )
    if morris and takeda:
        sentences.append(
            "For MVT and TVT our interior maximum is the same at every nr "
            f"({report.format_number(morris[0][1])} and {report.format_number(takeda[0][1])}), on the "
            "first ring, because with h/dr fixed each ring's neighbourhood is the same figure scaled "
            f"by dr; the RMS falls slowly ({report.format_number(morris[0][2])} to "
            f"{report.format_number(morris[-1][2])} for MVT). The paper's values fall by "
            f"{paper_decades_per_ten_rings('morris'):.1f} (MVT) and "
            f"{paper_decades_per_ten_rings('takeda'):.1f} (TVT) decades per ten rings and start "
            "10x higher than ours at nr = 10: we do not reproduce Table I."
        )
    parts.append(" ".join(sentences) + "\n")
    if hypotheses:
        hyp_rows = []
        for hyp in hypotheses:
            for model in ("morris", "takeda"):
                picked = sorted((r for r in hyp.rows if r.model == model), key=lambda r: r.n_rings)
                hyp_rows.append({
                    "name": hyp.name, "description": hyp.description, "model": model,
                    "max": ", ".join(report.format_number(r.max) for r in picked),
                    "all": ", ".join(report.format_number(r.max_all_fluid) for r in picked),
                    "fall": hyp.decades_per_ten_rings(model),
                    "paper_fall": paper_decades_per_ten_rings(model),
                })
        hyp_columns = [
            report.Column("reading", "name"), report.Column("what", "description"),
            report.Column("term", "model"), report.Column("interior max at nr = 10, 20, 30", "max"),
            report.Column("max over all fluid", "all"),
            report.Column("decades per 10 rings (ours)", "fall", 2),
            report.Column("decades per 10 rings (paper)", "paper_fall", 2),
        ]
        parts.append(report.markdown_table(hyp_columns, hyp_rows))
        best = max(((h.decades_per_ten_rings(m), h.name, m) for h in hypotheses for m in ("morris", "takeda")
                    if math.isfinite(h.decades_per_ten_rings(m))), default=None)
        lattice = next((h for h in hypotheses if h.name == "lattice"), None)
        text = (
            "None of these readings gives the paper's steady fall of about five decades per ten rings "
            "from a value near 0.4-0.7 at nr = 10"
        )
        if best is not None:
            text += f" (the steepest finite fall is {best[0]:.2f} decades per ten rings: {best[1]}, {best[2]})"
        text += "."
        if lattice is not None:
            lat_max = max(r.max for r in lattice.rows)
            text += (
                f" On a square lattice the interior force is round-off ({report.format_number(lat_max)}) "
                "at every nr, by symmetry: a lattice-like interior would explain tiny values but not a "
                "0.37 at nr = 10 followed by a steady fall."
            )
        text += (
            " Which particle, norm, viscosity and h the paper used for Table I is not in the scan; "
            "we report the definition above and do not fit it."
        )
        parts.append(text + "\n")
    return "\n".join(parts)


def _plot_initial_force_profiles(profiles: dict[tuple[int, str], tuple[np.ndarray, np.ndarray]],
                                 path: Path) -> Path:
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    path.parent.mkdir(parents=True, exist_ok=True)
    models = [m for m in ("morris", "takeda") if any(key[1] == m for key in profiles)]
    fig, axes = plt.subplots(1, max(1, len(models)), figsize=(5 * max(1, len(models)), 3.8), squeeze=False)
    for axis, model in zip(axes[0], models):
        for (n, m), (r, values) in sorted(profiles.items()):
            if m != model:
                continue
            axis.semilogy(r, np.maximum(values, 1e-17), ".", ms=3, label=f"nr = {n}")
        axis.set_xlabel("r")
        axis.set_ylabel(f"|Pi| rho h / ({'4 ' if model == 'morris' else ''}Omega mu)")
        axis.set_title(f"{paper.PAPER_NAMES[model]}: initial force, rigid rotation")
        axis.legend()
    fig.tight_layout()
    fig.savefig(path, dpi=110)
    plt.close(fig)
    return path


# --------------------------------------------------------------------------
# Part 2: the time-dependent scene (Tables II-IV, Figs 2, 3, 5)
# --------------------------------------------------------------------------

#: The paper's three EOS settings, by table: (EOS key, delta_rho).
EOS_SETTINGS: dict[str, tuple[str, float]] = {
    "II": ("tait", 0.02),
    "III": ("tait", 0.0),
    "IV": ("linear", 0.0),
}

#: Default kinematic viscosity. The scan does not give nu; 0.01 makes the
#: viscous time R^2/nu = 100 long against the run (4 pi) while the viscous
#: terms still act (Re = Omega R^2 / nu = 100), and keeps dt sound-limited
#: (h^2/nu >> h/c at every nr used). The report shows how max RE moves with nu.
DEFAULT_NU = 0.01


@dataclass(frozen=True)
class Params(CommonParams):
    """Rigid rotation of a disc (defaults: the paper's Table II, nr = 22, fb)."""

    viscous_term: str = param("monaghan", "viscous term (SPEC §4)", choices=viscosity.MODELS, check=None)
    dx: float = param(0.0, "ring spacing dr; 0 means radius / n_rings (the paper's choice)",
                      units="m", check="non_negative")
    sound_speed: float = param(10.0, "numerical sound speed c (the paper: 10 x max speed)", units="m/s")
    viscosity: float = param(DEFAULT_NU, "kinematic viscosity nu (not in the paper: documented default)",
                             units="m^2/s", check="non_negative")
    end_time: float = param(4.0 * math.pi, "simulated end time (the paper: 4 pi, two turns)", units="s")
    output_interval: float = param(math.pi / 16.0, "time between diagnostics rows", units="s")
    snapshot_interval: float = param(math.pi, "time between particle snapshots", units="s")
    n_rings: int = param(22, "fluid rings nr (dr = radius / nr)", check="whole")
    radius: float = param(1.0, "disc radius R (outermost fluid ring)", units="m")
    omega: float = param(1.0, "angular velocity Omega of the fluid and the wall", units="rad/s")
    boundary_kind: str = param("fixed", "wall kind: fixed (fb: positions fixed) or moving (mpb: rotating)",
                               choices=("fixed", "moving"), check=None)
    boundary_rows: int = param(BOUNDARY_ROWS, "rows of boundary particles rotating at Omega r "
                               "(0: a free disc, no wall)", check="whole")


def resolved(params: Params) -> Params:
    """``params`` with ``dx`` set to the ring spacing ``radius / n_rings``."""
    return dataclasses.replace(params, dx=params.radius / params.n_rings)


def check_ring_disc(params) -> None:
    """Checks shared by the ring-disc scenes (this one and the spin-down):
    at least two rings, and ``--dx`` either 0 or the spacing the rings fix."""
    if params.n_rings < 2:
        raise ValueError(f"--n-rings must be >= 2, got {params.n_rings!r}")
    spacing = params.radius / params.n_rings
    if params.dx != 0 and abs(params.dx - spacing) > 1e-12 * spacing:
        raise ValueError(
            f"--dx must be 0 or radius / n_rings = {spacing!r} (rings fix the spacing), got {params.dx!r}"
        )


@_registered
class RigidRotation(Scene):
    name = "rigid-rotation"
    summary = "rigid rotation of a disc inside a rotating wall (SPEC §8 scene 2, Tables II-IV)"
    Params = Params

    def check(self, params: Params) -> None:
        check_ring_disc(params)

    def build(self, params: Params) -> Setup:
        params = resolved(params)
        spacing = params.dx
        layout = layouts.rings(params.n_rings, spacing, boundary_rows=params.boundary_rows)
        rho0 = self.start_density(params)
        vx = -params.omega * layout.y
        vy = params.omega * layout.x
        p = particles.from_layout(layout, rho0, vx, vy)
        reach = (params.n_rings + params.boundary_rows + 1) * spacing
        limits = self.limits(params, p, rho0, reach)
        # bins centred on the rings: edges half-way between rings
        edges = diagnostics.ring_bin_edges(params.n_rings, spacing)
        frame = diagnostics.Frame(centre=(0.0, 0.0), rotation_rate=params.omega, profile_edges=edges,
                                  rotation_error_excludes=(CENTRE_PARTICLE,))
        # boundary_rows = 0: a free disc (no wall; every force is internal)
        walls = [Wall(p.boundary, params.boundary_kind, params.omega)] if params.boundary_rows else []
        return Setup(p, walls, self.physics(params), limits, frame,
                     extra_config={"ring_spacing": spacing})


@dataclass
class RotationResult:
    """What a rigid-rotation (or spin-down) run produced, as plain data.

    ``max_relative_error``/``..._r``: eq. 23 at the end time (``None`` if the
    run stopped early); ``last_*``: at the last output row written.
    Series: ``t``, ``angular_momentum``, ``kinetic_energy`` per output row;
    ``max_re`` (and its radius ``max_re_r``) per snapshot time ``snapshot_t``;
    ``profile_r``/``profile_v_theta``: bin-mean ``v_theta`` at the last
    snapshot (``profile_t``). RE excludes the particle that starts at the
    centre (see :func:`relative_error`).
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

    @property
    def ok(self) -> bool:
        return self.status == "ok"

    def as_dict(self) -> dict:
        """JSON-able dict (for the reproduce driver's result.json)."""
        return dataclasses.asdict(self)


#: Index of the particle that starts at the disc centre in a rings layout.
CENTRE_PARTICLE = 0


def relative_error(x: np.ndarray, y: np.ndarray, vx: np.ndarray, vy: np.ndarray, fluid: np.ndarray,
                   *, omega: float = 1.0) -> tuple[np.ndarray, np.ndarray]:
    """Eq. 23 per particle, ``RE = sqrt(v_r^2 + (v_theta - Omega r)^2) / (Omega r)``,
    and the radii; ``nan`` for boundary particles and for the particle that
    started at the centre (index :data:`CENTRE_PARTICLE`): the paper excludes
    the centre, and once that particle drifts a little its ``Omega r`` is
    tiny, so any velocity error there would read as a huge RE (we saw
    RE = 5 at r = 4e-5 after half a second). Excluding it by identity, not by
    a radius threshold, keeps every other particle."""
    fluid = np.asarray(fluid, dtype=bool).copy()
    fluid[CENTRE_PARTICLE] = False
    r = np.hypot(x, y)
    with np.errstate(invalid="ignore", divide="ignore"):
        v_r = (x * vx + y * vy) / r
        v_theta = (x * vy - y * vx) / r
        re = np.sqrt(v_r**2 + (v_theta - omega * r) ** 2) / np.abs(omega * r)
    re = np.where(fluid & (r > 0), re, np.nan)
    return re, r


def _finite_or_none(value: float | None) -> float | None:
    if value is None:
        return None
    value = float(value)
    return value if math.isfinite(value) else None


def read_run(out_dir: str | Path, scene_name: str, params, run_result, *,
             relative_errors: bool = True) -> RotationResult:
    """Collect a finished run's numbers from its output files (timeseries.csv,
    snapshots.npz) and the solver's result; ``relative_errors=False`` skips
    eq. 23 (meaningless for the spin-down)."""
    import csv

    path = Path(out_dir)
    with open(path / "timeseries.csv", newline="") as handle:
        rows = list(csv.DictReader(handle))

    def column(name: str) -> list[float]:
        return [float(row[name]) if row.get(name, "") not in ("", None) else math.nan for row in rows]

    t = column("t")
    profile_t, profile_r, profile_v = None, [], []
    snapshot_t: list[float] = []
    max_re: list[float] = []
    max_re_r: list[float] = []
    snapshots = path / "snapshots.npz"
    if snapshots.exists():
        with np.load(snapshots) as data:
            if len(data["t"]):
                snapshot_t = [float(v) for v in data["t"]]
                fluid = ~data["is_boundary"]
                for k in range(len(snapshot_t) if relative_errors else 0):
                    re, r = relative_error(data["x"][k], data["y"][k], data["vx"][k], data["vy"][k],
                                           fluid, omega=getattr(params, "omega", 1.0))
                    where = int(np.nanargmax(re)) if np.any(np.isfinite(re)) else -1
                    max_re.append(float(re[where]) if where >= 0 else math.nan)
                    max_re_r.append(float(r[where]) if where >= 0 else math.nan)
            if "profile_v_theta" in data and len(data["t"]):
                profile_t = float(data["t"][-1])
                profile_r = [float(v) for v in data["profile_r"]]
                profile_v = [float(v) for v in data["profile_v_theta"][-1]]
    reached_end = (relative_errors and run_result.blow_up is None and bool(snapshot_t)
                   and abs(snapshot_t[-1] - params.end_time) <= 1e-9 * max(1.0, params.end_time))
    n_particles = 0
    config_path = path / "config.json"
    if config_path.exists():
        import json

        n_particles = int(json.loads(config_path.read_text()).get("n_particles", 0))
    return RotationResult(
        scene=scene_name,
        model=params.viscous_term,
        eos=params.eos,
        delta_rho=params.delta_rho,
        n_rings=params.n_rings,
        boundary_kind=getattr(params, "boundary_kind", "fixed"),
        nu=params.viscosity,
        status="ok" if run_result.blow_up is None else "blow-up",
        blow_up=None if run_result.blow_up is None else str(run_result.blow_up),
        t_end=params.end_time,
        t_reached=run_result.t,
        steps=run_result.steps,
        wall_seconds=run_result.wall_seconds,
        n_particles=n_particles,
        max_relative_error=_finite_or_none(max_re[-1]) if reached_end else None,
        max_relative_error_r=_finite_or_none(max_re_r[-1]) if reached_end else None,
        last_max_relative_error=_finite_or_none(max_re[-1]) if max_re else None,
        last_max_relative_error_r=_finite_or_none(max_re_r[-1]) if max_re_r else None,
        t=t,
        angular_momentum=column("angular_momentum"),
        kinetic_energy=column("kinetic_energy"),
        snapshot_t=snapshot_t,
        max_re=max_re,
        max_re_r=max_re_r,
        profile_t=profile_t,
        profile_r=profile_r,
        profile_v_theta=profile_v,
        out_dir=str(path),
    )


@dataclass(frozen=True)
class _StoredRun:
    """The part of a solver RunResult that read_run needs, rebuilt from status.json."""

    blow_up: str | None
    t: float
    steps: int
    wall_seconds: float


def stored_params(out_dir: str | Path, params_type: type):
    """The ``params_type`` instance recorded in ``out_dir/config.json``."""
    import json

    config = json.loads((Path(out_dir) / "config.json").read_text())
    names = {f.name for f in dataclasses.fields(params_type)}
    return params_type(**{k: v for k, v in config.items() if k in names})


def stored_run(out_dir: str | Path) -> _StoredRun:
    """How a finished run ended, from ``out_dir/status.json``."""
    import json

    status = json.loads((Path(out_dir) / "status.json").read_text())
    return _StoredRun(None if status["status"] == "ok" else status["reason"], float(status["t"]),
                      int(status["steps"]), float(status["wall_seconds"]))


def load(out_dir: str | Path) -> RotationResult:
    """The :class:`RotationResult` of a run already written to ``out_dir``
    (so a driver can skip re-running it). Raises ``FileNotFoundError`` if the
    run did not finish (no status.json)."""
    params = stored_params(out_dir, Params)
    return read_run(out_dir, RigidRotation.name, params, stored_run(out_dir))


def run(params: Params = Params(), out_dir: str | Path = "runs/rigid-rotation", *,
        progress: bool = False) -> RotationResult:
    """Run the rigid-rotation scene into ``out_dir`` and return its numbers;
    also writes ``rotation.png`` (v_theta(r) at the end, L(t), K(t)).
    A blow-up is reported in the result (``status``, ``blow_up``), not raised."""
    RigidRotation().validate(params)  # before resolving dx, so a bad --dx is reported
    params = resolved(params)
    run_result = run_scene(RigidRotation(), params, out_dir, progress=progress)
    result = read_run(out_dir, RigidRotation.name, params, run_result)
    plot_runs([result], Path(out_dir) / "rotation.png", omega=params.omega)
    return result


def plot_runs(results: Sequence[RotationResult], path: str | Path, *, omega: float = 1.0,
              exact_profile=None, title: str = "") -> Path:
    """Three panels: ``v_theta(r)`` at the last snapshot (with ``Omega r``, or
    ``exact_profile(r)`` if given), and the relative change of the fluid's
    angular momentum and kinetic energy against time (start values in the
    legend, rigid rotation's continuum values in the titles: the discrete
    disc's L(0) is ``(1 + 1/nr)^2``-like above the continuum's)."""
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    path = Path(path)
    path.parent.mkdir(parents=True, exist_ok=True)
    fig, axes = plt.subplots(1, 3, figsize=(15, 4.2))
    r_max = 0.0
    for res in results:
        label = f"{paper.PAPER_NAMES.get(res.model, res.model)} nr={res.n_rings} {paper.BOUNDARY_NAMES.get(res.boundary_kind, res.boundary_kind)}"
        if res.status != "ok":
            label += " (blow-up)"
        if res.profile_r:
            axes[0].plot(res.profile_r, res.profile_v_theta, ".-", ms=3, label=label)
            r_max = max(r_max, max(res.profile_r))
        if res.angular_momentum and res.angular_momentum[0] != 0:
            l0 = res.angular_momentum[0]
            axes[1].plot(res.t, np.asarray(res.angular_momentum) / l0 - 1.0, "-",
                         label=f"{label}, L(0) = {l0:.4g}")
        if res.kinetic_energy and res.kinetic_energy[0] != 0:
            k0 = res.kinetic_energy[0]
            axes[2].plot(res.t, np.asarray(res.kinetic_energy) / k0 - 1.0, "-",
                         label=f"{label}, K(0) = {k0:.4g}")
    rr = np.linspace(0.0, max(r_max, 1e-9), 200)
    if exact_profile is not None:
        axes[0].plot(rr, exact_profile(rr), "k--", label="exact")
    else:
        axes[0].plot(rr, omega * rr, "k--", label="Omega r")
    continuum = (f" (continuum, rho = 1: {paper.RIGID_ROTATION_CONTINUUM['angular_momentum'] * omega:.4g})"
                 if exact_profile is None else "")
    continuum_k = (f" (continuum, rho = 1: {paper.RIGID_ROTATION_CONTINUUM['kinetic_energy'] * omega**2:.4g})"
                   if exact_profile is None else "")
    axes[0].set(xlabel="r", ylabel="v_theta (bin mean)", title=title or "v_theta at the last snapshot")
    axes[1].set(xlabel="t", ylabel="L(t) / L(0) - 1", title="angular momentum of the fluid" + continuum)
    axes[2].set(xlabel="t", ylabel="K(t) / K(0) - 1", title="kinetic energy of the fluid" + continuum_k)
    for axis in axes:
        axis.legend(fontsize=7)
    fig.tight_layout()
    fig.savefig(path, dpi=110)
    plt.close(fig)
    return path


def angular_momentum_drift(result: RotationResult) -> float:
    """``max_t |L(t) - L(t0)| / |L(t0)|`` over the output rows written."""
    values = np.asarray(result.angular_momentum, dtype=float)
    if values.size == 0 or values[0] == 0:
        return math.nan
    return float(np.nanmax(np.abs(values - values[0])) / abs(values[0]))


def paper_cells(table: str) -> list[tuple[str, int, str]]:
    """The (model, nr, boundary) cells of the paper's ``table`` (``II``, ``III``,
    ``IV``), in its row order; a lost boundary label reads as ``fixed`` (the
    text's convention), duplicates dropped."""
    _checks.choice("table", table, tuple(EOS_SETTINGS))
    cells: list[tuple[str, int, str]] = []
    for row in paper.RIGID_ROTATION_TABLES[table].rows:
        cell = (row.model, row.n_rings, row.boundary or "fixed")
        if cell not in cells:
            cells.append(cell)
    return cells


def run_table(
    table: str,
    out_dir: str | Path,
    *,
    cells: Sequence[tuple[str, int, str]] | None = None,
    progress: bool = False,
    **overrides,
) -> list[RotationResult]:
    """Run the rigid-rotation cells of the paper's ``table`` (default: all its
    cells, see :func:`paper_cells`) with that table's EOS setting, each into
    ``out_dir/<model>-nr<nr>-<boundary>``; ``overrides`` set other
    :class:`Params` fields (e.g. ``end_time``, ``viscosity``)."""
    eos_key, delta_rho = EOS_SETTINGS[_checks.choice("table", table, tuple(EOS_SETTINGS))]
    results = []
    for model, n_rings, boundary in (cells if cells is not None else paper_cells(table)):
        params = Params(viscous_term=model, eos=eos_key, delta_rho=delta_rho, n_rings=n_rings,
                        boundary_kind=boundary, **overrides)
        results.append(run(params, Path(out_dir) / f"{model}-nr{n_rings}-{boundary}", progress=progress))
    return results


def table_markdown(table: str, results: Sequence[RotationResult]) -> str:
    """Our max RE and its radius beside the paper's, one row per run, plus a
    sentence on agreement; blow-ups are listed with their reason."""
    _checks.choice("table", table, tuple(EOS_SETTINGS))
    rows = []
    pairs = []
    for res in results:
        printed = paper.rigid_rotation_paper_rows(table, res.model, res.n_rings, res.boundary_kind)
        exact_label = tuple(row for row in printed if row.boundary == res.boundary_kind)
        if len(printed) > 1 and len(exact_label) == 1:
            printed = exact_label  # a row printed with this label beats one whose label was lost
        paper_re = printed[0].max_relative_error if len(printed) == 1 else None
        paper_r = printed[0].radius_of_max if len(printed) == 1 else None
        rows.append({
            "model": paper.PAPER_NAMES[res.model], "nr": res.n_rings,
            "bc": paper.BOUNDARY_NAMES[res.boundary_kind], "nu": res.nu,
            "status": "ok" if res.ok else f"blow-up at t = {report.format_number(res.t_reached)}",
            "re": res.max_relative_error, "re_paper": paper_re,
            "r": res.max_relative_error_r, "r_paper": paper_r,
            "l_drift": angular_momentum_drift(res),
        })
        pairs.append((res.max_relative_error, paper_re))
    columns = [
        report.Column("term", "model"), report.Column("nr", "nr"), report.Column("bc", "bc"),
        report.Column("nu", "nu"), report.Column("run", "status"),
        report.Column("max RE (ours)", "re"), report.Column("max RE (paper)", "re_paper"),
        report.Column("r(max RE) (ours)", "r"), report.Column("r(max RE) (paper)", "r_paper"),
        report.Column("max rel. change of L", "l_drift"),
    ]
    setting = EOS_SETTINGS[table]
    text = report.markdown_table(columns, rows)
    text += "\n" + report.ratio_range_sentence(
        f"Table {table} analogue ({setting[0]}, delta_rho = {setting[1]:g}, t = 4 pi)", pairs)
    blown = [res for res in results if not res.ok]
    if blown:
        text += " Runs that stopped early: " + "; ".join(
            f"{paper.PAPER_NAMES[r.model]} nr={r.n_rings} {paper.BOUNDARY_NAMES[r.boundary_kind]}: {r.blow_up}"
            for r in blown) + "."
    return text + "\n"


# --------------------------------------------------------------------------
# command line
# --------------------------------------------------------------------------


def _main(argv: Sequence[str] | None = None) -> int:
    parser = argparse.ArgumentParser(prog="python -m sphref.scenes.rigid_rotation",
                                     description="Rigid-rotation initial-force table (Table I analogue).")
    parser.add_argument("--table", action="store_true", help="print the Table I analogue and hypotheses")
    parser.add_argument("--paper-table", choices=tuple(EOS_SETTINGS), default=None,
                        help="run this paper table's cells (Tables II-IV) and print ours beside the paper's")
    parser.add_argument("--n-rings", type=int, nargs="+", default=None,
                        help="with --paper-table: only the cells with these nr")
    parser.add_argument("--viscosity", type=float, default=DEFAULT_NU, help="kinematic viscosity nu")
    parser.add_argument("--out", type=Path, default=None, help="write figures / runs here")
    args = parser.parse_args(argv)
    if not args.table and args.paper_table is None:
        parser.print_help()
        return 0
    if args.table:
        rows = initial_force_table(out_dir=args.out)
        print(initial_force_markdown(rows, initial_force_hypotheses()))
    if args.paper_table is not None:
        out = args.out or Path("runs/rigid-rotation")
        cells = [c for c in paper_cells(args.paper_table) if args.n_rings is None or c[1] in args.n_rings]
        results = run_table(args.paper_table, out, cells=cells, viscosity=args.viscosity, progress=True)
        plot_runs(results, out / f"table_{args.paper_table}.png")
        print(table_markdown(args.paper_table, results))
    return 0


if __name__ == "__main__":
    raise SystemExit(_main())
