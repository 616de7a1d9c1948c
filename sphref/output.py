"""Run directories: the writer of everything a run leaves there, and its one reader.

- ``config.json``: every resolved parameter, ``n_particles``, ``n_fluid``,
  package version (written before the first step);
- ``timeseries.csv``: one row per output time (flushed at once, so a run
  that blows up keeps every row already written); for a scene with an exact
  velocity field, its relative L2 / Linf field error and the first row's
  values of both (``_t0``, repeated in every row);
- ``snapshots.npz``: particle fields and the radial ``v_theta`` profile at
  each snapshot time (rewritten atomically at each snapshot);
- ``max_speed.png``: maximum fluid speed against time, with the scene's
  exact curve when it has one (written at the end, also after a blow-up);
- ``status.json``: how the run ended (``ok`` or the blow-up reason), steps,
  wall time, time split.

:class:`RunWriter` writes these files during a run; :class:`RunRecord`
reads a finished run back (config, status, the time series as arrays, the
snapshots on demand) for every study module.

Cost: O(N) per output time; the snapshot file is rewritten whole each time
(fine for tens of snapshots). Reading is O(file size).
"""

from __future__ import annotations

import csv
import io
import json
import math
import os
from dataclasses import dataclass
from pathlib import Path
from typing import TYPE_CHECKING, Any, Callable, Sequence, TypeVar

import numpy as np
from numpy.typing import NDArray

from . import __version__, diagnostics
from ._types import BoolArray, FloatArray
from .particles import Particles

if TYPE_CHECKING:  # typing only: the solver does not import this module, nor this module the solver
    from _typeshed import DataclassInstance

    from .solver import RunResult, Simulation

#: a parameters dataclass (:meth:`RunRecord.params`)
_P = TypeVar("_P", bound="DataclassInstance")

#: Leading columns of timeseries.csv, in order.
TIMESERIES_COLUMNS = (
    "t",
    "max_speed",
    "kinetic_energy",
    "momentum_x",
    "momentum_y",
    "angular_momentum",
    "rho_min",
    "rho_max",
    "dt",
    "dt_criterion",
    "step",
    "max_speed_x",
    "max_speed_y",
    "max_speed_r",
    "neighbour_builds",
)


#: Every file and folder a run writes into its directory (a new run removes
#: these first, so no file of an earlier run stays beside the new ones).
RUN_FILES = (
    "status.json",
    "config.json",
    "timeseries.csv",
    "snapshots.npz",
    "snapshots.tmp.npz",
    "max_speed.png",
    "checkpoint.npz",
    "checkpoint.tmp.npz",
    "status.json.partial",
    "paraview",
)

#: ``status.json``'s ``status`` values: while the run goes, and how it ended.
STATUSES = ("running", "ok", "blew-up", "interrupted", "error")

#: the statuses of a whole result (a blow-up is a result: the same inputs blow up again)
WHOLE_STATUSES = ("ok", "blew-up")


#: ``config.json`` keys renamed since runs were written: old name -> new name
#: (the kinematic viscosity ``viscosity`` became ``nu``, the one name of the
#: code). :func:`current_config` reads an old run's keys under their new
#: names, so that runs written before a rename still load
#: (:meth:`RunRecord.load`), are reused by the study and the sweeps, and resume.
RENAMED_CONFIG_KEYS: dict[str, str] = {"viscosity": "nu"}


def current_config(config: dict[str, Any]) -> dict[str, Any]:
    """``config`` (a run's ``config.json``, or a checkpoint's copy of it) with
    each old key of :data:`RENAMED_CONFIG_KEYS` under its new name (if both
    are there, the new one's value stays)."""
    current = dict(config)
    for old, new in RENAMED_CONFIG_KEYS.items():
        if old in current:
            value = current.pop(old)
            current.setdefault(new, value)
    return current


