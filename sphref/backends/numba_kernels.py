"""The compiled loops of the Numba backend (:mod:`sphref.backends.numba_backend`):
the cell-list neighbour search and the right-hand side over a half pair list.

Imported only when the ``numba`` backend is chosen (``pip install
'sphref[fast]'``). Every function is compiled on first use and cached on
disk (``cache=True``): the first call of a fresh install compiles (seconds),
later processes load the cached machine code.

The kernel's exponential. A scalar ``math.exp`` in a compiled loop costs
about four times NumPy's SIMD ``exp`` per value (no vector maths library),
and it dominated a plain pair loop. Here the Gaussian's
``exp(-r^2/h^2)`` is computed for a particle's whole block of pairs in one
loop of plain multiplies and adds, which the compiler turns into SIMD code:
``exp(x) = (exp(x/16))^16`` with ``exp(x/16)`` from its Taylor series of
degree :data:`EXP_DEGREE` about ``x/16 = EXP_CENTRE`` (for the ``x`` in
``[-9, 0]`` the kernel uses, ``|x/16 - EXP_CENTRE| <= 0.29``: truncation
below ``1e-18``), then four squarings. Relative error: a few units in the
last place of the series, times 16 from the squarings, about ``1e-14`` at
worst (measured by ``tests/test_numba_backend.py`` against ``np.exp``); the
oracle's float64 bound is ``1e-12`` of the per-particle scale
(docs/oracle.md#tolerance-model).

Thread safety and determinism: see :mod:`sphref.backends.numba_backend`.
"""

from __future__ import annotations

import math

import numba
import numpy as np

#: centre of the series of exp(x/16), the middle of [-9/16, 0]
EXP_CENTRE = -9.0 / 32.0
#: degree of the series
EXP_DEGREE = 13
#: the series' coefficients exp(c) / k!, highest degree first (for Horner)
_EXP_COEFFICIENTS = np.array([math.exp(EXP_CENTRE) / math.factorial(k) for k in range(EXP_DEGREE, -1, -1)])

#: viscous term codes of the compiled loop (``None``: inviscid)
MODEL_CODES = {None: 0, "monaghan": 1, "cleary": 2, "morris": 3, "takeda": 4, "takeda-shear": 5}


# the coefficients as plain module constants (compiled in as literals, so
# that the loop around the polynomial is vectorised)
_C0 = 1.2122002258110448e-10
_C1 = 1.5758602935543583e-09
_C2 = 1.89103235226523e-08
_C3 = 2.080135587491753e-07
_C4 = 2.0801355874917533e-06
_C5 = 1.8721220287425778e-05
_C6 = 0.00014976976229940622
_C7 = 0.0010483883360958436
_C8 = 0.006290330016575061
_C9 = 0.03145165008287531
_C10 = 0.12580660033150123
_C11 = 0.3774198009945037
_C12 = 0.7548396019890073
_C13 = 0.7548396019890073


@numba.njit(cache=True, nogil=True, inline="always", fastmath={"contract"})
def _gaussian_exp(x: float) -> float:  # pragma: no cover - compiled
    """``exp(x)`` for ``x`` in about ``[-10, 0]`` (see the module docstring)."""
    t = x * (1.0 / 16.0) - EXP_CENTRE
    p = _C0
    p = p * t + _C1
    p = p * t + _C2
    p = p * t + _C3
    p = p * t + _C4
    p = p * t + _C5
    p = p * t + _C6
    p = p * t + _C7
    p = p * t + _C8
    p = p * t + _C9
    p = p * t + _C10
    p = p * t + _C11
    p = p * t + _C12
    p = p * t + _C13
    p = p * p
    p = p * p
    p = p * p
    return p * p


@numba.njit(cache=True, nogil=True)
def exp_block(x: np.ndarray, out: np.ndarray) -> None:  # pragma: no cover - compiled
    """``out[k] = exp(x[k])`` by :func:`_gaussian_exp` (for the accuracy test)."""
    for k in range(x.shape[0]):
        out[k] = _gaussian_exp(x[k])


# -- the cell-list neighbour search ---------------------------------------------------


#: cells per reach: cells of side ``reach / CELLS_PER_REACH`` (a hair more),
#: searched ``CELLS_PER_REACH`` cells each way. With 2, the 5 x 5 cells hold
#: 6.25 reach^2 of candidates against 9 reach^2 for 3 x 3 cells of side reach.
CELLS_PER_REACH = 2


