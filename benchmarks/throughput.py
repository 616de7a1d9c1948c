"""Throughput benchmark of the WCSPH solver.

The Lamb–Oseen square of side D = 24.8 at dx = 0.2, 0.1, 0.05 (16641, 64009,
251001 particles), Morris term, Tait with the scene's delta_rho, c = 5, for a
fixed number of steps (neighbour rebuilds happen as they would in a run, so
their cost is amortised as in production), after ``--warmup`` untimed steps
(the first calls load the compiled kernels: a one-time cost, measured by
``benchmarks/numba_jit.py``). Each case runs in its own subprocess so that
its peak RSS is its own (the peak includes the warm-up).

Prints a table and, with ``--json PATH``, writes for each case:
``n_particles``, ``n_pairs``, ``steps``, ``particle_steps_per_s``,
``seconds_per_step`` split into ``neighbours`` / ``rhs`` / ``update``,
``neighbour_builds``, ``peak_rss_bytes``, ``rss_bytes_per_particle``.

Targets (2-core machine, one process): numpy >= 1.0 M particle-steps/s at
64009 particles, peak RSS <= 2 KB per particle at 251001; numba >= 4 M
particle-steps/s and >= 4x numpy (same run) at 64009, <= 1 KB per particle at
251001; each: time per step linear in N within 20 % from 16641 to 251001.

``--backend`` chooses the right-hand side(s) (``numpy``, the default,
``reference``, the plain one, ``numba``, the compiled one with its cell-list
neighbour search); with several, e.g. ``--backend numpy numba``, each case
runs with each backend in turn (back to back, so their ratio is measured
under the same load) and the JSON gets ``ratios``. ``--threads`` sets the
worker threads (default min(2, CPUs); results are bitwise the same for any
count), ``--skin-over-h`` the neighbour skin (default the scene's 0.2). Each
case reports the 1-minute load average at its end. ``--repeat R`` runs every
case R times, interleaved (case by case, backend by backend), and reports the
run of median wall time (the JSON keeps every run's rate beside it): on a
shared machine one run can be 20 % off.

Cost: about 1.5 minutes per backend and repeat. Command::

    python benchmarks/throughput.py --backend numpy numba --repeat 3 --json benchmarks/throughput.json
"""

from __future__ import annotations

import argparse
import dataclasses
import json
import os
import resource
import subprocess
import sys
import time

CASES = (0.2, 0.1, 0.05)


def run_case(
    dx: float,
    steps: int,
    threads: int | None = None,
    skin_over_h: float | None = None,
    delta_rho: float | None = None,
    backend: str = "numpy",
    warmup: int = 5,
) -> dict:
    from sphref.scenes import lamb_oseen
    from sphref.solver import Simulation

    params = lamb_oseen.Params(domain="square", domain_size=24.8, dx=dx, viscous_term="morris")
    if delta_rho is not None:
        params = dataclasses.replace(params, delta_rho=delta_rho)
    scene = lamb_oseen.LambOseen()
    scene.validate(params)
    setup = scene.build(params)
    skin_over_h = params.skin_over_h if skin_over_h is None else skin_over_h
    sim = Simulation(
        setup.particles,
        setup.physics,
        walls=setup.walls,
        limits=setup.limits,
        skin=skin_over_h * setup.physics.h,
        threads=threads,
        backend=backend,
    )
    # warm-up steps, not timed: the first calls of the compiled kernels load
    # them (a one-time cost, benchmarks/numba_jit.py's) and fresh arrays fault
    # their pages in; what follows is the steady step of a long run
    sim.run(1e9, max_steps=warmup)
    for key in sim.timers:  # neither the start-up evaluation nor the warm-up is timed
        sim.timers[key] = 0.0
    # CPU seconds (all threads of the process) of the two big phases, beside the
    # solver's wall-clock timers: on a shared machine these are the stable figures
    cpu_timers = {"neighbours": 0.0, "rhs": 0.0}

    def cpu_timed(name, method):
        def wrapper(*args, **kwargs):
            t0 = time.process_time()
            try:
                return method(*args, **kwargs)
            finally:
                cpu_timers[name] += time.process_time() - t0

        return wrapper

    sim.neighbours.update = cpu_timed("neighbours", sim.neighbours.update)
    sim.rhs.rates = cpu_timed("rhs", sim.rhs.rates)  # the solver's one call of the backend's rates
    builds0 = sim.neighbours.n_builds
    start, start_cpu = time.perf_counter(), time.process_time()
    result = sim.run(1e9, max_steps=warmup + steps)
    wall = time.perf_counter() - start
    cpu = time.process_time() - start_cpu
    assert result.ok and sim.step_count == warmup + steps
    n = sim.particles.n
    peak = resource.getrusage(resource.RUSAGE_SELF).ru_maxrss * 1024  # Linux: kB
    return {
        "dx": dx,
        "n_particles": n,
        "n_pairs": sim.neighbours.n_pairs,
        "steps": steps,
        "warmup_steps": warmup,
        "backend": backend,
        "threads": sim.rhs.threads,
        "skin_over_h": skin_over_h,
        "delta_rho": params.delta_rho,
        "wall_seconds": wall,
        "particle_steps_per_s": n * steps / wall,
        # on a shared machine wall time includes waiting for a core; CPU time
        # (summed over the RHS threads) bounds the uncontended figure: with
        # two threads on two idle cores the wall time is below it
        "cpu_seconds": cpu,
        "particle_steps_per_cpu_s": n * steps / cpu,
        "load_average_1min": os.getloadavg()[0],
        "seconds_per_step": {k: v / steps for k, v in sim.timers.items()} | {"total": wall / steps},
        "cpu_seconds_per_step": {k: v / steps for k, v in cpu_timers.items()}
        | {"other": (cpu - sum(cpu_timers.values())) / steps, "total": cpu / steps},
        "neighbour_builds": sim.neighbours.n_builds - builds0,
        "peak_rss_bytes": peak,
        "rss_bytes_per_particle": peak / n,
    }