def remove_run_files(out_dir: str | os.PathLike[str]) -> None:
    """Remove the files of :data:`RUN_FILES` from ``out_dir`` (other files stay)."""
    import shutil

    path = Path(out_dir)
    for name in RUN_FILES:
        target = path / name
        if target.is_dir() and not target.is_symlink():
            shutil.rmtree(target)
        elif target.exists() or target.is_symlink():
            target.unlink()


def write_status(out_dir: str | os.PathLike[str], status: dict[str, Any]) -> None:
    """Write ``status.json`` atomically (write, then rename)."""
    path = Path(out_dir)
    partial = path / "status.json.partial"
    with open(partial, "w") as f:
        json.dump(status, f, indent=2, default=_jsonable)
        f.write("\n")
    os.replace(partial, path / "status.json")


class RunWriter:
    """Writes one run's outputs into ``out_dir`` (created if missing).

    A new run first removes the files of an earlier run (:data:`RUN_FILES`)
    and writes ``status.json`` saying ``running``; :meth:`finish` rewrites it
    with how the run ended. ``resume``: the writer state of a checkpoint
    (:meth:`state`); the directory's files are then continued, not removed.
    ``row_times``: the output times that get a timeseries row (default every
    output time; the run also stops at the snapshot times).
    """

    def __init__(
        self,
        out_dir: str | os.PathLike[str],
        config: dict[str, Any],
        frame: diagnostics.Frame,
        *,
        snapshot_times: Sequence[float] | FloatArray = (),
        exact_max_speed: Callable[[FloatArray], FloatArray] | None = None,
        label: str = "",
        row_times: Sequence[float] | FloatArray | None = None,
        resume: dict[str, Any] | None = None,
    ) -> None:
        self.out_dir = Path(out_dir)
        self.out_dir.mkdir(parents=True, exist_ok=True)
        self.frame = frame
        self.exact_max_speed = exact_max_speed
        self.label = label
        self.snapshot_times = sorted(float(t) for t in snapshot_times)
        self.row_times = None if row_times is None else sorted(float(t) for t in row_times)
        self.rows: list[dict[str, Any]] = []
        self._snapshots: dict[str, list[Any]] = {}
        self._columns: list[str] | None = None
        config = dict(config)
        config.setdefault("package_version", __version__)
        self.config = json.loads(json.dumps(config, default=_jsonable))
        if resume is None:
            remove_run_files(self.out_dir)
            write_status(self.out_dir, {"status": "running"})
            with open(self.out_dir / "config.json", "w") as f:
                json.dump(config, f, indent=2, sort_keys=True, default=_jsonable)
                f.write("\n")
            self._csv_file = open(self.out_dir / "timeseries.csv", "w", newline="")
        else:
            write_status(self.out_dir, {"status": "running", "resumed_at_t": resume["t"]})
            self.rows = list(resume["rows"])
            self._columns = resume["columns"]
            self._snapshots = {k: list(v) for k, v in resume["snapshots"].items()}
            self._csv_file = open(self.out_dir / "timeseries.csv", "w", newline="")
            self._csv_file.write(resume["csv_text"])
            self._csv_file.flush()
        self._csv = csv.writer(self._csv_file)
        self._csv_text: list[str] = [] if resume is None else [resume["csv_text"]]

    def state(self, t: float) -> dict[str, Any]:
        """What a checkpoint at time ``t`` keeps of this writer (rows, the
        time series' text, the snapshots so far)."""
        return {
            "t": t,
            "rows": list(self.rows),
            "columns": self._columns,
            "snapshots": {k: list(v) for k, v in self._snapshots.items()},
            "csv_text": "".join(self._csv_text),
        }

    def _is_row_time(self, t: float) -> bool:
        if self.row_times is None:
            return True
        return any(abs(t - tr) <= 1e-9 * max(1.0, abs(tr)) for tr in self.row_times)

    def on_output(self, sim: Simulation) -> None:
        """Record diagnostics (and a snapshot when due) for the state of ``sim``."""
        if self._is_row_time(sim.t):
            self._row(sim)
        if any(abs(sim.t - ts) <= 1e-9 * max(1.0, abs(ts)) for ts in self.snapshot_times):
            self._snapshot(sim)

    def _row(self, sim: Simulation) -> None:
        p = sim.particles
        row: dict[str, Any] = diagnostics.summary(p, self.frame)
        dt, criterion = sim.next_dt()
        row.update(
            t=sim.t,
            dt=dt,
            dt_criterion=criterion,
            step=sim.step_count,
            neighbour_builds=sim.neighbours.n_builds,
        )
        if self.exact_max_speed is not None:
            exact = float(self.exact_max_speed(np.asarray(sim.t)))
            row["exact_max_speed"] = exact
            # undefined (nan) where the exact speed is 0 or not finite
            row["max_speed_relative_error"] = (
                row["max_speed"] / exact - 1.0 if exact != 0 and math.isfinite(exact) else math.nan
            )
        if self.frame.exact_velocity is not None:
            self._add_velocity_error(row, sim)
        if self._columns is None:
            rest = sorted(k for k in row if k not in TIMESERIES_COLUMNS)
            self._columns = list(TIMESERIES_COLUMNS) + rest
            self._write_csv_row(self._columns)
        self._write_csv_row([_format(row.get(c, "")) for c in self._columns])
        self.rows.append(
            {k: _jsonable(v) if not isinstance(v, (int, float, str)) else v for k, v in row.items()}
        )

    def _add_velocity_error(self, row: dict[str, Any], sim: Simulation) -> None:
        """The field-error columns (:func:`sphref.diagnostics.velocity_error`)
        at this row, and the same errors of the run's first row (its start
        time: the sampling of the initial field) as the ``_t0`` columns,
        the same value in every row."""
        l2, linf = diagnostics.velocity_error(sim.particles, self.frame, sim.t)
        row["velocity_error_l2"] = l2
        row["velocity_error_linf"] = linf
        first = self.rows[0] if self.rows else row
        for name in diagnostics.VELOCITY_ERROR_COLUMNS:
            row[name + "_t0"] = first[name]

    def _write_csv_row(self, cells: list[str]) -> None:
        buffer = io.StringIO()
        csv.writer(buffer).writerow(cells)
        text = buffer.getvalue()
        self._csv_text.append(text)
        self._csv_file.write(text)
        self._csv_file.flush()

    def _snapshot(self, sim: Simulation) -> None:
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
        save_npz_atomically(self.out_dir / "snapshots.npz", arrays)

    def finish(self, result: RunResult, *, status: str | None = None, reason: str | None = None) -> None:
        """Close the time series, write max_speed.png, then status.json
        (last, so that a ``status`` other than ``running`` means every file is
        written): ``ok`` or ``blew-up`` from ``result`` unless ``status``
        (``interrupted``, ``error``) is given, with its ``reason``."""
        self._csv_file.close()
        if status is None:
            status = "ok" if result.blow_up is None else "blew-up"
            reason = None if result.blow_up is None else str(result.blow_up)
        self.plot_max_speed()
        write_status(
            self.out_dir,
            {
                "status": status,
                "reason": reason,
                # the blow-up as data, for readers that must not parse the reason
                "blow_up": None
                if result.blow_up is None
                else {"t": result.blow_up.t, "step": result.blow_up.step, "kind": result.blow_up.kind},
                "t": result.t,
                "steps": result.steps,
                "wall_seconds": result.wall_seconds,
                "timers_seconds": result.timers,
                "neighbour_builds": result.neighbour_builds,
            },
        )

    def close(self) -> None:
        """Close the time series file (after an error, before :meth:`finish`)."""
        self._csv_file.close()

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