@numba.njit(cache=True, nogil=True)
def _cells(
    x: np.ndarray, y: np.ndarray, side: float
) -> tuple[np.ndarray, np.ndarray, int, int, float, float]:  # pragma: no cover - compiled
    """Bin the particles into square cells of side ``side``: the particles
    sorted by cell (ascending index within a cell: a counting sort), each
    cell's start in that order (both 32-bit: the caller checks ``n <
    2^31``), the grid's size and origin. :func:`_cell_of` gives a particle's cell."""
    n = x.shape[0]
    x0, y0 = x.min(), y.min()
    nx = int((x.max() - x0) / side) + 1
    ny = int((y.max() - y0) / side) + 1
    cell = np.empty(n, dtype=np.int64)
    for p in range(n):
        cx, cy = _cell_of(x[p], y[p], x0, y0, side, nx, ny)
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
    return order, start, nx, ny, x0, y0


@numba.njit(cache=True, nogil=True, inline="always")
def _cell_of(
    xp: float, yp: float, x0: float, y0: float, side: float, nx: int, ny: int
) -> tuple[int, int]:  # pragma: no cover - compiled
    """Column and row of the cell holding the point ``(xp, yp)``."""
    return min(int((xp - x0) / side), nx - 1), min(int((yp - y0) / side), ny - 1)


@numba.njit(cache=True, nogil=True)
def _partners(
    a: int,
    x: np.ndarray,
    y: np.ndarray,
    reach2: float,
    drop_both: np.ndarray,
    order: np.ndarray,
    start: np.ndarray,
    nx: int,
    ny: int,
    x0: float,
    y0: float,
    side: float,
    out: np.ndarray,
    write: bool,
) -> int:  # pragma: no cover - compiled
    """Partners ``b > a`` of ``a`` within ``reach`` in the cells around it
    (:data:`CELLS_PER_REACH` each way; not both in ``drop_both``); written
    ascending into ``out`` when ``write``. Returns their number. The test is
    the one of :mod:`sphref.neighbours`: ``(x_a - x_b)^2 + (y_a - y_b)^2 <=
    reach^2``.

    The cells of a row are consecutive in the cell order, so each row is one
    contiguous range of ``order``. The index test comes first: it leaves out
    half the candidates before their distance. (A cell-sorted copy of the
    coordinates made the build ~9 % faster and its peak 16 bytes per
    particle larger.)"""
    xa, ya = x[a], y[a]
    cx, cy = _cell_of(xa, ya, x0, y0, side, nx, ny)
    drop_a = drop_both[a]
    count = 0
    span = CELLS_PER_REACH
    for qy in range(max(cy - span, 0), min(cy + span + 1, ny)):
        row = qy * nx
        for s in range(start[row + max(cx - span, 0)], start[row + min(cx + span, nx - 1) + 1]):
            b = order[s]
            if b <= a:
                continue
            ddx = xa - x[b]
            ddy = ya - y[b]
            if ddx * ddx + ddy * ddy <= reach2:
                if drop_a and drop_both[b]:
                    continue
                if write:
                    # insertion into the ascending run written so far
                    k = count
                    while k > 0 and out[k - 1] > b:
                        out[k] = out[k - 1]
                        k -= 1
                    out[k] = b
                count += 1
    return count


@numba.njit(cache=True, parallel=True)
def half_list(
    x: np.ndarray, y: np.ndarray, reach: float, drop_both: np.ndarray
) -> tuple[np.ndarray, np.ndarray]:  # pragma: no cover - compiled
    """``(j, offsets)``: every pair ``i < j`` within ``reach``, sorted by
    ``(i, j)``, as the partners ``j`` (int32) of each ``i`` in turn and the
    start of each ``i``'s run (``offsets[n]`` = pairs): pair ``k`` has ``i = a``
    for ``offsets[a] <= k < offsets[a + 1]``.

    Two passes over the particles (count, then fill), each particle writing
    only its own run: no two threads write the same place, and the result
    does not depend on the thread count."""
    n = x.shape[0]
    # a hair above reach / CELLS_PER_REACH: a partner at the reach is then at
    # most CELLS_PER_REACH cells away, whatever the rounding of the division
    side = reach / CELLS_PER_REACH * (1.0 + 1e-12)
    order, start, nx, ny, x0, y0 = _cells(x, y, side)
    reach2 = reach * reach
    counts = np.zeros(n + 1, dtype=np.int64)
    scratch = np.empty(0, dtype=np.int32)
    for a in numba.prange(n):
        counts[a + 1] = _partners(
            a, x, y, reach2, drop_both, order, start, nx, ny, x0, y0, side, scratch, False
        )
    for a in range(n):
        counts[a + 1] += counts[a]
    offsets = counts
    # 32-bit indices (the caller checks n < 2^31): half the memory of int64
    j = np.empty(offsets[n], dtype=np.int32)
    for a in numba.prange(n):
        lo = offsets[a]
        run = j[lo : offsets[a + 1]]
        _partners(a, x, y, reach2, drop_both, order, start, nx, ny, x0, y0, side, run, True)
    return j, offsets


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
STATE_COLUMNS = ("x", "y", "vx", "vy", "rho", "mass", "p_over_rho2")

