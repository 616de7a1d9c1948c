"""Small systems shared by the solver tests (a few hundred particles)."""

from __future__ import annotations

from pathlib import Path

import numpy as np

from sphref import boundaries, eos, layouts, particles, solver, viscosity

#: `sphref run lamb-oseen` options of a run of a fraction of a second: the
#: 841-particle square (21^2 fluid), two output rows after the start
SMALL_LAMB_OSEEN_ARGS = [
    "--domain",
    "square",
    "--domain-size",
    "4.8",
    "--dx",
    "0.2",
    "--end-time",
    "0.2",
    "--output-interval",
    "0.1",
    "--snapshot-interval",
    "0.1",
    "--no-progress",
]


def jittered_cloud(n_side: int = 12, dx: float = 0.1, jitter: float = 0.25, seed: int = 1):
    """A lattice with random displacements up to ``jitter*dx``: no symmetry to hide errors."""
    rng = np.random.default_rng(seed)
    layout = layouts.square(n_side * dx - (n_side % 2) * dx, dx, boundary_rows=4)
    x = layout.x + jitter * dx * rng.uniform(-1, 1, layout.x.size)
    y = layout.y + jitter * dx * rng.uniform(-1, 1, layout.x.size)
    return layout, x, y, rng


def vortex_state(layout, *, omega: float = 1.0, rho0: float = 1.02):
    """Particles on ``layout`` in a smooth swirl ``v = omega exp(-r^2) (-y, x)``, walls at rest."""
    r2 = layout.x**2 + layout.y**2
    swirl = omega * np.exp(-r2)
    vx = np.where(layout.is_boundary, 0.0, -swirl * layout.y)
    vy = np.where(layout.is_boundary, 0.0, swirl * layout.x)
    return particles.from_layout(layout, rho0, vx, vy)


def physics(dx: float, *, model: str = "morris", c: float = 5.0, nu: float = 0.1, key: str = "tait"):
    h = 1.33 * dx
    return solver.Physics(h, eos.make(key, c), viscosity.make(model, nu))


def small_vortex_simulation(*, dx: float = 0.2, size: float = 3.2, model: str = "morris", **kwargs):
    layout = layouts.square(size, dx)
    p = vortex_state(layout)
    return solver.Simulation(p, physics(dx, model=model), walls=[boundaries.Wall(p.boundary)], **kwargs)


def snapshot_arrays(run_dir: Path) -> dict[str, np.ndarray]:
    """A run's snapshots as the arrays of the old single ``snapshots.npz``
    (``t``, ``x`` ... ``rho`` per snapshot, ``mass``, ``is_boundary``, profiles)."""
    from sphref.output import load_snapshots

    snaps = load_snapshots(run_dir)
    assert snaps is not None, f"{run_dir} holds no snapshots"
    return snaps.arrays()


def output_bytes(run_dir: Path, name: str) -> dict[str, bytes]:
    """The bytes of a run's file ``name``, or of every file under the folder ``name``, by path."""
    target = run_dir / name
    if target.is_dir():
        return {
            p.relative_to(run_dir).as_posix(): p.read_bytes()
            for p in sorted(target.rglob("*"))
            if p.is_file()
        }
    return {name: target.read_bytes()}