def save_npz_atomically(path: str | os.PathLike[str], arrays: dict[str, NDArray[Any]]) -> None:
    """Write ``arrays`` as an ``.npz`` (readable by ``numpy.load``) whose bytes
    depend only on the arrays: every member has the same fixed time stamp
    (``numpy.savez`` stamps the current time), keys in sorted order; written
    to a temporary file, then renamed over ``path``."""
    import zipfile

    target = Path(path)
    partial = target.with_name(target.stem + ".tmp.npz")
    with zipfile.ZipFile(partial, "w", compression=zipfile.ZIP_STORED, allowZip64=True) as archive:
        for name in sorted(arrays):
            info = zipfile.ZipInfo(name + ".npy", date_time=_NPZ_TIME_STAMP)
            with archive.open(info, "w", force_zip64=True) as member:
                np.lib.format.write_array(member, np.asanyarray(arrays[name]), allow_pickle=False)
    os.replace(partial, target)


#: the time stamp of every member of the npz files written here (the earliest a zip allows)
_NPZ_TIME_STAMP = (1980, 1, 1, 0, 0, 0)


class RunNotFinished(FileNotFoundError):
    """A run directory without ``status.json``: missing, still running or interrupted."""


@dataclass(frozen=True)
class Snapshots:
    """``snapshots.npz`` as arrays: ``t`` (one per snapshot), ``fields`` (``x``,
    ``y``, ``vx``, ``vy``, ``rho``, each ``(snapshots, N)``), ``mass`` and
    ``is_boundary`` (``N``), and the radial ``v_theta`` profile if the run
    wrote one (``profile_r``; ``profile_v_theta`` per snapshot)."""

    t: FloatArray
    fields: dict[str, FloatArray]
    mass: FloatArray
    is_boundary: BoolArray
    profile_r: FloatArray
    profile_v_theta: FloatArray

    def __len__(self) -> int:
        return int(self.t.size)

    def particles(self, k: int) -> Particles:
        """The particle state of snapshot ``k`` (``-1``: the last)."""
        f = self.fields
        return Particles(
            f["x"][k], f["y"][k], f["vx"][k], f["vy"][k], f["rho"][k], self.mass, self.is_boundary
        )


