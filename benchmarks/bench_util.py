"""Helpers shared by ``compare_commits.py``, ``numba_profile.py`` and
``main_job.py``: the benchmark case, the machine's description, medians
with their spread and an atomic JSON write. Imports no part of
:mod:`sphref` at module level (``compare_commits.py`` checks first which
``sphref`` its child imports).
"""

from __future__ import annotations

import json
import os
import platform
import statistics
import tempfile
from typing import Any

#: the particles' orders of the benchmark case (:func:`lamb_oseen_square`)
ORDERS = ("lattice", "scrambled")

#: the seed of the scrambled order (the same permutation for every commit)
SCRAMBLE_SEED = 36


def lamb_oseen_square(
    dx: float, backend: str, threads: int | None = None, order: str = "lattice"
) -> tuple[Any, Any]:
    """``(sim, params)``: the benchmark case, the Lamb–Oseen square of side
    24.8 at ``dx`` (0.1: 64009 particles), Morris term, the scene's skin,
    built with the public API that the commits before and after issue 22
    both have (that of ``benchmarks/throughput.py``'s ``run_case``).

    ``order``: ``"lattice"``, the particles in the order the scene lays them
    out (row by row: neighbours in space are neighbours in memory), or
    ``"scrambled"``, the same particles in a random order (seed
    :data:`SCRAMBLE_SEED`): what a vortex does to the layout's order after a
    few turns, when neighbours in space are far apart in memory. The
    particles' arrays are permuted and each wall's indices renamed (sorted)."""
    import dataclasses

    import numpy as np

    import sphref.solver
    from sphref.scenes import lamb_oseen

    if order not in ORDERS:
        raise ValueError(f"order must be one of {', '.join(ORDERS)}, got {order!r}")
    params = lamb_oseen.Params(domain="square", domain_size=24.8, dx=dx, viscous_term="morris")
    scene = lamb_oseen.LambOseen()
    scene.validate(params)
    setup = scene.build(params)
    particles, walls = setup.particles, setup.walls
    if order == "scrambled":
        permutation = np.random.default_rng(SCRAMBLE_SEED).permutation(particles.n)
        arrays = {f.name: getattr(particles, f.name)[permutation] for f in dataclasses.fields(particles)}
        particles = dataclasses.replace(particles, **arrays)
        new_index = np.empty_like(permutation)
        new_index[permutation] = np.arange(permutation.size)  # particle k is now new_index[k]
        walls = [dataclasses.replace(w, indices=np.sort(new_index[w.indices])) for w in walls]
    sim = sphref.solver.Simulation(
        particles,
        setup.physics,
        walls=walls,
        limits=setup.limits,
        skin=params.skin_over_h * setup.physics.h,
        threads=threads,
        backend=backend,
    )
    return sim, params


def cpu_model() -> str:
    """The first ``model name`` of ``/proc/cpuinfo`` (else :func:`platform.processor`)."""
    try:
        with open("/proc/cpuinfo") as f:
            for line in f:
                if line.startswith("model name"):
                    return line.split(":", 1)[1].strip()
    except OSError:
        pass
    return platform.processor() or "unknown"


def machine() -> dict[str, Any]:
    """What the numbers were measured on, and its load now."""
    return {
        "cpu_model": cpu_model(),
        "cpu_count": os.cpu_count(),
        "platform": platform.platform(),
        "python": platform.python_version(),
        "load_average_1min": os.getloadavg()[0],
    }


def spread(values: list[float]) -> dict[str, float]:
    """``median``, ``min``, ``max`` of ``values`` (NaN for none)."""
    if not values:
        nan = float("nan")
        return {"median": nan, "min": nan, "max": nan}
    return {"median": statistics.median(values), "min": min(values), "max": max(values)}


def within(value: float, band: dict[str, float]) -> str:
    """``"within the spread"`` when ``band["min"] <= value <= band["max"]``,
    else ``"outside the spread (above)"`` / ``"(below)"``."""
    if band["min"] <= value <= band["max"]:
        return "within the spread"
    return "outside the spread (above)" if value > band["max"] else "outside the spread (below)"


def write_json_atomic(path: str, data: Any) -> None:
    """Write ``data`` as JSON to ``path`` atomically: a temporary file in the
    same directory, flushed and fsynced, then :func:`os.replace`."""
    directory = os.path.dirname(os.path.abspath(path))
    fd, tmp = tempfile.mkstemp(prefix=".tmp-", suffix=".json", dir=directory)
    try:
        with os.fdopen(fd, "w") as f:
            json.dump(data, f, indent=2)
            f.write("\n")
            f.flush()
            os.fsync(f.fileno())
        os.replace(tmp, path)
    except BaseException:
        if os.path.exists(tmp):
            os.unlink(tmp)
        raise
