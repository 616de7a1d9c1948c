"""Time per step of the vortex pair at the paper's resolution (526 rings,
870857 particles with the scene's even ring counts; the paper's 870591 with
plain counts), and the wall time it implies for a run to t = 14.

Each backend runs in its own subprocess: build the scene (default
parameters: dx = 30/1048, h = 1.33 dx, Tait, c = 5), one warm-up step, then
``--steps`` timed steps (neighbour rebuilds included as they happen). The
implied run time is ``seconds per step x steps to t = 14`` with the steps
counted as the study counts them (the sound-speed limit ``cfl h / c`` binds:
:meth:`sphref.scenes.Scene.estimate`). Prints one line per backend
(with the 1-minute load) and, with ``--json PATH``, writes them.

Cost: about 1-3 minutes per backend. Command::

    python benchmarks/paper_resolution_timing.py --backend numba --json benchmarks/paper_resolution.json
"""

from __future__ import annotations

import argparse
import json
import os
import resource
import subprocess
import sys
import time


def run_one(backend: str, steps: int, term: str) -> dict:
    from sphref.scenes import simulation, vortex_pair

    params = vortex_pair.Params(viscous_term=term)
    started = time.perf_counter()
    scene = vortex_pair.VortexPair()
    scene.validate(params)
    setup = scene.build(params)
    sim = simulation(setup, params, backend=backend)
    setup_seconds = time.perf_counter() - started
    sim.run(1e9, max_steps=1)
    builds0 = sim.neighbours.n_builds
    t0, c0 = time.perf_counter(), time.process_time()
    result = sim.run(1e9, max_steps=1 + steps)
    wall = time.perf_counter() - t0
    cpu = time.process_time() - c0
    assert result.ok
    per_step = wall / steps
    run_steps = scene.estimate(params, backend).steps
    return {
        "backend": backend,
        "viscous_term": term,
        "n_particles": sim.particles.n,
        "n_pairs": sim.neighbours.n_pairs,
        "steps_timed": steps,
        "neighbour_builds": sim.neighbours.n_builds - builds0,
        "setup_seconds": setup_seconds,
        "seconds_per_step": per_step,
        "cpu_seconds_per_step": cpu / steps,
        "particle_steps_per_s": sim.particles.n / per_step,
        "steps_to_t14": run_steps,
        "estimated_run_hours": per_step * run_steps / 3600,
        "peak_rss_bytes": resource.getrusage(resource.RUSAGE_SELF).ru_maxrss * 1024,
        "load_average_1min": os.getloadavg()[0],
    }


def main(argv: list[str] | None = None) -> int:
    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    parser.add_argument("--backend", nargs="+", default=["numba"], help="backend(s) (default: numba)")
    parser.add_argument("--steps", type=int, default=20, help="timed steps (default: 20)")
    parser.add_argument("--term", default="morris", help="viscous term (default: morris)")
    parser.add_argument("--json", metavar="PATH", help="write the results as JSON here")
    parser.add_argument("--child", action="store_true", help=argparse.SUPPRESS)
    args = parser.parse_args(argv)
    if args.child:
        print(json.dumps(run_one(args.backend[0], args.steps, args.term)))
        return 0
    rows = []
    for backend in args.backend:
        child = subprocess.run(
            [sys.executable, __file__, "--child", "--backend", backend, "--steps", str(args.steps)]
            + ["--term", args.term],
            capture_output=True,
            text=True,
            check=True,
        )
        r = json.loads(child.stdout.strip().splitlines()[-1])
        rows.append(r)
        print(
            f"{backend:>6} {r['viscous_term']}: N={r['n_particles']} pairs={r['n_pairs']} "
            f"{r['seconds_per_step']:.3f} s/step ({r['cpu_seconds_per_step']:.3f} CPU-s), "
            f"{r['particle_steps_per_s'] / 1e6:.2f} M p-steps/s, "
            f"builds {r['neighbour_builds']}/{r['steps_timed']}, "
            f"setup {r['setup_seconds']:.0f} s, peak RSS {r['peak_rss_bytes'] / 2**30:.2f} GiB; "
            f"{r['steps_to_t14']:.0f} steps to t = 14 -> {r['estimated_run_hours']:.1f} h "
            f"(load {r['load_average_1min']:.2f})",
            flush=True,
        )
    if args.json:
        with open(args.json, "w") as f:
            json.dump(rows, f, indent=2)
            f.write("\n")
    return 0


if __name__ == "__main__":
    sys.exit(main())