def _print_case(r: dict) -> None:
    s = r["seconds_per_step"]
    print(
        f"{r['backend']:>9} N={r['n_particles']:7d} pairs={r['n_pairs']:8d} threads={r['threads']} "
        f"{r['particle_steps_per_s'] / 1e6:6.3f} M p-steps/s "
        f"({r['particle_steps_per_cpu_s'] / 1e6:.3f} per CPU-s, load {r['load_average_1min']:.2f})  "
        f"s/step total {s['total']:.4f} (neighbours {s['neighbours']:.4f}, rhs {s['rhs']:.4f}, "
        f"update {s['update']:.4f}); CPU-s/step {r['cpu_seconds_per_step']['total']:.4f} "
        f"(neighbours {r['cpu_seconds_per_step']['neighbours']:.4f}, "
        f"rhs {r['cpu_seconds_per_step']['rhs']:.4f}) "
        f"builds {r['neighbour_builds']}  "
        f"peak RSS {r['peak_rss_bytes'] / 2**20:.0f} MiB = "
        f"{r['rss_bytes_per_particle']:.0f} B/particle",
        flush=True,
    )


def main(argv: list[str] | None = None) -> int:
    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    parser.add_argument("--json", metavar="PATH", help="write the results as JSON here")
    parser.add_argument("--steps", type=int, default=60, help="steps per case (default: 60)")
    parser.add_argument("--warmup", type=int, default=5, help="untimed steps before them (default: 5)")
    parser.add_argument(
        "--repeat",
        type=int,
        default=1,
        help="runs of each case, interleaved over cases and backends; the median is reported (default: 1)",
    )
    parser.add_argument("--threads", type=int, help="right-hand-side threads (default: min(2, CPUs))")
    parser.add_argument("--skin-over-h", type=float, help="neighbour skin over h (default: the scene's, 0.2)")
    parser.add_argument(
        "--delta-rho",
        type=float,
        help="start density offset (default: the scene's; the cost does not depend on it)",
    )
    parser.add_argument(
        "--backend", nargs="+", default=["numpy"], help="right-hand-side backend(s) (default: numpy)"
    )
    parser.add_argument("--case", type=float, help=argparse.SUPPRESS)  # child process
    args = parser.parse_args(argv)
    if args.case is not None:
        print(
            json.dumps(
                run_case(
                    args.case,
                    args.steps,
                    args.threads,
                    args.skin_over_h,
                    args.delta_rho,
                    args.backend[0],
                    args.warmup,
                )
            )
        )
        return 0
    results: dict[str, list[dict]] = {backend: [] for backend in args.backend}
    extra = []
    if args.threads is not None:
        extra += ["--threads", str(args.threads)]
    if args.skin_over_h is not None:
        extra += ["--skin-over-h", str(args.skin_over_h)]
    if args.delta_rho is not None:
        extra += ["--delta-rho", str(args.delta_rho)]
    extra += ["--warmup", str(args.warmup)]
    runs: dict[tuple[str, float], list[dict]] = {(b, dx): [] for b in args.backend for dx in CASES}
    for _ in range(args.repeat):
        for dx in CASES:
            for backend in args.backend:
                child = subprocess.run(
                    [sys.executable, __file__, "--case", str(dx), "--steps", str(args.steps)]
                    + ["--backend", backend]
                    + extra,
                    capture_output=True,
                    text=True,
                    check=True,
                )
                r = json.loads(child.stdout.strip().splitlines()[-1])
                runs[backend, dx].append(r)
                _print_case(r)
    for dx in CASES:
        for backend in args.backend:
            rows = sorted(runs[backend, dx], key=lambda r: r["wall_seconds"])
            median = dict(rows[(len(rows) - 1) // 2])  # the lower median for an even count
            median["repeats_particle_steps_per_s"] = [r["particle_steps_per_s"] for r in runs[backend, dx]]
            median["repeats_load_average_1min"] = [r["load_average_1min"] for r in runs[backend, dx]]
            results[backend].append(median)
    if args.repeat > 1:
        print(f"medians of {args.repeat} runs:")
        for backend in args.backend:
            for r in results[backend]:
                _print_case(r)

    summary: dict = {"cases": [r for backend in args.backend for r in results[backend]], "backends": {}}
    for backend, rows in results.items():
        per_particle = [r["seconds_per_step"]["total"] / r["n_particles"] for r in rows]
        linearity = max(per_particle) / min(per_particle)
        cpu_per_particle = [r["cpu_seconds_per_step"]["total"] / r["n_particles"] for r in rows]
        cpu_linearity = max(cpu_per_particle) / min(cpu_per_particle)
        memory_bound = 1024 if backend == "numba" else 2048
        rate_bound = 4e6 if backend == "numba" else 1e6
        entry = {
            # as before: the largest case's time per step per particle over the smallest's
            "time_per_step_per_particle_ratio_largest_to_smallest": per_particle[-1] / per_particle[0],
            "cpu_time_per_step_per_particle_ratio_largest_to_smallest": cpu_per_particle[-1]
            / cpu_per_particle[0],
            # largest over smallest time per step per particle among the three sizes
            "time_per_step_per_particle_max_over_min": linearity,
            # the same in CPU seconds: insensitive to the load changing between cases
            "cpu_time_per_step_per_particle_max_over_min": cpu_linearity,
            "targets": {
                f"particle_steps_per_s_at_64009_ge_{rate_bound:.0e}": rows[1]["particle_steps_per_s"]
                >= rate_bound,
                "flat_within_20_percent": linearity <= 1.2,
                f"peak_rss_le_{memory_bound}_B_per_particle_at_251001": rows[2]["rss_bytes_per_particle"]
                <= memory_bound,
            },
        }
        summary["backends"][backend] = entry
        print(
            f"{backend}: time per step per particle, max/min over N: {linearity:.3f} wall, "
            f"{cpu_linearity:.3f} CPU; targets: {entry['targets']}"
        )
    # the keys of a one-backend run as before, for the first backend
    summary |= {
        k: v for k, v in summary["backends"][args.backend[0]].items() if "largest" in k or k == "targets"
    }
    if len(args.backend) > 1:
        base = args.backend[0]
        summary["ratios"] = {
            f"{other}_over_{base}": [
                {
                    "n_particles": b["n_particles"],
                    "wall": o["particle_steps_per_s"] / b["particle_steps_per_s"],
                    "cpu": o["particle_steps_per_cpu_s"] / b["particle_steps_per_cpu_s"],
                }
                for b, o in zip(results[base], results[other], strict=True)
            ]
            for other in args.backend[1:]
        }
        for name, rows in summary["ratios"].items():
            text = ", ".join(
                f"N={r['n_particles']}: {r['wall']:.2f}x wall, {r['cpu']:.2f}x CPU" for r in rows
            )
            print(f"{name}: {text}")
    if args.json:
        with open(args.json, "w") as f:
            json.dump(summary, f, indent=2)
            f.write("\n")
    return 0


if __name__ == "__main__":
    sys.exit(main())
