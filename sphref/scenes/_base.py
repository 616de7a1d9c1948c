"""What a scene is and how one runs: the base every scene builds on (docs/scenes.md).

A scene is a subclass of :class:`Scene` registered with
:func:`sphref.scenes.register`. It declares

- ``name`` (the CLI word, ``sphref run NAME``) and ``summary``;
- ``Params``: a frozen dataclass whose fields all have defaults, each made
  with :func:`param` (units, help text, choices, check) — the CLI options
  and their ``--help`` are generated from it; :class:`CommonParams` holds
  the physics every scene shares (viscous term, EOS, dx, h/dx, c, nu, ...);
- :meth:`Scene.build`: particles, walls (docs/equations.md#boundaries; none
  if the scene has none), blow-up limits, diagnostics frame and optionally an exact
  maximum-speed curve, as a :class:`Setup`.

:func:`prepare` validates and builds; :func:`run_scene` runs a built
:class:`Setup` (or prepares one itself) and writes (see :mod:`sphref.output`).
The CLI prepares once, checks the output directory, then runs that setup.
Cost: that of the run; building a layout is O(N).
"""

from __future__ import annotations

import dataclasses
import json
import math
import os
import sys
import time
from dataclasses import dataclass, field
from pathlib import Path
from typing import TYPE_CHECKING, Any, Callable, ClassVar, Generic, TypeVar, cast

import numpy as np

from .. import __version__, _checks, backends, diagnostics, eos, guards, kernel, viscosity
from .._types import FloatArray
from ..boundaries import Wall
from ..output import RunWriter
from ..particles import Particles
from ..solver import Limits, Physics, RunResult, Simulation

if TYPE_CHECKING:  # typing only (run_scene imports techniques when it runs)
    from ..techniques import StateField


def param(
    default: Any,
    help: str,
    *,
    units: str = "",
    choices: tuple[str, ...] | None = None,
    check: str | None = "positive",
) -> Any:
    """A scene parameter: a dataclass field carrying CLI metadata.

    ``check``: ``positive``, ``non_negative``, ``finite``, ``whole`` (an int
    >= 0) or ``None`` (choices / booleans).
    """
    return field(default=default, metadata={"help": help, "units": units, "choices": choices, "check": check})


#: Largest start density offset: rho_0 at most 2 rho_ref (the Tait pressure
#: there is already 127 B; beyond, the background pressure's forces bind the
#: time step and the run crawls).
MAX_DELTA_RHO = 1.0

#: Smallest h/dx: the kernel support 3h then reaches 1.5 dx, the eight nearest
#: lattice neighbours; below, particles see (almost) no neighbour.
MIN_H_OVER_DX = 0.5


@dataclass(frozen=True)
class CommonParams:
    """Physics and run control shared by every scene (docs/equations.md)."""

    viscous_term: str = param(
        "morris", "viscous term (docs/equations.md#viscous-terms)", choices=viscosity.MODELS, check=None
    )
    eos: str = param(
        "tait",
        "equation of state: tait (gamma 7), tait-gamma1, linear (docs/equations.md#wcsph-equations)",
        choices=eos.KEYS,
        check=None,
    )
    delta_rho: float = param(
        0.02, "start density offset: rho_0 = rho_ref + delta_rho, rho_ref = 1", units="kg/m^2", check="finite"
    )
    dx: float = param(0.1, "initial particle spacing", units="m")
    h_over_dx: float = param(1.33, "smoothing length over spacing, h/dx")
    sound_speed: float = param(5.0, "numerical sound speed c", units="m/s")
    viscosity: float = param(
        0.1, "kinematic viscosity nu (mu = nu rho_ref)", units="m^2/s", check="non_negative"
    )
    end_time: float = param(10.0, "simulated end time", units="s")
    output_interval: float = param(0.1, "time between diagnostics rows", units="s")
    snapshot_interval: float = param(1.0, "time between particle snapshots", units="s")
    cfl: float = param(0.125, "Courant factor of the time step (docs/equations.md#time-step)")
    density_band: float = param(0.3, "blow-up if a fluid density leaves rho_0 (1 +- this)")
    kinetic_energy_growth: float = param(
        1.5, "blow-up if kinetic energy exceeds this times its start value (or 1 if it starts at 0)"
    )
    skin_over_h: float = param(0.2, "neighbour-list skin over h (rebuilt when a particle moved skin/2)")
    relax: bool = param(
        False,
        "initial relaxation: damped run until kinetic energy < 1/10 of its start, "
        "then the initial flow re-imposed on the relaxed positions (sphref.techniques)",
        check=None,
    )
    relax_damping_time: float = param(
        1.0, "e-folding time tau of the relaxation damping dv/dt = -v/tau", units="s"
    )
    reinit_every: int = param(
        0, "MLS density re-initialisation every N steps (0 = never; the paper: 5-20)", check="whole"
    )


