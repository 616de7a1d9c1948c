"""The compiled loops of the Numba backend (:mod:`sphref.backends.numba_backend`):
the cell-list neighbour search, the right-hand side over a half pair list
and the leap-frog's array work.

Imported only when the ``numba`` backend is chosen (``pip install
'sphref[fast]'``).

**The physics is the physics layer's own.** No formula is written here: the
pair loop calls :func:`sphref.pairs.with_kernel`, the kernel's ``value``,
:func:`sphref.equations.continuity_pair`,
:func:`sphref.equations.pressure_pair`, :func:`sphref.equations.viscous_pair`
(or :func:`sphref.equations.weighted_viscous_pair`, with the wall viscosity
off) and :func:`sphref.equations.p_over_rho2`, and the updates call
:mod:`sphref.leapfrog`, each compiled as scalar code from the same Python
function that NumPy runs on arrays (:func:`compile_physics` registers them
with Numba). A kernel, a viscous term and an EOS are ``NamedTuple`` s of
constants; Numba carries them into the loop as plain structs and compiles
their methods (:data:`PHYSICS_METHODS`: the kernel's ``value``,
``gradient_factor``, ..., a term's ``pair_term``, an EOS's ``pressure``) for
their types, so a new kernel or term runs here with no change to this file.
The Gaussian's ``exp`` is compiled as :func:`sphref.kernel.series_exp`, the
kernel's own compiled evaluation (a polynomial the compiler vectorises; its
error against ``numpy.exp`` is measured by ``tests/test_kernel.py``).

**Compile cache.** Every function is compiled on first use, for the
types it meets: only the kernel, term and EOS a run uses.
:func:`entry_points` lists what a run's steps call, so that the backend
compiles it all before the first step (the fixed-type loops in a second
process, :func:`compile_fixed_loops`) and :func:`is_ready` tells whether the
cache holds it already. The loops whose
machine code holds physics are made by :func:`physics_loops` with the hash
of the physics layer's source files (:data:`PHYSICS_STAMP`) in their
closure, so that Numba's on-disk cache, keyed by this file, is still
invalidated when a formula changes. Each is compiled for the types of its
physics arguments when first called with them, so a run compiles only the
(kernel, term, EOS) it uses. Their cache holds the kernels, terms and EOS
of :mod:`sphref` only: one defined elsewhere (a test, a notebook, a user's
module) is compiled in every process (seconds) and never written to the
cache, whose index every process reads.

Thread safety and determinism: see :mod:`sphref.backends.numba_backend`.
"""

from __future__ import annotations

import hashlib
import os
from concurrent.futures import ThreadPoolExecutor
from pathlib import Path
from types import FunctionType, ModuleType
from typing import Any, Callable, NamedTuple

import numba
import numba.core.caching
import numpy as np
from numba import types
from numba.extending import overload, overload_method, register_jitable

from .. import eos as eos_module
from .. import equations, kernel, leapfrog, pairs, viscosity

# -- the physics layer, compiled ---------------------------------------------------------

#: floating-point liberties of the pair loop: fused multiply-adds only (no
#: reassociation: every sum keeps its order, so the bits do not depend on
#: the thread count)
PAIR_LOOP_MATH = {"contract"}

#: the physics functions the loops call, compiled from their Python source.
#: Each is inlined into its caller's code before compilation (Numba IR), so
#: it is compiled with the caller's floating-point options: fused
#: multiply-adds in the pair loop, none in the state rows and the leap-frog
#: (the bits of the NumPy backends there). Inlined, a formula's arithmetic is
#: the same machine code whether the loop was compiled in this process or
#: loaded from the cache (a separately compiled callee left the fusing of its
#: multiplies and adds to LLVM's inlining, which differed between the two).
PHYSICS_FUNCTIONS: tuple[Callable[..., Any], ...] = (
    kernel.series_exp,
    kernel._scaled_distance,
    pairs.squared_length,
    pairs.minimum_image,
    pairs.separation,
    pairs.with_kernel,
    viscosity.v_dot_r,
    viscosity.safe_r2,
    equations.continuity_pair,
    equations.pressure_pair,
    equations.viscous_pair,
    equations.weighted_viscous_pair,
    equations.p_over_rho2,
    eos_module.whole_power,
    leapfrog.half_kick,
    leapfrog.drift,
    leapfrog.wrap,
)

#: the methods of the physics ``NamedTuple`` s the loops call, with their
#: number of arguments (a viscous term's ``pair_term(pair)``, an EOS's
#: ``pressure(density)``, a kernel's ``value(r2, h)``,
#: ``gradient_factor(r2, w, h)``, ...), inlined likewise
PHYSICS_METHODS: dict[str, int] = {
    "pair_term": 1,
    "pressure": 1,
    "support_radius": 1,
    "normalisation": 1,
    "value": 2,
    "gradient_factor": 3,
    "hessian_factor": 3,
}

#: the source files of the physics the compiled loops hold
PHYSICS_SOURCES = tuple(
    Path(module.__file__)  # type: ignore[arg-type]  # every module here has a file
    for module in (kernel, pairs, viscosity, equations, eos_module, leapfrog)
)

#: a hash of :data:`PHYSICS_SOURCES` (see the module docstring: the compile cache's key)
PHYSICS_STAMP = hashlib.sha256(b"".join(path.read_bytes() for path in PHYSICS_SOURCES)).hexdigest()

#: the plain Python functions registered with Numba so far (those of
#: :data:`PHYSICS_FUNCTIONS`, then the helpers a method calls)
_registered: set[Any] = set()

#: modules whose functions Numba types itself (never registered as helpers)
_NUMBA_TYPED_MODULES = ("numpy", "math", "numba", "cmath", "builtins")


def _register_helpers(function: Any) -> None:
    """Register with Numba (``register_jitable``, inlined) every plain Python
    function that ``function`` calls by a global name or as ``module.name``
    (a helper of a term's formula, in its own module or another), and the
    helpers those call, so that a formula compiles with its helpers as they
    are: no list to add them to. Functions of NumPy, ``math`` and Numba are
    left to Numba's own typing."""
    code = getattr(function, "__code__", None)
    if code is None:
        return
    scope = function.__globals__
    found = []
    for name in code.co_names:
        value = scope.get(name)
        if isinstance(value, ModuleType):
            if value.__name__.split(".")[0] in _NUMBA_TYPED_MODULES:
                continue
            found += [getattr(value, attr) for attr in code.co_names if hasattr(value, attr)]
        else:
            found.append(value)
    for helper in found:
        if not isinstance(helper, FunctionType) or helper in _registered:
            continue
        if (helper.__module__ or "").split(".")[0] in _NUMBA_TYPED_MODULES:
            continue
        _registered.add(helper)
        register_jitable(inline="always")(helper)
        _register_helpers(helper)


def _method_of(self: Any, name: str) -> Any:
    """The method ``name`` of the ``NamedTuple`` type ``self``'s class, its
    helpers registered with Numba (:func:`_register_helpers`), or ``None``
    when the class has no such method."""
    method = getattr(getattr(self, "instance_class", None), name, None)
    if method is None:
        return None
    if method not in _registered:
        _registered.add(method)
        _register_helpers(method)
    return method