@dataclass(frozen=True)
class RunRecord:
    """A finished run read back from its directory (see the module docstring).

    ``status`` is ``ok``, ``blew-up`` or ``error`` (a study driver records an
    exception so; a run still ``running`` or ``interrupted`` is not loaded);
    ``reason`` says why a run stopped early; ``series`` holds
    the ``timeseries.csv`` columns (numbers as float arrays, ``nan`` where
    empty; text columns such as ``dt_criterion`` as string arrays).
    """

    out_dir: Path
    config: dict[str, Any]
    status: str
    reason: str | None
    t: float
    steps: int
    wall_seconds: float
    #: float64 arrays for the numeric columns, str arrays for the text ones
    series: dict[str, NDArray[Any]]
    #: a blow-up's kind (:data:`sphref.solver.BLOW_UP_KINDS`) and simulated
    #: time, ``""`` and NaN if none (or the run's status.json predates them)
    blow_up_kind: str = ""
    blow_up_t: float = math.nan

    @classmethod
    def load(cls, out_dir: str | os.PathLike[str]) -> "RunRecord":
        """Read ``out_dir``; raises :class:`RunNotFinished` (a ``FileNotFoundError``)
        if it holds no ``status.json``. ``config.json`` and ``timeseries.csv``
        may be missing (a run that failed before its first step)."""
        path = Path(out_dir)
        status_file = path / "status.json"
        if not status_file.is_file():
            raise RunNotFinished(
                f"{str(path)!r} holds no finished run (no status.json): missing, still running or interrupted"
            )
        status = json.loads(status_file.read_text())
        if status.get("status") in ("running", "interrupted"):
            raise RunNotFinished(
                f"{str(path)!r} holds no finished run (status.json: {status['status']!r}; "
                "resume an interrupted one with --resume)"
            )
        if status.get("status") == "blow-up":  # the name used before 'blew-up'
            status["status"] = "blew-up"
        config_file = path / "config.json"
        config = current_config(json.loads(config_file.read_text())) if config_file.is_file() else {}
        blow_up = status.get("blow_up") if isinstance(status.get("blow_up"), dict) else {}
        return cls(
            path,
            config,
            str(status["status"]),
            status.get("reason"),
            float(status.get("t", math.nan)),
            int(status.get("steps", 0)),
            float(status.get("wall_seconds", math.nan)),
            _read_series(path / "timeseries.csv"),
            str(blow_up.get("kind", "")),
            float(blow_up.get("t", math.nan)),
        )

    @property
    def ok(self) -> bool:
        return self.status == "ok"

    @property
    def whole(self) -> bool:
        """Whether the run ended as a result (``ok`` or ``blew-up``), not by an error."""
        return self.status in WHOLE_STATUSES

    @property
    def outcome(self) -> str:
        """``ok``, a blow-up's reason (``blow-up at t=... (step n): what``), or
        the status with its reason (``error: OSError: ...``)."""
        if self.ok:
            return "ok"
        if self.status == "blew-up" and self.reason:
            return str(self.reason)
        return f"{self.status}: {self.reason}"

    @property
    def n_particles(self) -> int:
        return int(self.config.get("n_particles", 0))

    @property
    def n_fluid(self) -> int:
        return int(self.config.get("n_fluid", 0))

    def params(self, params_type: type[_P]) -> _P:
        """The ``params_type`` dataclass instance recorded in ``config.json``
        (an old run's renamed keys read as :func:`current_config` says)."""
        import dataclasses

        names = {f.name for f in dataclasses.fields(params_type)}
        return params_type(**{k: v for k, v in self.config.items() if k in names})

    def value_at(self, key: str, t: float) -> float | None:
        """Column ``key`` at output time ``t`` (``None`` if the run did not get
        there, has no such column, or the value is not finite)."""
        times = self.series.get("t", np.zeros(0))
        if key not in self.series or times.size == 0:
            return None
        k = int(np.argmin(np.abs(times - t)))
        if abs(times[k] - t) > 1e-6:
            return None
        value = float(self.series[key][k])
        return value if math.isfinite(value) else None

    def reached(self, t: float) -> bool:
        """Whether the run finished ``ok`` at time ``t``."""
        return self.ok and abs(self.t - t) <= 1e-9 * max(1.0, abs(t))

    def snapshots(self) -> Snapshots | None:
        """``snapshots.npz`` (read now; ``None`` if the run wrote no snapshot)."""
        path = self.out_dir / "snapshots.npz"
        if not path.is_file():
            return None
        with np.load(path) as data:
            if "t" not in data or len(data["t"]) == 0:
                return None
            fields = {name: data[name] for name in ("x", "y", "vx", "vy", "rho")}
            profile_v = (
                data["profile_v_theta"] if "profile_v_theta" in data else np.zeros((len(data["t"]), 0))
            )
            return Snapshots(
                np.asarray(data["t"], dtype=float),
                fields,
                data["mass"],
                data["is_boundary"],
                data["profile_r"],
                profile_v,
            )


def _read_series(path: Path) -> dict[str, NDArray[Any]]:
    if not path.is_file():
        return {"t": np.zeros(0)}
    with open(path, newline="") as handle:
        rows = list(csv.DictReader(handle))
    if not rows:
        return {"t": np.zeros(0), "max_speed": np.zeros(0)}
    out: dict[str, NDArray[Any]] = {}
    for key in rows[0]:
        values = [row[key] for row in rows]
        try:
            out[key] = np.array([float(v) if v not in ("", None) else math.nan for v in values])
        except ValueError:
            out[key] = np.array(values)
    return out


def _format(value: object) -> str:
    if isinstance(value, float):
        return repr(value) if math.isfinite(value) else str(value)
    return str(value)


def _jsonable(value: object) -> object:
    if isinstance(value, (np.floating, np.integer)):
        return value.item()
    if isinstance(value, np.ndarray):
        return value.tolist()
    if isinstance(value, tuple):
        return list(value)
    return str(value)