#: The settings of ``--wall-viscosity`` (docs/equations.md#boundaries).
WALL_VISCOSITY = ("on", "off")


@dataclass(frozen=True)
class WalledParams(CommonParams):
    """:class:`CommonParams` plus the physics every scene with boundary particles shares."""

    wall_viscosity: str = param(
        "on",
        "viscous term between fluid and boundary particles: on, or off (the wall acts by pressure "
        "alone, the paper's setting for its Figs. 3 and 5; docs/equations.md#boundaries)",
        choices=WALL_VISCOSITY,
        check=None,
    )


@dataclass
class Setup:
    """A built scene, ready to run once (the run moves its particles)."""

    particles: Particles
    walls: list[Wall]
    physics: Physics
    limits: Limits
    frame: diagnostics.Frame
    exact_max_speed: Callable[[FloatArray], FloatArray] | None = None
    start_time: float = 0.0
    extra_config: dict[str, Any] = field(default_factory=dict)
    #: the exact initial fluid state ``(x, y) -> (vx, vy, rho)``, re-imposed
    #: after relaxation (``None``: interpolated from the initial particles)
    initial_state: StateField | None = None


#: A scene's parameters type: :class:`CommonParams` or a subclass.
ParamsT = TypeVar("ParamsT", bound=CommonParams)