def _method_overload(name: str, arity: int) -> None:
    """Compile ``x.name(...)`` of ``arity`` arguments (1 to 3) for any
    ``NamedTuple`` ``x`` whose class has a method ``name``: the method's own
    Python source, for that class, inlined into the caller (one level: the
    method itself is the overload's implementation, whatever its argument
    names, hence ``strict=False``). Numba types an overload by its
    signature, hence one typer per arity."""

    def typer_1(self: Any, a: Any) -> Any:
        return _method_of(self, name)

    def typer_2(self: Any, a: Any, b: Any) -> Any:
        return _method_of(self, name)

    def typer_3(self: Any, a: Any, b: Any, c: Any) -> Any:
        return _method_of(self, name)

    typers: dict[int, Callable[..., Any]] = {1: typer_1, 2: typer_2, 3: typer_3}
    typer = typers[arity]
    # strict: Numba's keyword, passed on to its overload (its stub omits it)
    overload_method(types.BaseNamedTuple, name, inline="always", strict=False)(typer)  # type: ignore[call-arg]


def compile_physics() -> None:
    """Register the physics layer with Numba: :data:`PHYSICS_FUNCTIONS` and
    :data:`PHYSICS_METHODS` compile from their source, and ``kernel.exp`` as
    ``kernel.series_exp``. Done once, at import."""
    for function in PHYSICS_FUNCTIONS:
        _registered.add(function)
        register_jitable(inline="always")(function)
    for name, arity in PHYSICS_METHODS.items():
        _method_overload(name, arity)

    @overload(kernel.exp, inline="always", strict=False)
    def _exp(x: Any) -> Any:
        return kernel.series_exp


compile_physics()


@numba.njit(nogil=True, fastmath=PAIR_LOOP_MATH)
def exp_block(x: np.ndarray, out: np.ndarray) -> None:  # pragma: no cover - compiled
    """``out[k] = kernel.exp(x[k])`` as the pair loop compiles it, with its
    floating-point options (for the accuracy test)."""
    for k in range(x.shape[0]):
        out[k] = kernel.exp(x[k])


# -- the parallel loops: compiled loops over parts of a range, on threads ------------------

#: the worker threads of :func:`in_parts`, one pool per process and size
#: (a forked child makes its own: a pool's threads do not survive a fork)
_pools: dict[tuple[int, int], ThreadPoolExecutor] = {}


def _pool(workers: int) -> ThreadPoolExecutor:
    """This process's pool of ``workers`` threads (made on first use)."""
    key = (os.getpid(), workers)
    pool = _pools.get(key)
    if pool is None:
        pool = _pools[key] = ThreadPoolExecutor(max_workers=workers, thread_name_prefix="sphref-numba")
    return pool


