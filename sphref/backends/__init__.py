"""Right-hand-side backends: interchangeable implementations of the same
equations (the paper's eqs. 5-6 and the viscous terms,
docs/equations.md#wcsph-equations), chosen by name::

    rhs = backends.right_hand_side("numpy", h, eos, viscous)
    drho, ax, ay = rhs.evaluate(x, y, vx, vy, rho, mass, i, j, uniform_mass=m)

- ``"reference"``: :class:`sphref.equations.RightHandSide`, the plain
  whole-array NumPy transcription of the equations: the one to read, and the
  one the others are checked against (``tests/test_backends.py``);
- ``"numpy"`` (default): :class:`sphref.backends.numpy_tuned.TunedRightHandSide`,
  the same arithmetic in cache-sized chunks with preallocated buffers and
  two worker threads, a few times faster;
- ``"numba"`` (optional, ``pip install 'sphref[fast]'``):
  :class:`sphref.backends.numba_backend.NumbaRightHandSide`, the same
  equations compiled with Numba, with its own cell-list neighbour search
  (:func:`neighbour_list`).

The solver asks a backend for three things beside ``evaluate``, each with a
plain default: its neighbour list (:func:`neighbour_list`), the rates over
that list (:func:`rates`: a backend's ``evaluate_neighbours`` may read the
list in its own form, e.g. the Numba cell list's run starts instead of
``i``) and the leap-frog's array work (:func:`updates`).

A backend is registered in :data:`_FACTORIES` by name with a function
``make(h, eos, viscous, threads) -> object with evaluate(...)``; an optional
backend imports its dependencies inside that function, so that a missing
dependency is reported as one ``ImportError`` line naming the backend.
"""

from __future__ import annotations

from typing import Callable, Protocol

from .. import _checks
from .._types import ArrayLike, FloatArray, IndexArray
from ..eos import EquationOfState
from ..neighbours import NeighbourList
from ..viscosity import ViscousTerm

#: The default backend.
DEFAULT = "numpy"


class RightHandSideBackend(Protocol):
    """The interface every backend shares: the rates of the half pair list."""

    #: worker threads the backend uses (1 when it has none)
    threads: int

    def evaluate(
        self,
        x: FloatArray,
        y: FloatArray,
        vx: FloatArray,
        vy: FloatArray,
        rho: FloatArray,
        mass: FloatArray,
        i: IndexArray,
        j: IndexArray,
        *,
        uniform_mass: float | None = None,
    ) -> tuple[FloatArray, FloatArray, FloatArray]:
        """``(drho_dt, ax, ay)`` of every particle from the sorted half pair
        list ``(i, j)``; ``uniform_mass``: the common mass when all particles
        have it (a backend may use it, or always use ``mass``)."""
        ...


#: ``make(h, eos, viscous, threads)``: the signature of a backend's factory
_Factory = Callable[[float, EquationOfState, ViscousTerm | None, int | None], RightHandSideBackend]


def _numpy(
    h: float, eos: EquationOfState, viscous: ViscousTerm | None, threads: int | None
) -> RightHandSideBackend:
    from .numpy_tuned import TunedRightHandSide

    return TunedRightHandSide(h, eos, viscous, threads=threads)


def _reference(
    h: float, eos: EquationOfState, viscous: ViscousTerm | None, threads: int | None
) -> RightHandSideBackend:
    from ..equations import RightHandSide

    return RightHandSide(h, eos, viscous)  # single-threaded: threads does not apply


def _numba(
    h: float, eos: EquationOfState, viscous: ViscousTerm | None, threads: int | None
) -> RightHandSideBackend:
    try:
        from .numba_backend import NumbaRightHandSide
    except ImportError as error:
        raise ImportError(f"{error} (install it with: pip install 'sphref[fast]')") from None
    return NumbaRightHandSide(h, eos, viscous, threads=threads)


#: name -> factory; add a backend here (and to :data:`BACKENDS`).
_FACTORIES: dict[str, _Factory] = {"numpy": _numpy, "reference": _reference, "numba": _numba}

#: The names :func:`right_hand_side` accepts.
BACKENDS = tuple(_FACTORIES)


def right_hand_side(
    backend: str, h: float, eos: EquationOfState, viscous: ViscousTerm | None, *, threads: int | None = None
) -> RightHandSideBackend:
    """The right-hand side of backend ``backend`` (one of :data:`BACKENDS`)
    for smoothing length ``h``, the EOS and the viscous term (``None``:
    inviscid). ``threads``: worker threads where the backend has them (the
    results never depend on it). Raises ``ValueError`` for an unknown name and
    ``ImportError`` (one line) when an optional backend cannot be loaded."""
    if backend not in _FACTORIES:
        raise ValueError(f"backend must be one of {', '.join(map(repr, BACKENDS))}; got {backend!r}")
    if threads is not None and not _checks.is_whole(threads, 1):
        raise ValueError(f"threads must be a whole number >= 1, got {threads!r}")
    try:
        return _FACTORIES[backend](h, eos, viscous, threads)
    except ImportError as error:
        raise ImportError(f"backend {backend!r} is not available: {error}") from None


