"""Run writer: everything a run leaves in its output directory.

- ``config.json``: every resolved parameter, ``n_particles``, ``n_fluid``,
  package version (written before the first step);
- ``timeseries.csv``: one row per output time (flushed at once, so a run
  that blows up keeps every row already written);
- ``snapshots.npz``: particle fields and the radial ``v_theta`` profile at
  each snapshot time (rewritten atomically at each snapshot);
- ``max_speed.png``: maximum fluid speed against time, with the scene's
  exact curve when it has one (written at the end, also after a blow-up);
- ``status.json``: how the run ended (``ok`` or the blow-up reason), steps,
  wall time, time split.

Cost: O(N) per output time; the snapshot file is rewritten whole each time
(fine for tens of snapshots).
"""
from __future__ import annotations

import csv
import json
import math
import os
from pathlib import Path
from typing import Callable

import numpy as np

from . import __version__, diagnostics

#: Leading columns of timeseries.csv, in order.
TIMESERIES_COLUMNS = (
    "t", "max_speed", "kinetic_energy", "momentum_x", "momentum_y", "angular_momentum",
    "rho_min", "rho_max", "dt", "dt_criterion", "step", "max_speed_x", "max_speed_y",
    "max_speed_r", "neighbour_builds",
)


class RunWriter:
    """Writes one run's outputs into ``out_dir`` (created if missing)."""

    def __init__(
        self,
        out_dir: str | os.PathLike,
        config: dict,
        frame: diagnostics.Frame,
        *,
        snapshot_times: np.ndarray | list[float] = (),
        exact_max_speed: Callable[[np.ndarray], np.ndarray] | None = None,
        label: str = "",
    ) -> None:
        self.out_dir = Path(out_dir)
        self.out_dir.mkdir(parents=True, exist_ok=True)
        self.frame = frame
        self.exact_max_speed = exact_max_speed
        self.label = label
        self.snapshot_times = sorted(float(t) for t in snapshot_times)
        self.rows: list[dict] = []
        self._snapshots: dict[str, list] = {}
        config = dict(config)
        config.setdefault("package_version", __version__)
        with open(self.out_dir / "config.json", "w") as f:
            json.dump(config, f, indent=2, sort_keys=True, default=_jsonable)
            f.write("\n")
        self._columns: list[str] | None = None
        self._csv_file = open(self.out_dir / "timeseries.csv", "w", newline="")
        self._csv = csv.writer(self._csv_file)

    def on_output(self, sim) -> None:
        """Record diagnostics (and a snapshot when due) for the state of ``sim``."""
        p = sim.particles
        row = diagnostics.summary(p, self.frame)
        dt, criterion = sim.next_dt()
        row.update(t=sim.t, dt=dt, dt_criterion=criterion, step=sim.step_count,
                   neighbour_builds=sim.neighbours.n_builds)
        if self.exact_max_speed is not None:
            row["exact_max_speed"] = float(self.exact_max_speed(np.asarray(sim.t)))
            row["max_speed_relative_error"] = row["max_speed"] / row["exact_max_speed"] - 1.0
        if self._columns is None:
            rest = sorted(k for k in row if k not in TIMESERIES_COLUMNS)
            self._columns = list(TIMESERIES_COLUMNS) + rest
            self._csv.writerow(self._columns)
        self._csv.writerow([_format(row.get(c, "")) for c in self._columns])
        self._csv_file.flush()
        self.rows.append(row)
        if any(abs(sim.t - ts) <= 1e-9 * max(1.0, abs(ts)) for ts in self.snapshot_times):
            self._snapshot(sim)

    def _snapshot(self, sim) -> None:
        p = sim.particles
        snap = self._snapshots
        for name in ("x", "y", "vx", "vy", "rho"):
            snap.setdefault(name, []).append(getattr(p, name).copy())
        snap.setdefault("t", []).append(sim.t)
        if self.frame.profile_edges is not None:
            r, v_theta, count = diagnostics.radial_profile(p, self.frame)
            snap.setdefault("profile_v_theta", []).append(v_theta)
            snap.setdefault("profile_count", []).append(count)
            snap["profile_r"] = [r]
        arrays = {k: np.asarray(v) for k, v in snap.items()}
        arrays["profile_r"] = arrays.get("profile_r", np.zeros((1, 0)))[0]
        arrays["is_boundary"] = p.is_boundary
        arrays["mass"] = p.mass
        tmp = self.out_dir / "snapshots.tmp.npz"
        np.savez(tmp, **arrays)
        os.replace(tmp, self.out_dir / "snapshots.npz")

    def finish(self, result) -> None:
        """Close the time series, write status.json and max_speed.png."""
        self._csv_file.close()
        status = {
            "status": "ok" if result.blow_up is None else "blow-up",
            "reason": None if result.blow_up is None else str(result.blow_up),
            "t": result.t,
            "steps": result.steps,
            "wall_seconds": result.wall_seconds,
            "timers_seconds": result.timers,
            "neighbour_builds": result.neighbour_builds,
        }
        with open(self.out_dir / "status.json", "w") as f:
            json.dump(status, f, indent=2, default=_jsonable)
            f.write("\n")
        self.plot_max_speed()

    def plot_max_speed(self) -> None:
        """``max_speed.png``: SPH maximum fluid speed and the exact curve."""
        import matplotlib

        matplotlib.use("Agg")
        import matplotlib.pyplot as plt

        fig, ax = plt.subplots(figsize=(6, 4))
        t = np.array([r["t"] for r in self.rows])
        if t.size:
            ax.plot(t, [r["max_speed"] for r in self.rows], "o", ms=3, label="SPH (fluid particles)")
            if self.exact_max_speed is not None:
                tt = np.linspace(0.0, max(float(t.max()), 1e-9), 400)
                ax.plot(tt, self.exact_max_speed(tt), "-", label="exact")
        ax.set_xlabel("t [s]")
        ax.set_ylabel("max speed [m/s]")
        ax.set_title(self.label)
        if t.size:
            ax.legend()
        fig.tight_layout()
        fig.savefig(self.out_dir / "max_speed.png", dpi=120)
        plt.close(fig)


def _format(value) -> str:
    if isinstance(value, float):
        return repr(value) if math.isfinite(value) else str(value)
    return str(value)


def _jsonable(value):
    if isinstance(value, (np.floating, np.integer)):
        return value.item()
    if isinstance(value, np.ndarray):
        return value.tolist()
    if isinstance(value, tuple):
        return list(value)
    return str(value)
