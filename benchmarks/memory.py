"""Where the resident memory of a solver process goes: the runtime's fixed
part against what grows with the particles.

For each backend and each Lamb–Oseen square of ``benchmarks/throughput.py``
(16641, 64009, 251001 particles), a fresh subprocess reads its resident set
size (``VmRSS``/``VmHWM`` of ``/proc/self/status``, Linux) at four points:

- ``imports``: NumPy and the solver's modules imported;
- ``fixed``: a 4489-particle run of a few steps done and dropped, so the
  backend's compiled kernels (Numba) and thread pool are loaded: what any
  run of that backend pays before its first particle;
- ``built``: the scene of N particles built;
- ``peak``: the high-water mark over ``--steps`` steps of the N-particle run.

and reports ``peak / N`` (what ``throughput.py`` calls bytes per particle)
and ``(peak - fixed) / N``, the part that grows with the particles. The
resident set also counts the pages of shared libraries the process has
touched (``RssFile``: for Numba, mostly LLVM's ``libllvmlite.so``), which
are clean, shared with every other process using them and constant once
loaded; ``private / N`` is the peak less them, ``(peak - RssFile) / N``.

Cost: about 1 minute. Command::

    python benchmarks/memory.py --backend numpy numba
"""

from __future__ import annotations

import argparse
import json
import subprocess
import sys

CASES = (0.2, 0.1, 0.05)
#: the small run that loads a backend's kernels (D = 24.8 at dx = 0.4: 4489 particles)
WARM_DX = 0.4


def _status_mib(*names: str) -> tuple[float, ...]:
    """Fields of ``/proc/self/status`` (``VmRSS``, ``VmHWM``, ``RssFile``...) in MiB."""
    fields = {}
    with open("/proc/self/status") as f:
        for line in f:
            name, _, value = line.partition(":")
            fields[name] = value.split()
    return tuple(int(fields[name][0]) / 1024 for name in names)


def _rss_mib() -> tuple[float, float]:
    """``(VmRSS, VmHWM)`` of this process in MiB."""
    rss, peak = _status_mib("VmRSS", "VmHWM")
    return rss, peak


def _simulation(dx: float, backend: str):  # type: ignore[no-untyped-def]
    from sphref.scenes import lamb_oseen
    from sphref.solver import Simulation

    params = lamb_oseen.Params(domain="square", domain_size=24.8, dx=dx, viscous_term="morris")
    scene = lamb_oseen.LambOseen()
    scene.validate(params)
    setup = scene.build(params)
    sim = Simulation(
        setup.particles,
        setup.physics,
        walls=setup.walls,
        limits=setup.limits,
        skin=params.skin_over_h * setup.physics.h,
        backend=backend,
    )
    return setup, sim


def measure(dx: float, backend: str, steps: int) -> dict:
    import numpy  # noqa: F401  (its share is part of "imports")

    import sphref.scenes.lamb_oseen  # noqa: F401
    import sphref.solver  # noqa: F401

    imports = _rss_mib()[0]
    setup, sim = _simulation(WARM_DX, backend)
    sim.run(1e9, max_steps=3)
    del setup, sim
    fixed = _rss_mib()[0]
    setup, sim = _simulation(dx, backend)
    built = _rss_mib()[0]
    sim.run(1e9, max_steps=steps)
    peak = _rss_mib()[1]
    (shared_files,) = _status_mib("RssFile")
    n = sim.particles.n
    mib = 2**20
    return {
        "backend": backend,
        "n_particles": n,
        "n_pairs": sim.neighbours.n_pairs,
        "steps": steps,
        "imports_mib": imports,
        "fixed_mib": fixed,
        "built_mib": built,
        "peak_mib": peak,
        "peak_bytes_per_particle": peak * mib / n,
        "growing_bytes_per_particle": (peak - fixed) * mib / n,
        "shared_file_mib": shared_files,
        "private_peak_bytes_per_particle": (peak - shared_files) * mib / n,
    }


def main(argv: list[str] | None = None) -> int:
    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    parser.add_argument(
        "--backend", nargs="+", default=["numpy", "numba"], help="backends (default: numpy numba)"
    )
    parser.add_argument("--steps", type=int, default=20, help="steps of each run (default: 20)")
    parser.add_argument("--json", metavar="PATH", help="write the rows as JSON here")
    parser.add_argument("--case", type=float, help=argparse.SUPPRESS)  # child process
    args = parser.parse_args(argv)
    if args.case is not None:
        print(json.dumps(measure(args.case, args.backend[0], args.steps)))
        return 0
    rows = []
    print(
        "| backend | N | pairs | imports MiB | fixed MiB | built MiB | peak MiB | peak / N (B) "
        "| (peak - fixed) / N (B) | RssFile MiB | private / N (B) |"
    )
    print("|---|---:|---:|---:|---:|---:|---:|---:|---:|---:|---:|")
    for backend in args.backend:
        for dx in CASES:
            child = subprocess.run(
                [
                    sys.executable,
                    __file__,
                    "--case",
                    str(dx),
                    "--backend",
                    backend,
                    "--steps",
                    str(args.steps),
                ],
                capture_output=True,
                text=True,
                check=True,
            )
            r = json.loads(child.stdout.strip().splitlines()[-1])
            rows.append(r)
            print(
                f"| {backend} | {r['n_particles']} | {r['n_pairs']} | {r['imports_mib']:.0f} "
                f"| {r['fixed_mib']:.0f} "
                f"| {r['built_mib']:.0f} | {r['peak_mib']:.0f} | {r['peak_bytes_per_particle']:.0f} "
                f"| {r['growing_bytes_per_particle']:.0f} | {r['shared_file_mib']:.0f} "
                f"| {r['private_peak_bytes_per_particle']:.0f} |",
                flush=True,
            )
    if args.json:
        with open(args.json, "w") as f:
            json.dump(rows, f, indent=2)
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