def require(backend: str) -> None:
    """Raise ``ImportError`` (one line) if backend ``backend`` cannot be loaded
    here (an optional dependency is missing); check it before anything is
    built or written."""
    from ..eos import Linear

    right_hand_side(backend, 1.0, Linear(1.0), None)


def neighbour_list(
    rhs: RightHandSideBackend,
    radius: float,
    skin: float,
    *,
    drop_both: ArrayLike | None = None,
    always_rebuild: bool = False,
) -> NeighbourList:
    """The solver's skinned half list for backend ``rhs``: the backend's own
    (a ``neighbour_list`` method, e.g. the Numba cell list) or else
    :class:`sphref.neighbours.NeighbourList` (the k-d tree). Both keep the
    same pairs, sorted the same way."""
    make = getattr(rhs, "neighbour_list", None)
    if make is not None:
        made: NeighbourList = make(radius, skin, drop_both=drop_both, always_rebuild=always_rebuild)
        return made
    return NeighbourList(radius, skin, drop_both=drop_both, always_rebuild=always_rebuild)


def rates(
    rhs: RightHandSideBackend,
    neighbours: NeighbourList,
    x: FloatArray,
    y: FloatArray,
    vx: FloatArray,
    vy: FloatArray,
    rho: FloatArray,
    mass: FloatArray,
    *,
    uniform_mass: float | None = None,
    out: tuple[FloatArray, FloatArray, FloatArray] | None = None,
) -> tuple[FloatArray, FloatArray, FloatArray]:
    """``(drho_dt, ax, ay)`` of backend ``rhs`` over the solver's list
    ``neighbours``: through the backend's own ``evaluate_neighbours`` where it
    has one (the Numba backend reads its cell list as it is kept, without
    ``i``), else ``rhs.evaluate`` with the list's ``(i, j)``.

    ``out``: three float64 arrays of length N to hold the rates (returned).
    A backend's ``evaluate_neighbours`` takes ``out`` and writes into them
    directly, so no second set of rate arrays is made; ``rhs.evaluate``'s
    results are copied in."""
    own = getattr(rhs, "evaluate_neighbours", None)
    if own is not None:
        found: tuple[FloatArray, FloatArray, FloatArray] = own(
            x, y, vx, vy, rho, mass, neighbours, uniform_mass=uniform_mass, out=out
        )
        return found
    rates = rhs.evaluate(x, y, vx, vy, rho, mass, neighbours.i, neighbours.j, uniform_mass=uniform_mass)
    if out is None:
        return rates
    for target, value in zip(out, rates, strict=True):
        target[...] = value
    return out


class ArrayUpdates(Protocol):
    """The leap-frog's per-step array work (:mod:`sphref.integrator`'s
    functions of the same names): what a backend may bring compiled. Each
    gives the same bits as :mod:`sphref.integrator`; a backend's
    ``kick_drift_predict`` may return ``vx``, ``vy``, ``rho`` themselves as
    the halves, updated in place like ``x`` and ``y``, and predictions that
    its next call overwrites (the Numba backend's do: no arrays made per
    step). A backend's may also have
    ``clearly_sound(particles, limits) -> bool``: ``True`` only when none of
    :meth:`sphref.solver.Simulation.check`'s tests can fire (the check then
    ends there; otherwise it runs as written)."""

    def max_squared_norm(self, u: FloatArray, v: FloatArray) -> float: ...

    def kick_drift_predict(
        self,
        x: FloatArray,
        y: FloatArray,
        vx: FloatArray,
        vy: FloatArray,
        rho: FloatArray,
        ax: FloatArray,
        ay: FloatArray,
        drho: FloatArray,
        dt: float,
    ) -> tuple[tuple[FloatArray, FloatArray, FloatArray], tuple[FloatArray, FloatArray, FloatArray]]: ...

    def final_kick(
        self,
        halves: tuple[FloatArray, FloatArray, FloatArray],
        rates: tuple[FloatArray, FloatArray, FloatArray],
        dt: float,
    ) -> tuple[FloatArray, FloatArray, FloatArray]: ...


def updates(rhs: RightHandSideBackend) -> ArrayUpdates:
    """The leap-frog's array updates for backend ``rhs``: its own
    (an ``updates`` attribute, e.g. the Numba backend's compiled loops) or
    else :mod:`sphref.integrator`'s NumPy functions."""
    from .. import integrator

    own: ArrayUpdates | None = getattr(rhs, "updates", None)
    if own is not None:
        return own
    return integrator  # a module with these four functions: it satisfies the protocol
