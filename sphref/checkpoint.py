"""Checkpoints: the whole state of a run in one file, and its restoration.

A checkpoint (``checkpoint.npz`` in the run directory) holds everything the
next step depends on, so that a run resumed from it continues with the same
bits as one never stopped:

- the particles (``x``, ``y``, ``vx``, ``vy``, ``rho``, ``mass``,
  ``is_boundary``), the time ``t`` and the step count;
- the rates of the last right-hand side (``drho``, ``ax``, ``ay``), which the
  leap-frog reuses in its first half-kick (:mod:`sphref.integrator`), and the
  last step and its criterion;
- the neighbour list (its pairs, the positions it was built at, the build
  count): a list rebuilt at another moment would hold the same interacting
  pairs but sum them in another order, changing the last bits;
- the writer's state (:meth:`sphref.output.RunWriter.state`): the time
  series' text so far, its rows, the snapshots so far;
- the run's ``config.json`` contents, which a resume must match;
- the run's wall time and the solver's timers so far (they change no
  result: the resumed run's ``status.json`` counts the whole run).

It is written to ``checkpoint.tmp.npz`` and renamed over ``checkpoint.npz``
(a kill mid-write leaves the previous checkpoint whole). Cost: O(N + pairs)
bytes and time per checkpoint.
"""

from __future__ import annotations

import json
import os
from pathlib import Path
from typing import Any

import numpy as np
from numpy.typing import NDArray

from .output import save_npz_atomically
from .solver import Simulation

#: the checkpoint's file name in the run directory
FILE = "checkpoint.npz"

#: format version (a checkpoint of another version is refused)
VERSION = 1

_PARTICLE_FIELDS = ("x", "y", "vx", "vy", "rho", "mass", "is_boundary")
_RATES = ("drho", "ax", "ay")


def save(
    out_dir: str | os.PathLike[str],
    sim: Simulation,
    writer_state: dict[str, Any],
    config: dict[str, Any],
    *,
    wall_seconds: float = 0.0,
) -> Path:
    """Write the checkpoint of ``sim`` (and the writer's state) into
    ``out_dir``; ``wall_seconds``: the run's wall time so far, kept with the
    solver's timers so that a resumed run reports the time of the whole run."""
    arrays: dict[str, NDArray[Any]] = {}
    p = sim.particles
    for name in _PARTICLE_FIELDS:
        arrays["particles_" + name] = np.asarray(getattr(p, name))
    for name in _RATES:
        arrays["rate_" + name] = np.asarray(getattr(sim, name))
    nl = sim.neighbours
    arrays["neighbours_i"] = nl.i
    arrays["neighbours_j"] = nl.j
    # the positions the list was built at decide its next rebuild (private: the
    # list keeps them for needs_rebuild)
    built_x, built_y = nl._x_built, nl._y_built
    has_built = built_x is not None and built_y is not None
    if built_x is not None and built_y is not None:
        arrays["neighbours_x_built"] = built_x
        arrays["neighbours_y_built"] = built_y
    snapshots = writer_state["snapshots"]
    for key, values in snapshots.items():
        arrays["snapshot_" + key] = np.asarray(values)
    meta = {
        "version": VERSION,
        "t": sim.t,
        "step_count": sim.step_count,
        "dt": sim.dt,
        "dt_criterion": sim.dt_criterion,
        "n_builds": nl.n_builds,
        "wall_seconds": float(wall_seconds),
        "timers": {k: float(v) for k, v in sim.timers.items()},
        "has_built": has_built,
        "writer": {k: v for k, v in writer_state.items() if k != "snapshots"},
        "snapshot_keys": sorted(snapshots),
        "config": config,
    }
    arrays["meta"] = np.asarray(json.dumps(meta, sort_keys=True))
    path = Path(out_dir) / FILE
    save_npz_atomically(path, arrays)
    return path


def load(out_dir: str | os.PathLike[str]) -> dict[str, Any]:
    """Read the checkpoint in ``out_dir``: ``meta`` (a dict) and the arrays by
    name; raises ``FileNotFoundError`` if there is none, ``ValueError`` if it
    is of another format version."""
    path = Path(out_dir) / FILE
    if not path.is_file():
        raise FileNotFoundError(f"{str(out_dir)!r} holds no {FILE}")
    with np.load(path, allow_pickle=False) as data:
        arrays = {name: data[name] for name in data.files}
    meta = json.loads(str(arrays.pop("meta")))
    if meta.get("version") != VERSION:
        raise ValueError(f"{str(path)!r} is a checkpoint of format {meta.get('version')!r}, not {VERSION}")
    return {"meta": meta, "arrays": arrays}


def writer_state(checkpoint: dict[str, Any]) -> dict[str, Any]:
    """The writer's state of a loaded checkpoint (for :class:`sphref.output.RunWriter`'s ``resume``)."""
    meta, arrays = checkpoint["meta"], checkpoint["arrays"]
    state = dict(meta["writer"])
    state["snapshots"] = {
        key: [arrays["snapshot_" + key][k] for k in range(len(arrays["snapshot_" + key]))]
        for key in meta["snapshot_keys"]
    }
    return state


def restore(sim: Simulation, checkpoint: dict[str, Any]) -> None:
    """Put the state of a loaded checkpoint into ``sim`` (built from the same
    scene and parameters)."""
    meta, arrays = checkpoint["meta"], checkpoint["arrays"]
    p = sim.particles
    if arrays["particles_x"].shape != p.x.shape:
        raise ValueError(f"the checkpoint holds {arrays['particles_x'].size} particles, the scene {p.x.size}")
    for name in _PARTICLE_FIELDS:
        setattr(p, name, np.array(arrays["particles_" + name]))
    sim.drho, sim.ax, sim.ay = (np.array(arrays["rate_" + n]) for n in _RATES)
    sim.t = float(meta["t"])
    sim.step_count = int(meta["step_count"])
    sim.dt = float(meta["dt"])
    sim.dt_criterion = str(meta["dt_criterion"])
    nl = sim.neighbours
    nl.set_pairs(np.array(arrays["neighbours_i"]), np.array(arrays["neighbours_j"]), p.n)
    nl.n_builds = int(meta["n_builds"])
    sim.timers.update(meta.get("timers", {}))  # (a checkpoint written before they were kept: from zero)
    if meta["has_built"]:
        nl._x_built = np.array(arrays["neighbours_x_built"])
        nl._y_built = np.array(arrays["neighbours_y_built"])