class Scene(Generic[ParamsT]):
    """Base class of the scenes (see module docstring); ``Scene[P]`` takes
    parameters of its ``Params`` class ``P``."""

    name: ClassVar[str] = ""
    summary: ClassVar[str] = ""
    Params: ClassVar[type[CommonParams]] = CommonParams

    def validate(self, params: ParamsT) -> None:
        """Raise ``ValueError`` naming the first bad parameter (metadata checks,
        then :meth:`check`, then a trial :meth:`build`-level layout check)."""
        for f in dataclasses.fields(params):
            value = getattr(params, f.name)
            meta = f.metadata
            option = "--" + f.name.replace("_", "-")
            if meta.get("choices") is not None:
                _checks.choice(option, value, meta["choices"])
            check = meta.get("check")
            if check == "positive":
                _checks.positive(option, value)
            elif check == "non_negative":
                _checks.non_negative(option, value)
            elif check == "finite":
                _checks.finite(option, value)
            elif check == "whole":
                if not _checks.is_whole(value, 0):
                    raise ValueError(f"{option} must be a whole number >= 0, got {value!r}")
        if params.density_band >= 1.0:
            raise ValueError(f"--density-band must be < 1, got {params.density_band!r}")
        if not -1.0 < params.delta_rho <= MAX_DELTA_RHO:
            raise ValueError(
                f"--delta-rho must be > -1 (a positive start density) and <= {MAX_DELTA_RHO:g} "
                f"(rho_0 at most twice rho_ref), got {params.delta_rho!r}"
            )
        if params.h_over_dx < MIN_H_OVER_DX:
            raise ValueError(
                f"--h-over-dx must be >= {MIN_H_OVER_DX:g} (the kernel support 3h must reach the "
                f"nearest neighbours), got {params.h_over_dx!r}"
            )
        # no upper bound on --cfl: above 1 the step exceeds the criteria of
        # docs/equations.md#time-step, and such runs are how the stability sweep
        # finds where the leap-frog fails; a step that is not finite is refused below
        self.refuse_if_too_big(params)
        self.check(params)

    def check(self, params: ParamsT) -> None:
        """Scene-specific checks (override)."""

    # -- cost guards (sphref.guards) -------------------------------------------

    #: the parameters that set the particle count (named in a refusal)
    size_parameters: ClassVar[tuple[str, ...]] = ("dx",)

    def estimated_particles(self, params: ParamsT) -> float | None:
        """Closed-form particle count of ``params`` without building anything
        (a float: ``inf`` when the parameters make it overflow); ``None``: no
        estimate (override)."""
        return None

    def spacing(self, params: ParamsT) -> float:
        """Initial particle spacing of ``params`` (override when ``dx`` is derived)."""
        return float(params.dx)

    def estimate(self, params: ParamsT, backend: str) -> guards.Estimate | None:
        """The run's cost estimate (:func:`sphref.guards.estimate`, its run time
        for ``backend``), or ``None`` if the scene gives no particle estimate."""
        particles = self.estimated_particles(params)
        if particles is None:
            return None
        dx = self.spacing(params)
        h = params.h_over_dx * dx
        return guards.estimate(
            particles=particles,
            h=h,
            dx=dx,
            skin=params.skin_over_h * h,
            sound_speed=params.sound_speed,
            nu=params.viscosity,
            cfl=params.cfl,
            duration=max(0.0, params.end_time - float(getattr(params, "start_time", 0.0))),
            output_interval=params.output_interval,
            snapshot_interval=params.snapshot_interval,
            backend=backend,
            reinit_every=int(params.reinit_every),
        )

    def refuse_if_too_big(self, params: ParamsT) -> None:
        """Raise :class:`sphref.guards.Refused` if the run would not fit in memory,
        or need too many steps, rows or snapshots (before anything is built;
        none of these depends on the backend)."""
        est = self.estimate(params, backends.DEFAULT)
        if est is None:
            return
        size = (*self.size_parameters, "h_over_dx", "skin_over_h")
        duration = ("end_time", "start_time") if hasattr(params, "start_time") else ("end_time",)
        guards.refuse_if_too_big(
            est,
            size_options=options_text(params, size),
            output_option=options_text(params, (*duration, "output_interval")),
            snapshot_option=options_text(params, (*duration, "snapshot_interval")),
            step_options={
                "sound": options_text(
                    params, (*duration, "cfl", "sound_speed", *self.size_parameters, "h_over_dx")
                ),
                "viscous": options_text(
                    params, (*duration, "cfl", "viscosity", *self.size_parameters, "h_over_dx")
                ),
            },
        )

    def check_start(self, params: ParamsT, setup: Setup) -> None:
        """Refuse (``ValueError``) a built start state that cannot work: fewer
        fluid particles than one kernel support holds, a supersonic start speed
        (Mach >= 1: sound, which carries the pressure, cannot keep up with the
        flow), or non-finite start values."""
        p = setup.particles
        support = math.pi * (kernel.SUPPORT_RADIUS_IN_H * params.h_over_dx) ** 2
        if p.n_fluid < support:
            raise ValueError(
                f"{options_text(params, self.size_parameters)}: gives {p.n_fluid} fluid particle(s), fewer "
                f"than one kernel support holds (pi (3 h/dx)^2 = {support:.0f}); allowed: a finer spacing "
                "or a larger domain"
            )
        speeds = np.sqrt(p.vx * p.vx + p.vy * p.vy)
        finite_speeds = np.where(np.isfinite(speeds), speeds, 0.0)
        k = int(np.argmax(finite_speeds)) if p.n else 0
        speed = float(finite_speeds[k]) if p.n else 0.0
        moves = params.end_time > float(getattr(params, "start_time", 0.0))
        if moves and speed >= params.sound_speed:
            kind = "boundary" if p.is_boundary[k] else "fluid"
            raise ValueError(
                f"--sound-speed {params.sound_speed!r}: the start speed {speed:.3g} m/s (a {kind} particle) "
                f"is supersonic (Mach {speed / params.sound_speed:.3g}), where a weakly compressible "
                f"model does not hold; allowed: --sound-speed > {speed:.3g} (the paper: 10 x the speed)"
            )
        physical = tuple(f.name for f in dataclasses.fields(params) if f.metadata.get("check") is not None)
        for name in ("x", "y", "vx", "vy", "rho"):
            bad = int(np.count_nonzero(~np.isfinite(getattr(p, name))))
            if bad:
                raise ValueError(
                    f"{options_text(params, physical)}: the start state has {bad} non-finite {name} "
                    "value(s); allowed: parameters whose start state is finite"
                )

    def build(self, params: ParamsT) -> Setup:  # pragma: no cover - abstract
        raise NotImplementedError

    # helpers for subclasses -------------------------------------------------

    @staticmethod
    def physics(params: CommonParams) -> Physics:
        """EOS, viscous term and time-step data from the common parameters."""
        h = params.h_over_dx * params.dx
        rho_ref = 1.0
        return Physics(
            h=h,
            eos=eos.make(params.eos, params.sound_speed, reference_density=rho_ref),
            viscous=viscosity.make(params.viscous_term, params.viscosity * rho_ref, rho_ref=rho_ref),
            wall_viscosity=getattr(params, "wall_viscosity", "on") == "on",
        )

    @staticmethod
    def limits(params: CommonParams, p: Particles, rho0: float, reach: float) -> Limits:
        """The blow-up limits every scene uses: fluid density within
        ``rho_0 (1 +- density_band)``, every particle inside the square
        ``[-reach, reach]^2``, fluid kinetic energy below ``kinetic_energy_growth``
        times its start value (times 1 if the fluid starts at rest)."""
        ke0 = diagnostics.kinetic_energy(p)
        return Limits(
            density_band=(rho0 * (1 - params.density_band), rho0 * (1 + params.density_band)),
            domain=(-reach, reach, -reach, reach),
            max_kinetic_energy=params.kinetic_energy_growth * (ke0 if ke0 > 0 else 1.0),
        )

    @staticmethod
    def start_density(params: CommonParams) -> float:
        return eos.initial_density(1.0, params.delta_rho)