#: particles whose pairs' kernel values are computed in one SIMD loop
PARTICLES_PER_CHUNK = 64


@numba.njit(cache=True, nogil=True, fastmath={"contract"})
def _kernel_values(
    r2s: np.ndarray, ws: np.ndarray, n_pairs: int, inv_h2: float, normalisation: float, support2: float
) -> None:  # pragma: no cover - compiled
    """``ws[k] = W(r2s[k])`` for the first ``n_pairs`` pairs, zero beyond
    ``3h``: no branch, so the loop compiles to SIMD code (a function of its
    own: inside the pair loop the compiler kept it scalar)."""
    for k in range(n_pairs):
        r2 = r2s[k]
        inside = 1.0 if r2 <= support2 else 0.0
        # beyond 3h the value is multiplied by 0; the clamp keeps it finite
        exponent = max(-r2 * inv_h2, -16.0)
        ws[k] = _gaussian_exp(exponent) * normalisation * inside


#: floating-point liberties of the pair loop: fused multiply-adds only (no
#: reassociation: every sum keeps its order, so the bits do not depend on
#: the thread count)
_PAIR_LOOP_MATH = {"contract"}


@numba.njit(cache=True, nogil=True, fastmath=_PAIR_LOOP_MATH)
def _particle_block(
    lo: int,
    hi: int,
    offsets: np.ndarray,
    j: np.ndarray,
    state: np.ndarray,
    h: float,
    normalisation: float,
    support2: float,
    model: int,
    viscous_coefficient: float,
    out: np.ndarray,
    max_run: int,
) -> None:  # pragma: no cover - compiled
    """Add the pairs of particles ``lo <= a < hi`` to ``out`` (columns ``d
    rho/dt, ax, ay``; row ``a - lo`` is particle ``a``: the block's own
    buffer): ``a``'s side summed in registers and added once, ``b``'s side
    added pair by pair.

    Chunk by chunk of :data:`PARTICLES_PER_CHUNK` particles: first the
    separations of all the chunk's pairs (a gather), then their kernel values
    in one loop without branches over contiguous buffers (SIMD), then the
    pair terms and the sums. The pair terms are those of
    :mod:`sphref.equations` and :mod:`sphref.viscosity`, with the Gaussian's
    ``F = -(2/h^2) W`` and ``H = (4/h^4) W``."""
    inv_h2 = 1.0 / (h * h)
    grad_scale = -2.0 * inv_h2
    hess_scale = 4.0 * inv_h2 * inv_h2
    size = PARTICLES_PER_CHUNK * max_run
    dxs = np.empty(size)
    dys = np.empty(size)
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
                ddx = xa - state[b, 0]
                ddy = ya - state[b, 1]
                dxs[k] = ddx
                dys[k] = ddy
                r2s[k] = ddx * ddx + ddy * ddy
        _kernel_values(r2s, ws, n_pairs, inv_h2, normalisation, support2)
        for a in range(c0, c1):
            vxa, vya, rhoa, ma, pa = state[a, 2], state[a, 3], state[a, 4], state[a, 5], state[a, 6]
            sum_rho = 0.0
            sum_x = 0.0
            sum_y = 0.0
            for k in range(offsets[a] - first, offsets[a + 1] - first):
                w = ws[k]
                if w == 0.0:
                    continue  # in the skin, beyond 3h: W = F = H = 0
                b = np.uint64(j[first + k])  # unsigned: no negative-index wraparound
                ddx, ddy, r2 = dxs[k], dys[k], r2s[k]
                dvx = vxa - state[b, 2]
                dvy = vya - state[b, 3]
                grad = w * grad_scale
                v_dot_r = dvx * ddx + dvy * ddy
                rate = v_dot_r * grad  # continuity, symmetric (eq. 5)
                scalar = -((pa + state[b, 6]) * grad)  # pressure, eq. 6
                gx = scalar * ddx
                gy = scalar * ddy
                if model != 0:
                    rhob = state[b, 4]
                    if model == 1 or model == 2:  # monaghan (rho_a + rho_b), cleary (rho_a rho_b)
                        density = rhoa + rhob if model == 1 else rhoa * rhob
                        r2_safe = r2 if r2 > 0.0 else 1e-300
                        s = viscous_coefficient * v_dot_r * grad / (r2_safe * density)
                        gx += s * ddx
                        gy += s * ddy
                    elif model == 3:  # morris
                        s = viscous_coefficient * grad / (rhoa * rhob)
                        gx += s * dvx
                        gy += s * dvy
                    else:  # takeda (4) and its shear part (5)
                        prefactor = -viscous_coefficient / (rhoa * rhob)
                        hess = w * hess_scale
                        if model == 5:
                            s = prefactor * (hess * r2 + 2.0 * grad)
                            gx += s * dvx
                            gy += s * dvy
                        else:
                            along_v = prefactor * (hess * r2 + (7.0 / 3.0) * grad)
                            along_r = prefactor * (hess / 3.0) * v_dot_r
                            gx += along_v * dvx + along_r * ddx
                            gy += along_v * dvy + along_r * ddy
                mb = state[b, 5]
                sum_rho += mb * rate
                sum_x += mb * gx
                sum_y += mb * gy
                out[b - lo, 0] += ma * rate
                out[b - lo, 1] -= ma * gx
                out[b - lo, 2] -= ma * gy
            out[a - lo, 0] += sum_rho
            out[a - lo, 1] += sum_x
            out[a - lo, 2] += sum_y


