"""Running scenes inside study cells: run or reuse, read back, estimate the cost.

:func:`run_case` runs a scene into a folder, or reuses the finished run
already there with the same parameters (an interrupted cell resumes), and
returns the run read back as a :class:`sphref.output.RunRecord`; a blow-up
or an error becomes the record's status, never an exception.
:func:`estimated_steps` and :func:`estimated_seconds` give the printed cost
estimates from a scene's ``Params``; :func:`figure_markdown` embeds a cell's
figure in the report.

Cost: that of the runs.
"""

from __future__ import annotations

import contextlib
import dataclasses
import json
import math
import time
from pathlib import Path
from typing import Callable, Iterator

from .. import backends
from ..output import RunNotFinished, RunRecord
from ..scenes import CommonParams, Scene, run_scene
from ..scenes._base import ParamsT
from ..scenes._base import resumable as _resumable
from . import tables

#: The measured cost of a run, used only for printed estimates: wall seconds
#: = steps * (SECONDS_PER_STEP + N * seconds per particle-step of the
#: backend). Fitted by least squares to the 50 runs of a quick reproduce
#: (2030 to 50209 particles, 160 to 16640 steps, every term; two threads,
#: load 1.0-2.3); the reference backend's figure is the numpy one times
#: their measured ratio. Measurements: benchmarks/STUDY_RESULTS.md.
SECONDS_PER_STEP = 4.7e-4
#: seconds per particle-step, by backend (see :data:`SECONDS_PER_STEP`)
SECONDS_PER_PARTICLE_STEP_BY_BACKEND: dict[str, float] = {
    "numpy": 1.32e-6,
    # numpy / reference wall time: 1.9-2.6 from 16641 to 64009 particles (benchmarks/SOLVER_RESULTS.md)
    "reference": 1.32e-6 * 2.3,
    # the nr = 526 MVT run: 14840 steps of 870857 particles in 5107 s of
    # running (two threads, load ~2); the nr = 44 rigid-rotation runs on one
    # thread beside it gave 4.7e-7 (benchmarks/STUDY_RESULTS.md)
    "numba": 4.0e-7,
}
#: the numpy backend's (the default), kept under its old name
SECONDS_PER_PARTICLE_STEP = SECONDS_PER_PARTICLE_STEP_BY_BACKEND["numpy"]
#: wall seconds between the checkpoints of a study run: one killed outright
#: (a session's end, a lost machine) loses at most this much; a shorter run
#: never writes one, and checkpoints change no result (tests/test_status.py)
CHECKPOINT_SECONDS = 600.0
#: extra cost of MLS density re-initialisation every 10 steps (25.3 s against
#: 16.2 s for the same vortex-pair run; benchmarks/STUDY_RESULTS.md)
REINIT_EVERY_10_FACTOR = 1.56


#: the right-hand side the study's runs use (``sphref reproduce --backend``;
#: the backends agree to round-off), set with :func:`backend_for_runs`
_runs_backend = backends.DEFAULT


@contextlib.contextmanager
def backend_for_runs(backend: str) -> Iterator[None]:
    """Within the block, :func:`run_case` runs with ``backend``
    (:data:`sphref.backends.BACKENDS`)."""
    global _runs_backend
    if backend not in backends.BACKENDS:
        raise ValueError(f"backend must be one of {', '.join(backends.BACKENDS)}, got {backend!r}")
    before, _runs_backend = _runs_backend, backend
    try:
        yield
    finally:
        _runs_backend = before


def runs_backend() -> str:
    """The backend :func:`run_case` uses now (:func:`backend_for_runs`)."""
    return _runs_backend


def estimated_steps(params: CommonParams) -> float:
    """Steps of a run of ``params`` if the sound-speed limit ``cfl h / c`` binds
    (it does in every scene of the study): ``(end - start) / (cfl h/dx dx / c)``."""
    duration: float = params.end_time - getattr(params, "start_time", 0.0)
    return duration / (params.cfl * params.h_over_dx * params.dx / params.sound_speed)


def estimated_seconds(n_particles: int, params: CommonParams, *, backend: str | None = None) -> float:
    """Estimated wall time of a run of ``n_particles`` particles for ``params``
    with ``backend`` (default: the one :func:`run_case` uses now; the
    measured cost model of :data:`SECONDS_PER_STEP`); MLS density
    re-initialisation adds its measured share."""
    backend = _runs_backend if backend is None else backend
    if backend not in SECONDS_PER_PARTICLE_STEP_BY_BACKEND:
        raise ValueError(
            f"backend must be one of {', '.join(SECONDS_PER_PARTICLE_STEP_BY_BACKEND)}, got {backend!r}"
        )
    per_step = SECONDS_PER_STEP + n_particles * SECONDS_PER_PARTICLE_STEP_BY_BACKEND[backend]
    every = int(getattr(params, "reinit_every", 0) or 0)
    reinit = 1.0 + (REINIT_EVERY_10_FACTOR - 1.0) * 10.0 / every if every > 0 else 1.0
    return estimated_steps(params) * per_step * reinit


def figure_markdown(path: Path, caption: str, cell_dir: Path) -> str:
    """Markdown embedding ``path`` from REPORT.md (which sits two levels above ``cell_dir``)."""
    return tables.figure(path, caption, relative_to=cell_dir.parent.parent)


def short_status(record: RunRecord) -> str:
    """The record's outcome, cut to fit a table cell."""
    text = record.outcome
    return text if len(text) < 90 else text[:87] + "..."


def run_case(
    scene: Scene[ParamsT],
    params: ParamsT,
    run_dir: Path,
    *,
    progress: bool = False,
    log: Callable[[str], None] = print,
    checkpoint_every: float | None = CHECKPOINT_SECONDS,
) -> RunRecord:
    """Run ``scene`` with ``params`` into ``run_dir`` and read it back.

    A finished run (``ok`` or ``blew-up``) with the same parameters already in
    ``run_dir`` is reused; an interrupted one resumes from its checkpoint;
    anything else (an error, other parameters) runs again.
    ``checkpoint_every``: wall-clock seconds between checkpoints (default
    :data:`CHECKPOINT_SECONDS`; ``None``: only on Ctrl-C), so that a run
    killed outright resumes from the last.
    A blow-up, or any error raised by the run, becomes the record's
    ``status`` (shown in the tables), never an exception.
    """
    wanted = json.loads(json.dumps(dataclasses.asdict(params)))  # as config.json holds them
    try:
        done = RunRecord.load(run_dir)
    except RunNotFinished:
        done = None
    if done is not None and done.whole and all(done.config.get(k) == v for k, v in wanted.items()):
        return done  # only a whole result (ok or blew-up) of the same parameters is reused
    log(
        f"  run {run_dir.name}: {scene.name}, {params.viscous_term}, {params.eos}, dx = {params.dx:g}, "
        f"to t = {params.end_time:g}"
    )
    started = time.perf_counter()
    try:
        # an interrupted run of these parameters continues from its checkpoint
        run_scene(
            scene,
            params,
            run_dir,
            progress=progress,
            overwrite=True,
            resume=_resumable(run_dir, params),
            backend=_runs_backend,
            checkpoint_every=checkpoint_every,
        )
    except Exception as error:  # reported in the table, never hidden
        status = {
            "status": "error",
            "reason": f"{type(error).__name__}: {error}",
            "wall_seconds": time.perf_counter() - started,
            "steps": 0,
            "t": math.nan,
        }
        run_dir.mkdir(parents=True, exist_ok=True)
        (run_dir / "status.json").write_text(json.dumps(status, indent=2) + "\n")
    return RunRecord.load(run_dir)