def output_times(start: float, end: float, interval: float) -> FloatArray:
    """``start, start + interval, ...`` up to and including ``end``."""
    n = int(np.floor((end - start) / interval + 1e-9))
    times = start + interval * np.arange(n + 1)
    if end - times[-1] > 1e-9 * max(1.0, end):
        times = np.append(times, end)
    return cast(FloatArray, times)  # float64 (NumPy's stubs widen float * int array to floating[Any])


def resolved_config(scene: Scene[Any], params: CommonParams, setup: Setup) -> dict[str, Any]:
    """Every resolved parameter plus particle counts and package version."""
    config = {"scene": scene.name, **dataclasses.asdict(params)}
    config.update(
        smoothing_length=setup.physics.h,
        rho_ref=1.0,
        rho_0=float(setup.particles.rho[0]),
        n_particles=setup.particles.n,
        n_fluid=setup.particles.n_fluid,
        n_boundary=setup.particles.n - setup.particles.n_fluid,
        walls=[
            {
                "kind": w.kind,
                "omega": w.omega,
                "centre": list(w.centre),
                "n_particles": int(np.size(w.indices)),
            }
            for w in setup.walls
        ],
        density_band_absolute=list(setup.limits.density_band),
        domain_box=None if setup.limits.domain is None else list(setup.limits.domain),
        max_kinetic_energy=setup.limits.max_kinetic_energy,
        package_version=__version__,
    )
    config.update(setup.extra_config)
    return config


def options_text(params: CommonParams, names: tuple[str, ...]) -> str:
    """``--dx 0.1, --h-over-dx 1.33``: the named parameters as CLI options with their values."""
    return ", ".join(f"--{n.replace('_', '-')} {getattr(params, n)!r}" for n in names if hasattr(params, n))