def in_parts(threads: int, loop: Any, count: int, *args: Any) -> None:
    """``loop(lo, hi, *args)`` over ``0 <= k < count`` cut into ``threads``
    contiguous parts of equal size (at most ``count``), run at once: the
    calling thread takes the first part, worker threads the others.

    ``loop`` is a compiled loop that releases the GIL (``nogil``) and whose
    parts write to different places, so the result does not depend on
    ``threads``. Why threads and not Numba's ``parallel=True``: each of
    its parallel loops costs a first run about a second more to compile
    (benchmarks/SOLVER_RESULTS.md), while a part here starts in some tens of
    microseconds, small against a step's loops at the sizes that use more
    than one thread. Idle workers sleep."""
    parts = max(1, min(threads, count))
    if parts == 1:
        loop(0, count, *args)
        return
    cuts = [count * t // parts for t in range(parts + 1)]
    pool = _pool(parts - 1)
    futures = [pool.submit(loop, cuts[t], cuts[t + 1], *args) for t in range(1, parts)]
    try:
        loop(cuts[0], cuts[1], *args)
    finally:  # the others write into the same arrays: wait for them whatever happens here
        for future in futures:
            future.result()


# -- the cell-list neighbour search ---------------------------------------------------


#: cells per reach: cells of side ``reach / CELLS_PER_REACH`` (a hair more),
#: searched ``CELLS_PER_REACH`` cells each way. With 2, the 5 x 5 cells hold
#: 6.25 reach^2 of candidates against 9 reach^2 for 3 x 3 cells of side reach.
CELLS_PER_REACH = 2


@numba.njit(cache=True, nogil=True)
def _cells(
    x: np.ndarray, y: np.ndarray, side: float, x_min: float, x_length: float, y_min: float, y_length: float
) -> tuple[np.ndarray, np.ndarray, int, int, float, float, float, float]:  # pragma: no cover - compiled
    """Bin the particles into cells of side at least ``side``: the particles
    sorted by cell (ascending index within a cell: a counting sort), each
    cell's start in that order (both 32-bit: the caller checks ``n <
    2^31``), the grid's size, origin and cell sides. Along a direction that
    is not periodic (length 0) the grid starts at the smallest coordinate
    with cells of side ``side``; along a periodic one it covers the period
    ``[min, min + length)`` with a whole number of cells, each at least
    ``side`` wide. :func:`_cell_of` gives a particle's cell."""
    n = x.shape[0]
    periodic_x, periodic_y = x_length > 0.0, y_length > 0.0
    x0, x1, y0, y1 = x[0], x[0], y[0], y[0]
    for p in range(1, n):
        x0, x1 = min(x0, x[p]), max(x1, x[p])
        y0, y1 = min(y0, y[p]), max(y1, y[p])
    if periodic_x:
        x0, nx = x_min, max(int(x_length / side), 1)
        side_x = x_length / nx
    else:
        side_x, nx = side, int((x1 - x0) / side) + 1
    if periodic_y:
        y0, ny = y_min, max(int(y_length / side), 1)
        side_y = y_length / ny
    else:
        side_y, ny = side, int((y1 - y0) / side) + 1
    cell = np.empty(n, dtype=np.int64)
    for p in range(n):
        cx, cy = _cell_of(x[p], y[p], x0, y0, side_x, side_y, nx, ny, periodic_x, periodic_y)
        cell[p] = cy * nx + cx
    start = np.zeros(nx * ny + 1, dtype=np.int32)  # < n < 2^31
    for p in range(n):
        start[cell[p] + 1] += 1
    for c in range(nx * ny):
        start[c + 1] += start[c]
    fill = start[:-1].copy()
    order = np.empty(n, dtype=np.int32)
    for p in range(n):
        order[fill[cell[p]]] = p
        fill[cell[p]] += 1
    return order, start, nx, ny, x0, y0, side_x, side_y


@numba.njit(cache=True, nogil=True, inline="always")
def _cell_index(value: float, origin: float, side: float, n: int, periodic: bool) -> int:  # pragma: no cover
    """The cell of a coordinate along one direction: in a periodic direction
    taken modulo the ``n`` cells of the period (any coordinate, also one
    outside it), else clipped to the last cell."""
    if periodic:
        return int(np.floor((value - origin) / side)) % n
    return min(int((value - origin) / side), n - 1)


@numba.njit(cache=True, nogil=True, inline="always")
def _cell_of(
    xp: float,
    yp: float,
    x0: float,
    y0: float,
    side_x: float,
    side_y: float,
    nx: int,
    ny: int,
    periodic_x: bool,
    periodic_y: bool,
) -> tuple[int, int]:  # pragma: no cover - compiled
    """Column and row of the cell holding the point ``(xp, yp)``."""
    return _cell_index(xp, x0, side_x, nx, periodic_x), _cell_index(yp, y0, side_y, ny, periodic_y)


@numba.njit(cache=True, nogil=True, inline="always")
def _span(c: int, n: int, periodic: bool) -> tuple[int, int]:  # pragma: no cover - compiled
    """``(first, count)`` of the cells within :data:`CELLS_PER_REACH` of cell
    ``c`` along one direction of ``n`` cells (taken modulo ``n`` when
    ``periodic``: every cell once when the period holds fewer than ``2
    CELLS_PER_REACH + 1``)."""
    span = CELLS_PER_REACH
    if periodic:
        if n < 2 * span + 1:
            return 0, n
        return c - span, 2 * span + 1
    first = max(c - span, 0)
    return first, min(c + span, n - 1) - first + 1


@numba.njit(cache=True, nogil=True, inline="always")
def _partners(
    r: int,
    xs: np.ndarray,
    ys: np.ndarray,
    reach2: float,
    drop: np.ndarray,
    start: np.ndarray,
    nx: int,
    ny: int,
    x0: float,
    y0: float,
    side: float,
    out: np.ndarray,
    write: bool,
) -> int:  # pragma: no cover - compiled
    """Partners ``s > r`` of the particle of rank ``r`` in the cell order
    (``xs``, ``ys``, ``drop``: the positions and the boundary flags in that
    order) within ``reach`` (not both in ``drop``); written ascending into
    ``out`` when ``write``. Returns their number. The test is the one of
    :mod:`sphref.neighbours`: ``(x_a - x_b)^2 + (y_a - y_b)^2 <= reach^2``.
    A box without periods: the cells are squares of side ``side``.

    Ranks follow the cells row by row, so a partner of higher rank lies in
    ``r``'s own row of cells after it, or in the :data:`CELLS_PER_REACH`
    rows above: each row's cells are one contiguous range of ranks, read in
    ascending order (no test of the index, no sort of the partners)."""
    xr, yr = xs[r], ys[r]
    cx, cy = _cell_of(xr, yr, x0, y0, side, side, nx, ny, False, False)
    drop_r = drop[r]
    count = 0
    span = CELLS_PER_REACH
    first_column = max(cx - span, 0)
    last_column = min(cx + span, nx - 1)
    for qy in range(cy, min(cy + span + 1, ny)):
        row = qy * nx
        first = r + 1 if qy == cy else start[row + first_column]
        for s in range(first, start[row + last_column + 1]):
            x_rs = xr - xs[s]
            y_rs = yr - ys[s]
            if x_rs * x_rs + y_rs * y_rs <= reach2:
                if drop_r and drop[s]:
                    continue
                if write:
                    out[count] = s
                count += 1
    return count


@numba.njit(cache=True, nogil=True, inline="always")
def _insert(out: np.ndarray, count: int, s: int) -> int:  # pragma: no cover - compiled
    """Insert ``s`` into the ascending run ``out[:count]``; the new count."""
    k = count
    while k > 0 and out[k - 1] > s:
        out[k] = out[k - 1]
        k -= 1
    out[k] = s
    return count + 1


@numba.njit(cache=True, nogil=True, inline="always")
def _periodic_partners(
    r: int,
    xs: np.ndarray,
    ys: np.ndarray,
    reach2: float,
    drop: np.ndarray,
    start: np.ndarray,
    nx: int,
    ny: int,
    x0: float,
    y0: float,
    side_x: float,
    side_y: float,
    x_length: float,
    y_length: float,
    out: np.ndarray,
    write: bool,
) -> int:  # pragma: no cover - compiled
    """:func:`_partners` in a periodic box: the partners ``s > r`` of rank
    ``r`` in the cells around it, taken modulo the grid along a periodic
    direction (each cell once), the distance test on the minimum-image
    separation (:func:`sphref.pairs.separation`). Across a seam the cells
    are not in rank order, so the ranks are tested (``s > r``) and inserted
    into the ascending run (:func:`_insert`)."""
    xr, yr = xs[r], ys[r]
    periodic_x, periodic_y = x_length > 0.0, y_length > 0.0
    cx, cy = _cell_of(xr, yr, x0, y0, side_x, side_y, nx, ny, periodic_x, periodic_y)
    first_x, count_x = _span(cx, nx, periodic_x)
    first_y, count_y = _span(cy, ny, periodic_y)
    drop_r = drop[r]
    count = 0
    for qy in range(count_y):
        row = ((first_y + qy) % ny) * nx
        for qx in range(count_x):
            c = row + (first_x + qx) % nx
            for s in range(max(start[c], r + 1), start[c + 1]):
                x_rs = pairs.separation(xr, xs[s], x_length)
                y_rs = pairs.separation(yr, ys[s], y_length)
                if x_rs * x_rs + y_rs * y_rs <= reach2:
                    if drop_r and drop[s]:
                        continue
                    if write:
                        count = _insert(out, count, s)
                    else:
                        count += 1
    return count


@numba.njit(cache=True, nogil=True)
def cell_order(
    x: np.ndarray,
    y: np.ndarray,
    reach: float,
    drop_both: np.ndarray,
    x_min: float,
    x_length: float,
    y_min: float,
    y_length: float,
) -> tuple[
    np.ndarray, np.ndarray, int, int, float, float, float, float, np.ndarray, np.ndarray, np.ndarray
]:  # pragma: no cover - compiled
    """The first part of :func:`half_list`: the particles binned into cells
    (:func:`_cells`: ``order``, each cell's ``start``, the grid ``nx, ny,
    x0, y0, side_x, side_y``) and their positions and boundary flags in
    that order (``xs, ys, drop``), for :func:`open_partner_runs` or
    :func:`periodic_partner_runs`."""
    n = x.shape[0]
    # a hair above reach / CELLS_PER_REACH: a partner at the reach is then at
    # most CELLS_PER_REACH cells away, whatever the rounding of the division
    side = reach / CELLS_PER_REACH * (1.0 + 1e-12)
    order, start, nx, ny, x0, y0, side_x, side_y = _cells(x, y, side, x_min, x_length, y_min, y_length)
    xs = np.empty(n)
    ys = np.empty(n)
    drop = np.empty(n, dtype=np.bool_)
    for r in range(n):
        p = order[r]
        xs[r] = x[p]
        ys[r] = y[p]
        drop[r] = drop_both[p]
    return order, start, nx, ny, x0, y0, side_x, side_y, xs, ys, drop


def _partner_runs_of(periodic: bool) -> Any:
    """The compiled partner search of one kind of box, over the ranks ``lo
    <= r < hi``: by :func:`_periodic_partners` (``periodic``) or
    :func:`_partners`. The flag is a constant of the compiled code (the
    other branch is not compiled), so a run compiles only what its box
    needs. (A compiled function in the closure would key Numba's on-disk
    cache by its identity in this process: a new compile in every process.)"""

    @numba.njit(cache=True, nogil=True)
    def partner_runs(
        lo: int,
        hi: int,
        xs: np.ndarray,
        ys: np.ndarray,
        reach2: float,
        drop: np.ndarray,
        start: np.ndarray,
        nx: int,
        ny: int,
        x0: float,
        y0: float,
        side_x: float,
        side_y: float,
        x_length: float,
        y_length: float,
        offsets: np.ndarray,
        j: np.ndarray,
        write: bool,
    ) -> None:  # pragma: no cover - compiled
        """The partners of the ranks ``lo <= r < hi`` (see :func:`half_list`):
        their number into ``offsets[r + 1]`` (``write`` false: the count
        pass), or the partners themselves into ``j[offsets[r]:offsets[r +
        1]]`` (``write``: the fill pass). ``x_length, y_length``: the box's
        periods (both 0 without)."""
        # each pass calls the inlined search with its flag a literal, so each
        # is compiled for that pass alone: half the time of one loop passing
        # ``write`` on (benchmarks/SOLVER_RESULTS.md)
        if write:
            for r in range(lo, hi):
                run = j[offsets[r] : offsets[r + 1]]
                if periodic:
                    _periodic_partners(
                        r, xs, ys, reach2, drop, start, nx, ny, x0, y0,
                        side_x, side_y, x_length, y_length, run, True,
                    )  # fmt: skip
                else:
                    _partners(r, xs, ys, reach2, drop, start, nx, ny, x0, y0, side_x, run, True)
        else:
            for r in range(lo, hi):
                if periodic:
                    offsets[r + 1] = _periodic_partners(
                        r, xs, ys, reach2, drop, start, nx, ny, x0, y0,
                        side_x, side_y, x_length, y_length, j, False,
                    )  # fmt: skip
                else:
                    offsets[r + 1] = _partners(
                        r, xs, ys, reach2, drop, start, nx, ny, x0, y0, side_x, j, False
                    )  # fmt: skip

    return partner_runs


#: the partner search in a box without periods, and in one with a period
open_partner_runs = _partner_runs_of(False)
periodic_partner_runs = _partner_runs_of(True)


def half_list(
    x: np.ndarray,
    y: np.ndarray,
    reach: float,
    drop_both: np.ndarray,
    x_min: float,
    x_length: float,
    y_min: float,
    y_length: float,
    threads: int = 1,
) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """``(order, j, offsets)``: the particles in cell order (``order[r]`` is
    the particle of rank ``r``: by cell, row by row, ascending index within
    a cell) and every pair of ranks ``r < s`` within ``reach`` (not both in
    ``drop_both``), sorted by ``(r, s)``, as the partners ``s`` (int32) of
    each ``r`` in turn and the start of each ``r``'s run (``offsets[n]`` =
    pairs): pair ``k`` has ``r`` for ``offsets[r] <= k < offsets[r + 1]``.
    The pairs are those of :mod:`sphref.neighbours`, the particles renamed
    by their ranks: neighbours in space are near each other in the order.
    ``x_min, x_length, y_min, y_length``: the periodic box
    (:class:`sphref.pairs.Periodic`; lengths 0: not periodic), whose pairs
    across a seam are found through the wrapped cells
    (:func:`_periodic_partners`, compiled in :data:`periodic_partner_runs`;
    without a period :data:`open_partner_runs` runs).

    The cells (:func:`cell_order`, one thread), then two passes over the
    ranks (count, then fill), each cut into ``threads`` parts run in
    parallel (:func:`in_parts`), each rank writing only its own run: no two
    threads write the same place, and the result does not depend on the
    thread count. Memory: the positions and flags in cell order while it
    runs (17 bytes per particle)."""
    periodic = x_length > 0.0 or y_length > 0.0
    runs = periodic_partner_runs if periodic else open_partner_runs
    order, start, nx, ny, x0, y0, side_x, side_y, xs, ys, drop = cell_order(
        x, y, reach, drop_both, x_min, x_length, y_min, y_length
    )
    n = x.shape[0]
    grid = (xs, ys, reach * reach, drop, start, nx, ny, x0, y0, side_x, side_y, x_length, y_length)
    offsets = np.zeros(n + 1, dtype=np.int64)
    in_parts(threads, runs, n, *grid, offsets, np.empty(0, dtype=np.int32), False)
    np.cumsum(offsets, out=offsets)
    # 32-bit indices (the caller checks n < 2^31): half the memory of int64
    j = np.empty(offsets[n], dtype=np.int32)
    in_parts(threads, runs, n, *grid, offsets, j, True)
    return order, j, offsets


@numba.njit(cache=True, nogil=True)
def offsets_of(i: np.ndarray, n: int) -> np.ndarray:  # pragma: no cover - compiled
    """Start of each particle's run in a half list sorted by ``i``."""
    offsets = np.zeros(n + 1, dtype=np.int64)
    for k in range(i.shape[0]):
        offsets[i[k] + 1] += 1
    for a in range(n):
        offsets[a + 1] += offsets[a]
    return offsets


# -- the right-hand side ---------------------------------------------------------------

#: columns of the per-particle state array the pair loop gathers from (one
#: row per particle: a partner's values are read from one place)
STATE_COLUMNS = ("x", "y", "vx", "vy", "rho", "mass", "p_over_rho2", "viscous_weight")

#: particles whose pairs' kernel values are computed in one SIMD loop
PARTICLES_PER_CHUNK = 64


@numba.njit(nogil=True, fastmath=PAIR_LOOP_MATH)
def _kernel_values(
    r2s: np.ndarray, ws: np.ndarray, n_pairs: int, h: float, smoothing: Any
) -> None:  # pragma: no cover - compiled
    """``ws[k] = W(r2s[k])`` for the first ``n_pairs`` pairs (the kernel
    ``smoothing``'s ``value``, zero beyond its support): no branch, so the
    loop compiles to SIMD code (a function of its own: inside the pair loop
    the compiler kept it scalar)."""
    for k in range(n_pairs):
        ws[k] = smoothing.value(r2s[k], h)


@numba.njit(nogil=True, fastmath=PAIR_LOOP_MATH)
def _particle_block(
    lo: int,
    hi: int,
    offsets: np.ndarray,
    j: np.ndarray,
    state: np.ndarray,
    h: float,
    smoothing: Any,
    term: Any,
    weighted: bool,
    out: np.ndarray,
    max_run: int,
    x_length: float,
    y_length: float,
) -> None:  # pragma: no cover - compiled
    """Add the pairs of particles ``lo <= a < hi`` to ``out`` (columns ``d
    rho/dt, ax, ay``; row ``a - lo`` is particle ``a``: the block's own
    buffer): ``a``'s side summed in registers and added once, ``b``'s side
    added pair by pair.

    Chunk by chunk of :data:`PARTICLES_PER_CHUNK` particles: first the
    separations of all the chunk's pairs (a gather), then their kernel values
    (``smoothing``: the kernel) in one loop without branches over contiguous
    buffers (SIMD), then the
    pair terms of :mod:`sphref.equations` (``term``: the viscous term, or
    ``None``; ``weighted``: times the particles' ``viscous_weight`` column,
    :func:`sphref.equations.weighted_viscous_pair`) and the sums.
    ``x_length, y_length``: the periods of the box (0: not periodic), for
    the separations (:func:`sphref.pairs.separation`)."""
    size = PARTICLES_PER_CHUNK * max_run
    x_abs = np.empty(size)
    y_abs = np.empty(size)
    r2s = np.empty(size)
    ws = np.empty(size)
    for c0 in range(lo, hi, PARTICLES_PER_CHUNK):
        c1 = min(c0 + PARTICLES_PER_CHUNK, hi)
        first = offsets[c0]
        n_pairs = offsets[c1] - first
        for a in range(c0, c1):
            xa, ya = state[a, 0], state[a, 1]
            for k in range(offsets[a] - first, offsets[a + 1] - first):
                b = np.uint64(j[first + k])  # unsigned: no negative-index wraparound
                x_ab = pairs.separation(xa, state[b, 0], x_length)  # minimum image when periodic
                y_ab = pairs.separation(ya, state[b, 1], y_length)
                x_abs[k] = x_ab
                y_abs[k] = y_ab
                r2s[k] = pairs.squared_length(x_ab, y_ab)
        _kernel_values(r2s, ws, n_pairs, h, smoothing)
        for a in range(c0, c1):
            vxa, vya, rhoa, ma, pa = state[a, 2], state[a, 3], state[a, 4], state[a, 5], state[a, 6]
            sa = state[a, 7]
            sum_rho = 0.0
            sum_x = 0.0
            sum_y = 0.0
            for k in range(offsets[a] - first, offsets[a + 1] - first):
                w = ws[k]
                if w == 0.0:
                    continue  # in the skin, beyond the support: W = F = H = 0 (sphref.kernel.Kernel)
                b = np.uint64(j[first + k])  # unsigned: no negative-index wraparound
                mb = state[b, 5]
                pair = pairs.with_kernel(
                    x_abs[k],
                    y_abs[k],
                    vxa - state[b, 2],
                    vya - state[b, 3],
                    r2s[k],
                    w,
                    rhoa,
                    state[b, 4],
                    h,
                    ma,
                    mb,
                    smoothing,
                )
                rate = equations.continuity_pair(pair)
                gx, gy = equations.pressure_pair(pair, pa, state[b, 6])
                if term is not None:
                    if weighted:
                        vgx, vgy = equations.weighted_viscous_pair(term, pair, sa, state[b, 7])
                    else:
                        vgx, vgy = equations.viscous_pair(term, pair)
                    gx += vgx
                    gy += vgy
                sum_rho += mb * rate
                sum_x += mb * gx
                sum_y += mb * gy
                out[b - lo, 0] += ma * rate
                out[b - lo, 1] -= ma * gx
                out[b - lo, 2] -= ma * gy
            out[a - lo, 0] += sum_rho
            out[a - lo, 1] += sum_x
            out[a - lo, 2] += sum_y


@numba.njit(cache=True, nogil=True)
def block_ends(
    offsets: np.ndarray, j: np.ndarray, block_starts: np.ndarray
) -> np.ndarray:  # pragma: no cover - compiled
    """One past the furthest particle each block's pairs reach: its own end,
    or its last partner + 1 if that is further (``j`` ascends within a
    particle's run, so the run's last entry is its furthest partner)."""
    n_blocks = block_starts.shape[0] - 1
    ends: np.ndarray = block_starts[1:].copy()
    for k in range(n_blocks):
        for a in range(block_starts[k], block_starts[k + 1]):
            if offsets[a + 1] > offsets[a]:
                ends[k] = max(ends[k], j[offsets[a + 1] - 1] + 1)
    return ends


@numba.njit(cache=True, nogil=True)
def longest_run(offsets: np.ndarray) -> int:  # pragma: no cover - compiled
    """The most partners any particle has in the half list of run starts ``offsets``."""
    longest = 0
    for a in range(offsets.shape[0] - 1):
        longest = max(longest, offsets[a + 1] - offsets[a])
    return longest


@numba.njit(cache=True, nogil=True)
def block_buffer_starts(
    block_starts: np.ndarray, block_ends: np.ndarray
) -> np.ndarray:  # pragma: no cover - compiled
    """First row of each block's buffer in :func:`rates`: block ``k`` covers
    the particles from its start to ``block_ends[k]`` (its own and those of
    the next block its partners reach); ``base[-1]`` rows in all."""
    n_blocks = block_starts.shape[0] - 1
    base = np.zeros(n_blocks + 1, dtype=np.int64)
    for k in range(n_blocks):
        base[k + 1] = base[k] + block_ends[k] - block_starts[k]
    return base


# -- the loops that hold physics, made per physics stamp ---------------------------------


class PhysicsLoops(NamedTuple):
    """The compiled loops that hold physics (see :func:`physics_loops`)."""

    state_rows: Any
    pair_blocks: Any
    kick_drift_predict: Any
    final_kick: Any


def physics_loops(stamp: str, cache: bool) -> PhysicsLoops:
    """The loops that hold physics, compiled with ``stamp``
    (:data:`PHYSICS_STAMP`) in their closure, so that the on-disk cache
    (``cache``) is keyed by the physics' source as well as this file's. Each
    is compiled once per type of its physics arguments: the state rows per
    EOS, the pair blocks per (kernel, viscous term): only what a run uses."""

    # the compiled loops and the module's rates() take the state arrays one by
    # one (Numba compiles arrays, not a record of them): their parameter lists repeat.
    # The state rows run on one thread: in parts they would cost a first run
    # another compiled loop, for a gather that is a few per cent of a step
    @numba.njit(cache=cache, nogil=True)
    def state_rows(
        order: np.ndarray,
        x: np.ndarray,
        y: np.ndarray,
        vx: np.ndarray,
        vy: np.ndarray,
        rho: np.ndarray,
        mass: np.ndarray,
        weight: np.ndarray,
        law: Any,
        state: np.ndarray,
    ) -> None:  # pragma: no cover - compiled
        """Fill ``state`` (``(N, 8)``) with the per-particle inputs of the pair
        loop, row ``r`` for particle ``order[r]`` (the list's order),
        columns :data:`STATE_COLUMNS` (``P / rho^2`` by
        :func:`sphref.equations.p_over_rho2` for the EOS ``law``; the viscous
        weight from ``weight``, or 1 when it is empty)."""
        _ = stamp  # the physics' source hash: part of the compile cache's key
        for r in range(order.shape[0]):
            a = order[r]
            state[r, 0] = x[a]
            state[r, 1] = y[a]
            state[r, 2] = vx[a]
            state[r, 3] = vy[a]
            state[r, 4] = rho[a]
            state[r, 5] = mass[a]
            state[r, 6] = equations.p_over_rho2(law, rho[a])
            state[r, 7] = weight[a] if weight.shape[0] else 1.0

    @numba.njit(cache=cache, nogil=True)
    def pair_blocks(
        lo: int,
        hi: int,
        block_starts: np.ndarray,
        block_ends: np.ndarray,
        offsets: np.ndarray,
        j: np.ndarray,
        state: np.ndarray,
        h: float,
        smoothing: Any,
        term: Any,
        weighted: bool,
        max_run: int,
        buffer: np.ndarray,
        x_length: float,
        y_length: float,
    ) -> None:  # pragma: no cover - compiled
        """The pair loop (:func:`_particle_block`, ``smoothing``: the kernel,
        ``term``: the viscous term or ``None``, ``weighted``: with the viscous
        weights; ``x_length, y_length``: the box's periods) of the blocks
        ``lo <= k < hi``, each into its own rows of ``buffer`` (rows from
        :func:`block_buffer_starts`): the blocks of one part of
        :func:`in_parts`."""
        _ = stamp
        base = block_buffer_starts(block_starts, block_ends)
        for k in range(lo, hi):
            rows = buffer[base[k] : base[k + 1]]
            rows[:, :] = 0.0
            _particle_block(
                block_starts[k],
                block_starts[k + 1],
                offsets,
                j,
                state,
                h,
                smoothing,
                term,
                weighted,
                rows,
                max_run,
                x_length,
                y_length,
            )

    # No fast-math in the updates: each value is computed as NumPy computes it
    # (a multiply, then an add), so these give the bits of the NumPy backends.

    @numba.njit(cache=cache, nogil=True)
    def kick_drift_predict(
        x: np.ndarray,
        y: np.ndarray,
        vx: np.ndarray,
        vy: np.ndarray,
        rho: np.ndarray,
        ax: np.ndarray,
        ay: np.ndarray,
        drho: np.ndarray,
        half_dt: float,
        dt: float,
        predicted: np.ndarray,
        box: Any,
    ) -> None:  # pragma: no cover - compiled
        """:meth:`sphref.backends.base.Backend.kick_drift_predict` in one pass,
        in place: ``vx``, ``vy``, ``rho`` become the half-step values, ``x``,
        ``y`` are drifted (and wrapped into the periodic ``box``), and
        ``predicted`` (``(3, N)``: rows vx*, vy*, rho*) is written, by
        :mod:`sphref.leapfrog`."""
        _ = stamp
        for k in range(x.shape[0]):
            vx_half = leapfrog.half_kick(vx[k], ax[k], half_dt)
            vy_half = leapfrog.half_kick(vy[k], ay[k], half_dt)
            rho_half = leapfrog.half_kick(rho[k], drho[k], half_dt)
            x[k] = leapfrog.wrap(leapfrog.drift(x[k], vx_half, dt), box.x_min, box.x_length)
            y[k] = leapfrog.wrap(leapfrog.drift(y[k], vy_half, dt), box.y_min, box.y_length)
            vx[k] = vx_half
            vy[k] = vy_half
            rho[k] = rho_half
            predicted[0, k] = leapfrog.half_kick(vx_half, ax[k], half_dt)
            predicted[1, k] = leapfrog.half_kick(vy_half, ay[k], half_dt)
            predicted[2, k] = leapfrog.half_kick(rho_half, drho[k], half_dt)

    @numba.njit(cache=cache, nogil=True)
    def final_kick(
        vx: np.ndarray,
        vy: np.ndarray,
        rho: np.ndarray,
        ax: np.ndarray,
        ay: np.ndarray,
        drho: np.ndarray,
        half_dt: float,
    ) -> None:  # pragma: no cover - compiled
        """:meth:`sphref.backends.base.Backend.final_kick` in one pass, in place."""
        _ = stamp
        for k in range(vx.shape[0]):
            vx[k] = leapfrog.half_kick(vx[k], ax[k], half_dt)
            vy[k] = leapfrog.half_kick(vy[k], ay[k], half_dt)
            rho[k] = leapfrog.half_kick(rho[k], drho[k], half_dt)

    return PhysicsLoops(state_rows, pair_blocks, kick_drift_predict, final_kick)


@numba.njit(cache=True, nogil=True)
def block_sums(
    lo: int,
    hi: int,
    block_starts: np.ndarray,
    block_ends: np.ndarray,
    order: np.ndarray,
    buffer: np.ndarray,
    drho: np.ndarray,
    ax: np.ndarray,
    ay: np.ndarray,
) -> None:  # pragma: no cover - compiled
    """Each particle's rate, for the blocks ``lo <= k < hi``: its own
    block's sum plus what the previous block wrote to it, in that order (the
    same bits for any thread count), into ``drho``, ``ax``, ``ay`` at the
    particle ``order[r]`` of each rank ``r``."""
    base = block_buffer_starts(block_starts, block_ends)
    for k in range(lo, hi):
        first, last = block_starts[k], block_starts[k + 1]
        own = base[k]
        for r in range(first, last):
            a = order[r]
            drho[a] = buffer[own + r - first, 0]
            ax[a] = buffer[own + r - first, 1]
            ay[a] = buffer[own + r - first, 2]
        if k > 0:  # what the block before wrote into this one
            before = base[k - 1] - block_starts[k - 1]
            for r in range(first, block_ends[k - 1]):
                a = order[r]
                drho[a] += buffer[before + r, 0]
                ax[a] += buffer[before + r, 1]
                ay[a] += buffer[before + r, 2]


def rates(
    loops: PhysicsLoops,
    threads: int,
    block_starts: np.ndarray,
    block_ends: np.ndarray,
    order: np.ndarray,
    offsets: np.ndarray,
    j: np.ndarray,
    x: np.ndarray,
    y: np.ndarray,
    vx: np.ndarray,
    vy: np.ndarray,
    rho: np.ndarray,
    mass: np.ndarray,
    weight: np.ndarray,
    law: Any,
    term: Any,
    h: float,
    smoothing: Any,
    max_run: int,
    state: np.ndarray,
    buffer: np.ndarray,
    drho: np.ndarray,
    ax: np.ndarray,
    ay: np.ndarray,
    x_length: float = 0.0,
    y_length: float = 0.0,
) -> None:
    """``(d rho/dt, ax, ay)`` over the half list into ``drho``, ``ax``,
    ``ay``; the list (``offsets``, ``j``) is of ranks: rank ``r`` is the
    particle ``order[r]``; ``law``: the EOS, ``term``: the viscous term or
    ``None``, ``smoothing``: the kernel; ``x_length, y_length``: the periods
    of the box (0: not periodic);
    ``weight``: the per-particle viscous weights
    (:func:`sphref.equations.viscous_weights`), empty for all 1.

    Three compiled passes: the state rows (``state``, ``(N, 8)``, a work
    array; one thread), then, each over the blocks cut into ``threads``
    parts (:func:`in_parts`), the pairs and the sums. Block ``k``
    holds the particles ``block_starts[k] <= a < block_starts[k+1]`` and
    writes only to particles below ``block_ends[k]`` (its furthest partner;
    the caller checks that it is not past ``block_starts[k+2]``), into its
    own rows of ``buffer`` (``(rows, 3)``), so no two threads write the same
    number; each particle's rate is then its own block's sum plus what the
    previous block wrote to it, in that order: the same bits for any thread
    count."""
    loops.state_rows(order, x, y, vx, vy, rho, mass, weight, law, state)
    weighted = weight.shape[0] > 0
    n_blocks = block_starts.shape[0] - 1
    in_parts(
        threads,
        loops.pair_blocks,
        n_blocks,
        block_starts,
        block_ends,
        offsets,
        j,
        state,
        h,
        smoothing,
        term,
        weighted,
        max_run,
        buffer,
        x_length,
        y_length,
    )
    in_parts(threads, block_sums, n_blocks, block_starts, block_ends, order, buffer, drho, ax, ay)


# -- the blow-up check's reductions ------------------------------------------------------

#: fixed blocks of the reductions (the order of a sum does not depend on the threads)
REDUCTION_BLOCKS = 16


@numba.njit(cache=True, nogil=True, inline="always")
def _larger(top: float, value: float) -> float:  # pragma: no cover - compiled
    """``max(top, value)`` for a ``value`` that is not NaN (the callers count
    the NaNs apart)."""
    return value if value > top else top


@numba.njit(cache=True, nogil=True, inline="always")
def _non_finite(value: float) -> int:  # pragma: no cover - compiled
    """1 for NaN or +-inf, else 0 (``value - value`` is NaN exactly then)."""
    return 0 if value - value == 0.0 else 1


@numba.njit(cache=True, nogil=True)
def _max_squared(
    u: np.ndarray, v: np.ndarray, u0: np.ndarray, v0: np.ndarray, relative: bool
) -> float:  # pragma: no cover - compiled
    """``max_k (du_k^2 + dv_k^2)`` with ``du = u - u0`` if ``relative``, else
    ``u`` (``dv`` likewise); NaN if any term is NaN (as ``np.max``), 0 when
    empty. A maximum does not depend on the order: exact."""
    top = -np.inf
    nans = 0
    for k in range(u.shape[0]):
        du = u[k] - u0[k] if relative else u[k]
        dv = v[k] - v0[k] if relative else v[k]
        s = du * du + dv * dv
        nans += s != s
        top = _larger(top, s)
    if nans > 0:
        return np.nan
    return top if u.shape[0] > 0 else 0.0


@numba.njit(cache=True, nogil=True)
def max_squared_norm(u: np.ndarray, v: np.ndarray) -> float:  # pragma: no cover - compiled
    """``max_k (u_k^2 + v_k^2)``, as :func:`sphref.integrator.max_squared_norm`."""
    return _max_squared(u, v, u, v, False)


@numba.njit(cache=True, nogil=True)
def max_squared_displacement(
    x: np.ndarray, y: np.ndarray, x_built: np.ndarray, y_built: np.ndarray
) -> float:  # pragma: no cover - compiled
    """``max_k ((x_k - x_built_k)^2 + (y_k - y_built_k)^2)``, as
    :meth:`sphref.neighbours.NeighbourList.needs_rebuild` computes it."""
    return _max_squared(x, y, x_built, y_built, True)


@numba.njit(cache=True, nogil=True)
def max_squared_periodic_displacement(
    x: np.ndarray, y: np.ndarray, x_built: np.ndarray, y_built: np.ndarray, x_length: float, y_length: float
) -> float:  # pragma: no cover - compiled
    """:func:`max_squared_displacement` in a periodic box: each displacement
    the minimum image (:func:`sphref.pairs.separation`; lengths 0: not
    periodic), NaN if any is NaN."""
    top = -np.inf
    nans = 0
    for k in range(x.shape[0]):
        du = pairs.separation(x[k], x_built[k], x_length)
        dv = pairs.separation(y[k], y_built[k], y_length)
        s = du * du + dv * dv
        nans += s != s
        top = _larger(top, s)
    if nans > 0:
        return np.nan
    return top if x.shape[0] > 0 else 0.0


@numba.njit(cache=True, nogil=True)
def state_summary(
    x: np.ndarray,
    y: np.ndarray,
    vx: np.ndarray,
    vy: np.ndarray,
    rho: np.ndarray,
    mass: np.ndarray,
    is_boundary: np.ndarray,
) -> np.ndarray:  # pragma: no cover - compiled
    """One pass over the state for the blow-up check: ``[non-finite values,
    max |value| over x, y, vx, vy, rho, min and max fluid rho, min x, max x,
    min y, max y, fluid sum m |v|^2]`` (the sum in fixed blocks; the extremes
    over the finite values)."""
    n = x.shape[0]
    n_blocks = max(1, min(REDUCTION_BLOCKS, n))
    part = np.zeros((n_blocks, 9))
    for m in range(n_blocks):
        bad = 0
        biggest = 0.0
        rho_lo, rho_hi = np.inf, -np.inf
        x_lo, x_hi, y_lo, y_hi = np.inf, -np.inf, np.inf, -np.inf
        energy = 0.0
        for k in range(n * m // n_blocks, n * (m + 1) // n_blocks):
            xk, yk, vxk, vyk, rhok = x[k], y[k], vx[k], vy[k], rho[k]
            bad += _non_finite(xk) + _non_finite(yk) + _non_finite(vxk) + _non_finite(vyk) + _non_finite(rhok)
            biggest = _larger(biggest, abs(xk))
            biggest = _larger(biggest, abs(yk))
            biggest = _larger(biggest, abs(vxk))
            biggest = _larger(biggest, abs(vyk))
            biggest = _larger(biggest, abs(rhok))
            x_lo = -_larger(-x_lo, -xk)
            x_hi = _larger(x_hi, xk)
            y_lo = -_larger(-y_lo, -yk)
            y_hi = _larger(y_hi, yk)
            fluid = 0.0 if is_boundary[k] else 1.0
            rho_lo = rho_lo if is_boundary[k] else -_larger(-rho_lo, -rhok)
            rho_hi = rho_hi if is_boundary[k] else _larger(rho_hi, rhok)
            energy += fluid * (mass[k] * (vxk * vxk + vyk * vyk))
        part[m, 0] = bad
        part[m, 1] = biggest
        part[m, 2] = rho_lo
        part[m, 3] = rho_hi
        part[m, 4] = x_lo
        part[m, 5] = x_hi
        part[m, 6] = y_lo
        part[m, 7] = y_hi
        part[m, 8] = energy
    # the blocks' parts, in block order: a sum for the counts and the energy,
    # the largest (column 1, 3, 5, 7) or the smallest (2, 4, 6) of the extremes
    out: np.ndarray = part[0].copy()
    for m in range(1, n_blocks):
        out[0] += part[m, 0]
        for c in range(1, 8):
            out[c] = _larger(out[c], part[m, c]) if c % 2 else -_larger(-out[c], -part[m, c])
        out[8] += part[m, 8]
    return out


# -- compiling what a run uses, before it starts -------------------------------------------


class EntryPoint(NamedTuple):
    """One compiled loop a run calls, with arguments of the types the run
    passes (a few particles): calling it compiles, or loads from the cache,
    the machine code the run will use."""

    name: str
    function: Any
    args: tuple[Any, ...]

    def compile(self) -> None:
        """Compile (or load from the on-disk cache) the machine code for
        :attr:`args`' types without running it."""
        self.function.compile(tuple(self.function.typeof_pyval(a) for a in self.args))


#: the loops that hold no physics: their types never change, so a second
#: process can compile them into the on-disk cache while this one compiles
#: the physics loops (:func:`compile_fixed_loops`)
PLAIN_LOOPS = (
    "cell_order",
    "open_partner_runs",
    "periodic_partner_runs",
    "longest_run",
    "block_ends",
    "block_sums",
    "max_squared_norm",
    "max_squared_displacement",
    "max_squared_periodic_displacement",
    "state_summary",
)


def entry_points(
    loops: PhysicsLoops | None,
    law: Any,
    term: Any,
    smoothing: Any,
    h: float,
    box: pairs.Periodic = pairs.NOT_PERIODIC,
) -> list[EntryPoint]:
    """Every compiled loop of a run's step, with two particles' worth of
    consistent arguments of the run's types (float64 and int64 arrays, C
    order; the list's partners int32; the box's bounds float64): the plain
    loops (:data:`PLAIN_LOOPS`; the periodic displacement only when ``box``
    has a periodic direction), then, given ``loops``, those that hold
    physics for the EOS ``law``, the viscous term ``term`` (or ``None``) and
    the kernel ``smoothing``: the neighbour search of ``box``'s kind
    (:data:`open_partner_runs` or :data:`periodic_partner_runs`)."""
    n = 2
    bounds = tuple(float(v) for v in box)
    x = np.array([0.0, 0.5 * h])
    zeros = np.zeros(n)
    rho = np.ones(n)
    starts = np.array([0, n], dtype=np.int64)
    offsets = np.array([0, 1, 1], dtype=np.int64)
    j = np.array([1], dtype=np.int32)
    order = np.arange(n, dtype=np.int32)
    ends = np.array([n], dtype=np.int64)
    buffer = np.zeros((n, 3))
    flags = np.zeros(n, dtype=bool)
    # the arguments of a partner search: as cell_order gives them for one cell
    grid = (x, zeros, float(h * h), flags, np.array([0, n], dtype=np.int32), 1, 1, 0.0, 0.0, 1.0, 1.0)
    periods = (float(box.x_length), float(box.y_length))
    partners = (0, n, *grid, *periods, np.zeros(n + 1, dtype=np.int64), j[:0], False)
    points = [
        EntryPoint("cell_order", cell_order, (x, zeros, 1.0 * h, flags, *bounds)),
        (
            EntryPoint("periodic_partner_runs", periodic_partner_runs, partners)
            if box.any
            else EntryPoint("open_partner_runs", open_partner_runs, partners)
        ),
        EntryPoint("longest_run", longest_run, (offsets,)),
        EntryPoint("block_ends", block_ends, (offsets, j, starts)),
        EntryPoint(
            "block_sums",
            block_sums,
            (0, 1, starts, ends, order, buffer, zeros.copy(), zeros.copy(), zeros.copy()),
        ),
        EntryPoint("max_squared_norm", max_squared_norm, (x, zeros)),
        EntryPoint("max_squared_displacement", max_squared_displacement, (x, zeros, x, zeros)),
        EntryPoint("state_summary", state_summary, (x, zeros, zeros, zeros, rho, rho, flags)),
    ]
    if box.any:
        periodic_displacement = (x, zeros, x, zeros, 0.0, 0.0)
        points.append(
            EntryPoint(
                "max_squared_periodic_displacement", max_squared_periodic_displacement, periodic_displacement
            )
        )
    if loops is None:
        return points
    state = np.zeros((n, len(STATE_COLUMNS)))
    state[:, 1] = x
    state[:, 4:6] = 1.0
    no_weights = np.empty(0)
    predicted = np.zeros((3, n))
    dt = 1e-3
    return points + [
        EntryPoint(
            "state_rows",
            loops.state_rows,
            (order, x, zeros, zeros, zeros, rho, rho, no_weights, law, state.copy()),
        ),
        EntryPoint(
            "pair_blocks",
            loops.pair_blocks,
            (
                0,
                1,
                starts,
                ends,
                offsets,
                j,
                state,
                float(h),
                smoothing,
                term,
                False,
                1,
                buffer.copy(),
                0.0,
                0.0,
            ),
        ),
        EntryPoint(
            "kick_drift_predict",
            loops.kick_drift_predict,
            (
                x.copy(),
                zeros.copy(),
                zeros.copy(),
                zeros.copy(),
                rho.copy(),
                zeros,
                zeros,
                zeros,
                dt,
                dt,
                predicted,
                pairs.NOT_PERIODIC,
            ),
        ),
        EntryPoint(
            "final_kick", loops.final_kick, (zeros.copy(), zeros.copy(), rho.copy(), zeros, zeros, zeros, dt)
        ),
    ]


def is_ready(entry: EntryPoint) -> bool | None:
    """Whether ``entry``'s machine code for its argument types is compiled in
    this process or in the on-disk cache (then loading it takes a fraction
    of a second); ``None`` if Numba's cache cannot be asked (its private
    interface changed)."""
    dispatcher = entry.function
    try:
        signature = tuple(dispatcher.typeof_pyval(a) for a in entry.args)
        if signature in dispatcher.overloads:
            return True
        cache = dispatcher._cache
        if not isinstance(cache, numba.core.caching.Cache):
            return False  # not cached on disk (cache=False)
        key = cache._index_key(signature, dispatcher.targetctx.codegen())  # type: ignore[no-untyped-call]
        return bool(key in cache._cache_file._load_index())  # type: ignore[no-untyped-call]
    except Exception:  # noqa: BLE001 - any change of Numba's internals: "do not know"
        return None


#: the loops that hold physics but no kernel, term or EOS (the leap-frog's
#: updates): their types never change either, so a second process can
#: compile them into the cache of :mod:`sphref`'s own physics
#: (:func:`compile_fixed_loops`)
UPDATE_LOOPS = ("kick_drift_predict", "final_kick")


def compile_fixed_loops(names: tuple[str, ...] = PLAIN_LOOPS + UPDATE_LOOPS) -> None:
    """Compile the loops ``names`` of :data:`PLAIN_LOOPS` and
    :data:`UPDATE_LOOPS` into the on-disk cache (both box kinds' neighbour
    search): what the second process of
    :meth:`sphref.backends.numba_backend.NumbaBackend.prepare` runs."""
    loops = physics_loops(PHYSICS_STAMP, True)
    entries = entry_points(loops, None, None, None, 1.0, pairs.Periodic(0.0, 1.0, 0.0, 1.0))
    entries += entry_points(None, None, None, None, 1.0)  # the open box's list
    for entry in entries:
        if entry.name in names:
            entry.compile()