@numba.njit(cache=True, parallel=True)
def rates(
    block_starts: np.ndarray,
    block_ends: np.ndarray,
    offsets: np.ndarray,
    j: np.ndarray,
    x: np.ndarray,
    y: np.ndarray,
    vx: np.ndarray,
    vy: np.ndarray,
    rho: np.ndarray,
    mass: np.ndarray,
    p_over_rho2: np.ndarray,
    eos_code: int,
    stiffness: float,
    reference_density: float,
    h: float,
    normalisation: float,
    support2: float,
    model: int,
    viscous_coefficient: float,
    max_run: int,
    state: np.ndarray,
    buffer: np.ndarray,
    drho: np.ndarray,
    ax: np.ndarray,
    ay: np.ndarray,
) -> None:  # pragma: no cover - compiled
    """``(d rho/dt, ax, ay)`` over the half list, block by block in
    parallel, into ``drho``, ``ax``, ``ay``.

    ``state`` (``(N, 7)``) is a work array, first filled with the
    per-particle inputs (columns :data:`STATE_COLUMNS`; ``P / rho^2`` from
    the EOS of ``eos_code`` as :func:`pressure_over_density2` computes it,
    or, for code 0, from ``p_over_rho2``). Block ``k`` holds the particles
    ``block_starts[k] <= a < block_starts[k+1]`` and writes only to
    particles below ``block_ends[k]`` (its furthest partner; the caller
    checks that it is not past ``block_starts[k+2]``), into its own rows of
    ``buffer`` (``(rows, 3)``, rows from :func:`block_buffer_starts`), so no
    two threads write the same number. Then each particle's rate is its own
    block's sum plus what the previous block wrote to it, in that order: the
    same bits for any thread count. Three parallel loops over the blocks:
    the state rows, the pairs, the sums."""
    n_blocks = block_starts.shape[0] - 1
    for k in numba.prange(n_blocks):  # the state rows, block by block
        for a in range(block_starts[k], block_starts[k + 1]):
            state[a, 0] = x[a]
            state[a, 1] = y[a]
            state[a, 2] = vx[a]
            state[a, 3] = vy[a]
            state[a, 4] = rho[a]
            state[a, 5] = mass[a]
            state[a, 6] = (
                p_over_rho2[a]
                if eos_code == 0
                else _pressure_over_density2(rho[a], eos_code, stiffness, reference_density)
            )
    base = block_buffer_starts(block_starts, block_ends)
    for k in numba.prange(n_blocks):  # the pair loop, block by block
        lo = block_starts[k]
        rows = buffer[base[k] : base[k + 1]]
        rows[:, :] = 0.0
        _particle_block(
            lo,
            block_starts[k + 1],
            offsets,
            j,
            state,
            h,
            normalisation,
            support2,
            model,
            viscous_coefficient,
            rows,
            max_run,
        )
    for k in numba.prange(n_blocks):  # each particle's two parts, added in a fixed order
        lo, hi = block_starts[k], block_starts[k + 1]
        own = base[k]
        for a in range(lo, hi):
            drho[a] = buffer[own + a - lo, 0]
            ax[a] = buffer[own + a - lo, 1]
            ay[a] = buffer[own + a - lo, 2]
        if k > 0:  # what the block before wrote into this one
            before = base[k - 1] - block_starts[k - 1]
            for a in range(lo, block_ends[k - 1]):
                drho[a] += buffer[before + a, 0]
                ax[a] += buffer[before + a, 1]
                ay[a] += buffer[before + a, 2]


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