def prepare_out_dir(out_dir: str | os.PathLike[str], *, overwrite: bool) -> Path:
    """Check (without creating anything) that ``out_dir`` may be written:
    a non-empty name, not a file, empty unless ``overwrite``, and its nearest
    existing ancestor a writable directory."""
    if not str(out_dir).strip():
        raise ValueError(f"--out must name a directory, got {str(out_dir)!r}")
    path = Path(out_dir)
    if path.exists() and not path.is_dir():
        raise ValueError(f"--out {str(path)!r} exists and is not a directory")
    if path.is_dir() and any(path.iterdir()) and not overwrite:
        raise ValueError(f"--out {str(path)!r} is not empty (pass --force to overwrite)")
    ancestor = path.absolute()
    while not ancestor.exists() and ancestor != ancestor.parent:
        ancestor = ancestor.parent
    if not ancestor.is_dir():
        raise ValueError(f"--out {str(path)!r}: {str(ancestor)!r} is not a directory")
    if not os.access(ancestor, os.W_OK | os.X_OK) or _is_virtual_filesystem(ancestor):
        raise ValueError(
            f"--out {str(path)!r}: {str(ancestor)!r} is not writable; allowed: a writable directory"
        )
    return path


def _is_virtual_filesystem(path: Path) -> bool:
    """Whether ``path`` lies on a kernel's virtual file system (``/proc``,
    ``/sys``), where no ordinary file can be created even when access() says so."""
    resolved = path.resolve()
    return any(resolved == Path(root) or Path(root) in resolved.parents for root in ("/proc", "/sys"))


def prepare(scene: Scene[ParamsT], params: ParamsT) -> Setup:
    """Validate ``params`` (``ValueError`` naming the first bad one) and build the scene."""
    scene.validate(params)
    setup = scene.build(params)
    scene.check_start(params, setup)
    return setup


def simulation(setup: Setup, params: CommonParams, *, backend: str = backends.DEFAULT) -> Simulation:
    """The :class:`~sphref.solver.Simulation` of a built scene: its particles,
    physics, walls, limits and start time, with the run-control parameters
    (``cfl``, ``skin_over_h``) of ``params``."""
    return Simulation(
        setup.particles,
        setup.physics,
        walls=setup.walls,
        limits=setup.limits,
        cfl=params.cfl,
        skin=params.skin_over_h * setup.physics.h,
        start_time=setup.start_time,
        backend=backend,
    )


def run_times(params: CommonParams, start: float) -> tuple[FloatArray, FloatArray, FloatArray]:
    """``(stops, rows, snapshots)``: the output times (timeseries rows), the
    snapshot times, and their union, the times the run lands on exactly (two
    times within 1e-9 relative are one stop, e.g. 3 x 0.1 and 2 x 0.15)."""
    rows = output_times(start, params.end_time, params.output_interval)
    snapshots = output_times(start, params.end_time, params.snapshot_interval)
    merged: list[float] = []
    for t in np.sort(np.concatenate((rows, snapshots))):
        if not merged or t - merged[-1] > 1e-9 * max(1.0, abs(float(t))):
            merged.append(float(t))
    return np.asarray(merged, dtype=np.float64), rows, snapshots


def _refuse_bad_start_step(scene: Scene[Any], sim: Simulation, params: CommonParams) -> None:
    """:class:`sphref.guards.Refused` if the start state's time step cannot
    finish the run (not positive and finite, or too many steps)."""
    dt, criterion = sim.next_dt()
    trouble = guards.check_time_step(dt, criterion, sim.t, params.end_time, 0)
    if trouble is None:
        return
    by_criterion = {
        "sound": ("sound_speed", "h_over_dx", "cfl", "end_time"),
        "viscous": ("viscosity", "h_over_dx", "cfl", "end_time"),
        "force": ("delta_rho", "sound_speed", "viscosity", "cfl", "end_time"),
        "velocity": ("cfl", "end_time"),
    }
    names = (*by_criterion.get(criterion, ("cfl",)), *scene.size_parameters)
    raise guards.Refused(
        f"{options_text(params, names)}: the start state's {trouble}; allowed: a start state that advances"
    )


def _resumable_checkpoint(path: Path, config: dict[str, Any]) -> dict[str, Any]:
    """The checkpoint of ``path`` if it continues a run of ``config``, else ``ValueError``."""
    from .. import checkpoint

    status_file = path / "status.json"
    if status_file.is_file():
        status = json.loads(status_file.read_text()).get("status")
        if status not in ("running", "interrupted", "error"):  # an error (disk full) may be resumed
            raise ValueError(f"--resume {str(path)!r}: the run there ended ({status!r}); nothing to resume")
    try:
        saved = checkpoint.load(path)
    except FileNotFoundError:
        raise ValueError(
            f"--resume {str(path)!r} holds no checkpoint ({checkpoint.FILE}) to resume"
        ) from None
    stored = saved["meta"]["config"]
    wanted = json.loads(json.dumps(config, default=str))
    differ = sorted(k for k in set(wanted) | set(stored) if wanted.get(k) != stored.get(k))
    if differ:
        k = differ[0]
        raise ValueError(
            f"--resume {str(path)!r}: the run there has {k} = {stored.get(k)!r}, this one {wanted.get(k)!r} "
            f"({len(differ)} setting(s) differ); allowed: the same options as the interrupted run"
        )
    return saved


def resumable(out_dir: str | os.PathLike[str], params: CommonParams | None = None) -> bool:
    """Whether ``out_dir`` holds an unfinished run with a checkpoint (``running``
    after a kill, or ``interrupted``), of ``params`` if given (its config.json
    holds the same values)."""
    from .. import checkpoint

    path = Path(out_dir)
    status_file = path / "status.json"
    if not (status_file.is_file() and (path / checkpoint.FILE).is_file()):
        return False
    try:
        if json.loads(status_file.read_text()).get("status") not in ("running", "interrupted"):
            return False
        if params is None:
            return True
        config = json.loads((path / "config.json").read_text())
    except (OSError, ValueError):
        return False
    wanted = json.loads(json.dumps(dataclasses.asdict(params)))
    return all(config.get(k) == v for k, v in wanted.items())