# -- the equation of state, per particle -------------------------------------------------

#: EOS codes of :func:`pressure_over_density2` (others: computed by NumPy)
EOS_TAIT7, EOS_TAIT1, EOS_LINEAR = 1, 2, 3


@numba.njit(cache=True, nogil=True)
def pressure_over_density2(
    rho: np.ndarray, code: int, stiffness: float, reference_density: float, out: np.ndarray
) -> None:  # pragma: no cover - compiled
    """``out = P(rho) / rho^2`` for the EOS of :mod:`sphref.eos` with code
    ``code``, written as there (no fused multiply-adds), so the same bits:
    Tait ``stiffness ((rho/rho_ref)^gamma - 1)`` with the power by repeated
    squaring for gamma 7, linear ``c^2 rho`` (``stiffness`` = ``c^2``)."""
    for a in range(rho.shape[0]):
        out[a] = _pressure_over_density2(rho[a], code, stiffness, reference_density)


@numba.njit(cache=True, nogil=True, inline="always")
def _pressure_over_density2(
    r: float, code: int, stiffness: float, reference_density: float
) -> float:  # pragma: no cover - compiled
    """:func:`pressure_over_density2` of one density ``r``."""
    if code == EOS_LINEAR:
        p = stiffness * r
    else:
        ratio = r / reference_density
        if code == EOS_TAIT7:
            ratio2 = ratio * ratio
            powered = ratio2 * ratio2 * ratio2 * ratio
        else:
            powered = ratio
        p = stiffness * (powered - 1.0)
    return p / (r * r)


# -- the leap-frog's array work (sphref.integrator's updates) ----------------------------
# No fast-math here: each value is computed as NumPy computes it (a multiply,
# then an add), so these give the bits of sphref.integrator.

#: fixed blocks of the reductions (the order of a sum does not depend on the threads)
REDUCTION_BLOCKS = 16


@numba.njit(cache=True, nogil=True)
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
) -> None:  # pragma: no cover - compiled
    """:func:`sphref.integrator.kick_drift_predict` in one pass, in place:
    ``vx``, ``vy``, ``rho`` become the half-step values, ``x``, ``y`` are
    drifted, and ``predicted`` (``(3, N)``: rows vx*, vy*, rho*) is
    written; each value as NumPy computes it."""
    for k in range(x.shape[0]):
        vx_half = vx[k] + half_dt * ax[k]
        vy_half = vy[k] + half_dt * ay[k]
        rho_half = rho[k] + half_dt * drho[k]
        x[k] = x[k] + dt * vx_half
        y[k] = y[k] + dt * vy_half
        vx[k] = vx_half
        vy[k] = vy_half
        rho[k] = rho_half
        predicted[0, k] = vx_half + half_dt * ax[k]
        predicted[1, k] = vy_half + half_dt * ay[k]
        predicted[2, k] = rho_half + half_dt * drho[k]


@numba.njit(cache=True, nogil=True)
def final_kick(
    vx: np.ndarray,
    vy: np.ndarray,
    rho: np.ndarray,
    ax: np.ndarray,
    ay: np.ndarray,
    drho: np.ndarray,
    half_dt: float,
) -> None:  # pragma: no cover - compiled
    """:func:`sphref.integrator.final_kick` in one pass, in place."""
    for k in range(vx.shape[0]):
        vx[k] = vx[k] + half_dt * ax[k]
        vy[k] = vy[k] + half_dt * ay[k]
        rho[k] = rho[k] + half_dt * drho[k]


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
    out = np.empty(9)
    out[0] = part[:, 0].sum()
    out[1] = part[:, 1].max()
    out[2] = part[:, 2].min()
    out[3] = part[:, 3].max()
    out[4] = part[:, 4].min()
    out[5] = part[:, 5].max()
    out[6] = part[:, 6].min()
    out[7] = part[:, 7].max()
    energy = 0.0
    for m in range(n_blocks):
        energy += part[m, 8]
    out[8] = energy
    return out