def run_scene(
    scene: Scene[ParamsT],
    params: ParamsT,
    out_dir: str | os.PathLike[str],
    *,
    setup: Setup | None = None,
    progress: bool = False,
    overwrite: bool = True,
    backend: str = backends.DEFAULT,
    checkpoint_every: float | None = None,
    resume: bool = False,
    paraview: bool = False,
    log: Callable[[str], None] | None = None,
) -> RunResult:
    """Run one scene and write its outputs (the Python API behind ``sphref run``).

    ``setup``: the scene already built from ``params`` by :func:`prepare`
    (so a caller that checked it builds it once); ``None`` prepares it here.
    ``backend``: the right-hand side's implementation
    (:data:`sphref.backends.BACKENDS`; the results agree to round-off).
    ``checkpoint_every``: wall-clock seconds between checkpoints
    (:mod:`sphref.checkpoint`; ``None``: only the final one of an interrupted
    run). ``resume``: continue the interrupted run in ``out_dir`` from its
    checkpoint (same parameters; the outputs end bit-for-bit as those of a run
    never stopped). ``paraview``: also write the snapshots as a VTK time
    series (:mod:`sphref.paraview`). ``log``: where the estimated run time of a
    run longer than a minute is said (default: stderr).

    Raises ``ValueError`` (:class:`sphref.guards.Refused` for a run too big or
    a start state that cannot advance) before writing anything if a parameter
    or the output directory is bad; a blow-up is reported in the result, not
    raised. Ctrl-C stops the run at the next step boundary, writes a final
    checkpoint and ``status.json`` saying ``interrupted``, and raises
    :class:`sphref.interrupt.RunInterrupted` (a ``KeyboardInterrupt``). Any
    other exception during the run leaves ``status.json`` saying ``error``."""
    from .. import checkpoint, interrupt, techniques

    if checkpoint_every is not None:
        _checks.positive("--checkpoint-every", checkpoint_every)
    if setup is None:
        setup = prepare(scene, params)
    path = prepare_out_dir(out_dir, overwrite=overwrite or resume)
    sim = simulation(setup, params, backend=backend)
    _refuse_bad_start_step(scene, sim, params)
    wanted = {**dataclasses.asdict(params), "scene": scene.name, "backend": backend}
    saved = _resumable_checkpoint(path, wanted) if resume else None
    if saved is None:
        after_step, technique_info = techniques.prepare(sim, params, setup.initial_state)
        setup.extra_config.update(technique_info)
        config = {**resolved_config(scene, params, setup), "backend": backend}
    else:  # the relaxation, if any, is in the checkpoint's state already
        after_step, _ = techniques.prepare(sim, dataclasses.replace(params, relax=False), setup.initial_state)
        config = json.loads((path / "config.json").read_text())
    stops, rows, snapshots = run_times(params, setup.start_time)
    est = scene.estimate(params, backend)
    line = None if est is None or saved is not None else guards.announcement(est)
    if line is not None:
        (log or (lambda text: print(text, file=sys.stderr, flush=True)))(f"{scene.name}: {line}")
    writer = RunWriter(
        path,
        config,
        setup.frame,
        snapshot_times=snapshots,
        row_times=rows,
        exact_max_speed=setup.exact_max_speed,
        label=f"{scene.name}: {params.viscous_term}, {params.eos}, dx = {params.dx:g}",
        resume=None if saved is None else checkpoint.writer_state(saved),
    )
    before = 0.0  # wall seconds of the run before this resume
    if saved is not None:
        checkpoint.restore(sim, saved)
        stops = stops[stops > sim.t + 1e-12]
        before = float(saved["meta"].get("wall_seconds", 0.0))
    last_checkpoint = time.monotonic()
    started = time.perf_counter()

    def save_checkpoint(s: Simulation) -> None:
        wall = before + time.perf_counter() - started
        checkpoint.save(path, s, writer.state(s.t), wanted, wall_seconds=wall)

    def maybe_checkpoint(s: Simulation) -> None:
        nonlocal last_checkpoint
        if checkpoint_every is not None and time.monotonic() - last_checkpoint >= checkpoint_every:
            save_checkpoint(s)
            last_checkpoint = time.monotonic()

    try:
        with interrupt.stop_at_step_boundary() as stop:
            result = sim.run(
                params.end_time,
                stops,
                writer.on_output,
                progress=progress,
                after_step=after_step,
                step_end=maybe_checkpoint,
                stop=stop,
            )
    except BaseException as error:  # an error, or a second Ctrl-C mid-step: say so in status.json
        so_far = RunResult(
            sim.t, sim.step_count, None, before + time.perf_counter() - started, dict(sim.timers)
        )
        kind = "interrupted" if isinstance(error, KeyboardInterrupt) else "error"
        try:
            writer.finish(so_far, status=kind, reason=f"{type(error).__name__}: {error}".rstrip(": "))
        except Exception:  # the original error is the one to report
            writer.close()
        raise
    result = dataclasses.replace(result, wall_seconds=before + result.wall_seconds)  # the whole run's
    if result.interrupted:
        save_checkpoint(sim)
        writer.finish(
            result,
            status="interrupted",
            reason=f"Ctrl-C at t={result.t:.6g} (step {result.steps}); resume with --resume {path}",
        )
        raise interrupt.RunInterrupted(result, str(path))
    if paraview:  # before status.json, which is written last
        from .. import paraview as paraview_output

        try:
            paraview_output.write_run(path)
        except Exception as error:
            writer.finish(result, status="error", reason=f"--paraview: {type(error).__name__}: {error}")
            raise
    writer.finish(result)
    (path / checkpoint.FILE).unlink(missing_ok=True)  # a finished run needs no checkpoint
    return result
